#!/usr/bin/env python3
"""The DP on small problems side by side with an older build's DP (issue 26 part 1).

Usage: bench/small_dp.py OLD_SOLVE_CLI [NEW_SOLVE_CLI] [--name small_dp]
  OLD_SOLVE_CLI: object_search_solve of the reference commit, e.g. b3cf8a2 (before the walk bound):
    git archive b3cf8a2 | tar -x -C /tmp/b3cf8a2 && cmake -S /tmp/b3cf8a2 -B /tmp/b3cf8a2/build \\
      -DOSP_CORE_ONLY=ON -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/b3cf8a2/build --target object_search_solve
  NEW_SOLVE_CLI: default build/core/object_search_solve.
Runs `--solver dp` of both on config/examples/kitchen.yaml and the 33 problems of
bench/data/small_dp/ (bench/make_small_dp.py), alternating old/new per problem, 5 times each (the
median of the solver's own solve_time_s), checks the rewards agree and writes
bench/results/NAME.{csv,md}."""
import glob
import json
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPEATS = 5


def solve(cli, path):
    times, walls, out = [], [], None
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        res = subprocess.run([cli, path, "--solver", "dp"], capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - t0)
        out = json.loads(res.stdout)
        times.append(out["solve_time_s"])
    return statistics.median(times), statistics.median(walls), out


def main():
    args = sys.argv[1:]
    name = "small_dp"
    if "--name" in args:
        i = args.index("--name")
        name = args[i + 1]
        del args[i:i + 2]
    old = args[0]
    new = args[1] if len(args) > 1 else os.path.join(ROOT, "build/core/object_search_solve")
    files = [os.path.join(ROOT, "config/examples/kitchen.yaml")] + sorted(glob.glob(os.path.join(ROOT, "bench/data/small_dp/small_*.yaml")))
    rows = []
    for f in files:
        to, wo, oo = solve(old, f)
        tn, wn, on = solve(new, f)
        if abs(oo["reward"] - on["reward"]) > 1e-6 or oo["status"] != on["status"]:
            sys.exit(f"{f}: old {oo['reward']} {oo['status']}, new {on['reward']} {on['status']}")
        rows.append((os.path.basename(f), on["objects"], len(on.get("plan", [])), int(on["stats"].get("labels", 0)), to, tn, wo, wn))
    os.makedirs(os.path.join(ROOT, "bench/results"), exist_ok=True)
    with open(os.path.join(ROOT, f"bench/results/{name}.csv"), "w") as c:
        c.write("file,objects_in_plan,plan_steps,labels,old_solve_ms,new_solve_ms,old_process_ms,new_process_ms\n")
        for r in rows:
            c.write(f"{r[0]},{r[1]},{r[2]},{r[3]},{r[4]*1e3:.4f},{r[5]*1e3:.4f},{r[6]*1e3:.2f},{r[7]*1e3:.2f}\n")
    small = rows[1:]
    ratio = [r[5] / r[4] for r in small]

    def line(name, sel):
        return (f"| {name} | {statistics.median(r[4] for r in sel)*1e3:.3f} | {max(r[4] for r in sel)*1e3:.3f} | "
                f"{statistics.median(r[5] for r in sel)*1e3:.3f} | {max(r[5] for r in sel)*1e3:.3f} | "
                f"{statistics.median(r[6] for r in sel)*1e3:.1f} | {statistics.median(r[7] for r in sel)*1e3:.1f} |")
    md = ["| problems | old median ms | old max ms | new median ms | new max ms | old process ms (median) | new process ms (median) |",
          "|---|---|---|---|---|---|---|",
          line(f"{len(small)} random, 3-7 objects", small),
          line("kitchen.yaml", rows[:1]),
          "",
          f"new / old solve time per problem: median {statistics.median(ratio):.3g}, min {min(ratio):.3g}, max {max(ratio):.3g}; "
          f"labels median {statistics.median(r[3] for r in small):.0f}, max {max(r[3] for r in small)}; same reward and status on all {len(rows)}."]
    with open(os.path.join(ROOT, f"bench/results/{name}.md"), "w") as m:
        m.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
