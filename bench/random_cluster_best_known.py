#!/usr/bin/env python3
"""Best-known CSV of the random-cluster suite from bench_sop result CSVs (bench/README.randomcluster.md).

  python3 bench/random_cluster_best_known.py OUT.csv LABEL=RUN.csv [LABEL=RUN.csv ...]

Per file: the highest reward over the runs, proven_optimal = 1 when a run proved it (status
optimal), bc_upper_bound = the lowest bound any run reported; the sixth column says which runs
found the best value. Columns 1-5 are those of the Set 1 best_known.csv (readBestKnownCsv).
"""
import csv
import sys


def main():
    out, runs = sys.argv[1], [a.split("=", 1) for a in sys.argv[2:]]
    best = {}
    for label, path in runs:
        for r in csv.DictReader(open(path)):
            if r["status"] == "error":
                continue
            b = best.setdefault(r["file"], {"reward": -1.0, "by": [], "bound": None, "proven": False})
            reward = float(r["reward"])
            if reward > b["reward"] + 1e-9:
                b["reward"], b["by"] = reward, [label]
            elif abs(reward - b["reward"]) <= 1e-9:
                b["by"].append(label)
            if r["bound"]:
                bound = float(r["bound"])
                b["bound"] = bound if b["bound"] is None else min(b["bound"], bound)
            b["proven"] |= r["status"] == "optimal"
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["file", "best_known", "bc_upper_bound", "bc_time_s", "proven_optimal", "found_by"])
        for name in sorted(best):
            b = best[name]
            bound = "" if b["bound"] is None else f"{b['bound']:.0f}"
            w.writerow([name, f"{b['reward']:.0f}", bound, "", int(b["proven"]), " ".join(b["by"])])
    print(f"{len(best)} files, {sum(b['proven'] for b in best.values())} proven optimal -> {out}")


if __name__ == "__main__":
    main()
