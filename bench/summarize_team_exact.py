#!/usr/bin/env python3
"""Summary of bench_team_exact's CSV: TOP set 4 (proven of the 46 proven optima, reward vs best
and chao1996, the bound on the open ones) or STOP (share proven, gap on the rest)."""
import csv
import sys


def top(rows):
    known = [r for r in rows if r["best_proven"] == "1"]
    open_ = [r for r in rows if r["best_proven"] != "1"]
    proven = [r for r in known if r["status"] == "optimal"]
    at_best = [r for r in known if float(r["reward"]) >= float(r["best"]) - 1e-6]
    print(f"- proven optimal within the limit: **{len(proven)} of {len(known)}** instances with a known optimum "
          f"(reward at the optimum on {len(at_best)}); max time of the proven ones "
          f"{max((float(r['time_s']) for r in proven), default=0):.1f} s")
    wrong = [r for r in known if r["status"] == "optimal" and abs(float(r["reward"]) - float(r["best"])) > 1e-6]
    print(f"- proven but different from the published optimum: {len(wrong)}")
    print(f"- open instances: {len(open_)}; reward >= chao1996 on "
          f"{sum(float(r['reward']) >= float(r['chao1996']) - 1e-6 for r in open_)} of them")
    print()
    print("| open instance | M | reward | chao1996 | bound | gap % |")
    print("|---|---|---|---|---|---|")
    for r in open_:
        print(f"| {r['file']} | {r['robots']} | {r['reward']} | {r['chao1996']} | {r['bound']} | {float(r['gap_pct']):.2f} |")
    print()
    print("| unproven with a known optimum | M | reward | optimum | bound | gap to bound % |")
    print("|---|---|---|---|---|---|")
    for r in known:
        if r["status"] != "optimal":
            print(f"| {r['file']} | {r['robots']} | {r['reward']} | {r['best']} | {r['bound']} | {float(r['gap_pct']):.2f} |")


def stop(rows):
    proven = [r for r in rows if r["status"] == "optimal"]
    print(f"- proven optimal within the limit: **{len(proven)} of {len(rows)}** ({100.0 * len(proven) / max(1, len(rows)):.0f}%; "
          "the STOP paper's branch-and-price: 78% of its 1224 instances)")
    rest = [float(r["gap_pct"]) for r in rows if r["status"] != "optimal"]
    if rest:
        rest.sort()
        print(f"- gap (bound - reward) / bound on the rest: median {rest[len(rest) // 2]:.2f}%, max {rest[-1]:.2f}%")
    print()
    print("| file | M | budget | reward | bound | gap % | proven | time s |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['file']} | {r['robots']} | {r['budget']} | {r['reward']} | {r['bound']} | {float(r['gap_pct']):.2f} | "
              f"{'yes' if r['status'] == 'optimal' else 'no'} | {float(r['time_s']):.1f} |")


rows = list(csv.DictReader(open(sys.argv[2])))
top(rows) if sys.argv[1] == "top" else stop(rows)
