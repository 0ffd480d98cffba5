#!/usr/bin/env python3
"""Peak RSS of object_search_solve (dp, auto) per candidate count and memory limit (issue 26 part 2).

Usage: bench/dp_memory.py [SOLVE_CLI] [--time-limit S] [--objects 10,20,40,60] [--name dp_memory]
Runs bench/data/small_dp/memory_{10,20,40,60}x4.yaml (bench/make_small_dp.py) with --solver dp and
auto at --max-memory-mb 1024 (the node's default) and 2048 (the CLIs'), under /usr/bin/time -v,
and writes bench/results/NAME.{csv,md}: peak RSS, wall time, status, reward, labels."""
import argparse
import json
import os
import re
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cli", nargs="?", default=os.path.join(ROOT, "build/core/object_search_solve"))
    ap.add_argument("--time-limit", type=float, default=20.0)
    ap.add_argument("--objects", default="10,20,40,60")
    ap.add_argument("--name", default="dp_memory")
    a = ap.parse_args()
    rows = []
    for n in [int(x) for x in a.objects.split(",")]:
        path = os.path.join(ROOT, f"bench/data/small_dp/memory_{n}x4.yaml")
        for mb in (1024, 2048):
            for solver in ("dp", "auto"):
                res = subprocess.run(["/usr/bin/time", "-v", a.cli, path, "--solver", solver, "--time-limit", str(a.time_limit),
                                      "--max-memory-mb", str(mb)], capture_output=True, text=True)
                rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", res.stderr).group(1)) / 1024
                wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", res.stderr).group(1)
                parts = [float(x) for x in wall.split(":")]
                wall_s = parts[-1] + 60 * parts[-2] + (3600 * parts[-3] if len(parts) > 2 else 0)
                if res.returncode != 0:
                    rows.append((n, mb, solver, rss, wall_s, f"exit {res.returncode}", 0, 0, ""))
                    continue
                j = json.loads(res.stdout)
                st = j.get("stats", {})
                note = "memory limit" if st.get("memory_limit_hit") else ""
                rows.append((n, mb, solver, rss, wall_s, j["status"], j["reward"], int(st.get("labels", 0)), note))
                print(rows[-1], flush=True)
    with open(os.path.join(ROOT, f"bench/results/{a.name}.csv"), "w") as c:
        c.write("objects,max_memory_mb,solver,peak_rss_mb,wall_s,status,reward,dp_labels,note\n")
        for r in rows:
            c.write(",".join(str(x) for x in r) + "\n")
    md = [f"| objects x 4 | --max-memory-mb | solver | peak RSS MB | wall s | status | reward | dp labels | |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.0f} | {r[4]:.1f} | {r[5]} | {r[6]:.2f} | {r[7]} | {r[8]} |")
    with open(os.path.join(ROOT, f"bench/results/{a.name}.md"), "w") as m:
        m.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
