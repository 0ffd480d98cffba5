#!/usr/bin/env python3
"""How well the heuristic's neighbour lists find a node's nearest tour nodes (issue 17).

For each SOP file: tours that visit a random half of the sets at a random viewpoint each (fixed
seed); for every tour node w, the kMoveNeighbours = 8 tour positions the old lists returned (sets
ordered by the round trip from w to their NEAREST viewpoint) against the 8 tour nodes truly
nearest to w. Prints the mean overlap (1.0 = the lists find the true neighbours).
  python3 bench/random_cluster_neighbours.py FILE.sop...
"""
import math
import random
import sys


def read_sop(path):
    coords, sets, section = {}, [], None
    for line in open(path):
        f = line.split()
        if not f:
            continue
        if f[0] == "NODE_COORD_SECTION":
            section = "c"
        elif f[0].startswith("GTSP_SET_SECTION"):
            section = "s"
        elif section == "c":
            coords[int(f[0])] = (float(f[1]), float(f[2]))
        elif section == "s":
            sets.append([int(v) for v in f[2:]])
    return coords, sets[1:]  # set 0: the depot


def main():
    k = 8
    for path in sys.argv[1:]:
        coords, sets = read_sop(path)
        d = lambda a, b: math.ceil(math.dist(coords[a], coords[b]))
        rng = random.Random(1)
        overlap, count = 0.0, 0
        for _ in range(5):
            chosen = rng.sample(range(len(sets)), len(sets) // 2)
            tour = {j: rng.choice(sets[j]) for j in chosen}
            for j, w in tour.items():
                nearest_vp = sorted(tour, key=lambda o: min(2 * d(w, v) for v in sets[o]))[:k]
                true = sorted(tour, key=lambda o: d(w, tour[o]))[:k]
                overlap += len(set(nearest_vp) & set(true)) / k
                count += 1
        print(f"{path.rsplit('/', 1)[-1]}: overlap {overlap / count:.2f}")


if __name__ == "__main__":
    main()
