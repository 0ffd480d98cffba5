#!/usr/bin/env python3
"""Writes the 33 small problems of the DP latency rows (bench/small_dp.sh) to bench/data/small_dp/:
3-7 objects with 2-5 viewpoints each (at most 35), Euclidean / speed travel times (+10% detours on
some legs: asymmetric, not metric), p and rewards varied, budget 30-70% of a greedy tour. Fixed
seed: the same files every run. Also replan_4x2.yaml, 4 objects x 2 viewpoints, for the
object_search_evaluate --policy replan row (it is not one of the 33)."""
import math
import os
import random

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "small_dp")


def problem(seed, n_obj=None, n_vp=None):
    rng = random.Random(seed)
    n_obj = n_obj or rng.randint(3, 7)
    width = 6.0 + 2.0 * n_obj
    speed = 0.5
    start = (0.0, 0.0)
    objects = []
    for i in range(n_obj):
        cx, cy = rng.uniform(-width / 2, width / 2), rng.uniform(-width / 2, width / 2)
        vps = []
        for _ in range(n_vp or rng.randint(2, 5)):
            a = rng.uniform(0, 2 * math.pi)
            vps.append((cx + 1.2 * math.cos(a), cy + 1.2 * math.sin(a), a + math.pi,
                        round(rng.uniform(1.0, 3.0), 2), round(rng.uniform(0.6, 1.0), 2)))
        objects.append((f"o{i}", rng.choice([1.0, 1.0, 2.0, 0.5]), vps))
    pts = [start] + [(v[0], v[1]) for _, _, vs in objects for v in vs]
    n = len(pts)
    tt = [[0.0] * n for _ in range(n)]
    for u in range(n):
        for w in range(n):
            if u != w:
                d = math.dist(pts[u], pts[w]) / speed
                tt[u][w] = round(d * (1.1 if rng.random() < 0.2 else 1.0), 3)
    # greedy tour through one viewpoint per object, for the budget
    cur, left, tour = 0, list(range(n_obj)), 0.0
    firsts = []
    k = 1
    for _, _, vs in objects:
        firsts.append(k)
        k += len(vs)
    while left:
        j = min(left, key=lambda j: tt[cur][firsts[j]])
        tour += tt[cur][firsts[j]] + objects[j][2][0][3]
        cur = firsts[j]
        left.remove(j)
    tour += tt[cur][0]
    budget = round(tour * rng.uniform(0.3, 0.7), 2)
    lines = [f"name: small_dp_{seed}", f"budget: {budget}", f"speed: {speed}", "start: {x: 0.0, y: 0.0, yaw: 0.0}", "objects:"]
    for oid, r, vs in objects:
        lines.append(f"  - id: {oid}")
        lines.append(f"    reward: {r}")
        lines.append("    viewpoints:")
        for x, y, yaw, o, p in vs:
            lines.append(f"      - {{x: {x:.3f}, y: {y:.3f}, yaw: {yaw:.3f}, observe_time: {o}, p_success: {p}}}")
    lines.append("travel_time:")
    for row in tt:
        lines.append("  - [" + ", ".join(f"{v}" for v in row) + "]")
    return "\n".join(lines) + "\n"


def main():
    os.makedirs(OUT, exist_ok=True)
    for seed in range(1, 34):
        with open(os.path.join(OUT, f"small_{seed:02d}.yaml"), "w") as f:
            f.write(problem(seed))
    # The memory rows' missions (bench/dp_memory.py): 10-60 objects x 4 viewpoints.
    for n in (10, 20, 40, 60):
        with open(os.path.join(OUT, f"memory_{n}x4.yaml"), "w") as f:
            f.write(problem(6000 + n, n, 4))
    # The replan row's 4 objects x 2 viewpoints (p 0.6-1: the policy replans after misses).
    with open(os.path.join(OUT, "replan_4x2.yaml"), "w") as f:
        f.write(problem(4021, 4, 2))


if __name__ == "__main__":
    main()
