#!/usr/bin/env bash
# Rebuilds bench/README.md from bench/README.head.md, bench/README.notes.md and the results.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
{
  cat bench/README.head.md
  echo
  echo "## Summary tables (python3 bench/summarize.py)"
  /usr/bin/python3 bench/summarize.py
  echo
  cat bench/README.prove.md
  echo
  echo "### auto on the 101-200-node files at T60 and T80 (60 s per file)"
  echo
  cat bench/results/auto_sop_200_t6080.md
  echo
  echo "## Random robot missions (bench_missions, auto with a 60 s limit)"
  echo
  cat bench/results/missions.md
  echo
  echo '![auto on random missions](results/missions.png)'
  echo
  cat bench/README.bound.md
  echo
  cat bench/README.dpmem.md
  echo
  echo "### dp against b3cf8a2 (bench/small_dp.py)"
  echo
  cat bench/results/small_dp.md
  echo
  echo "### dp against fa20af4"
  echo
  cat bench/results/small_dp_vs_main.md
  echo
  echo "### Peak RSS, 10 s (bench/dp_memory.py --time-limit 10)"
  echo
  cat bench/results/dp_memory.md
  echo
  echo "### Peak RSS, the 60-object case at 40 s (bench/dp_memory.py --time-limit 40 --objects 60 --name dp_memory_60)"
  echo
  cat bench/results/dp_memory_60.md
  echo
  echo "## The planner node under load (bench/node_latency.py)"
  echo
  cat bench/results/node_latency.md
  echo
  cat bench/README.nodemem.md
  echo
  cat bench/results/node_memory.md
  echo
  echo "### The 60-candidate DP case (budget 150 s, timeouts 10 and 30 s)"
  echo
  cat bench/results/node_memory_dp60.md
  echo
  cat bench/README.nodeteam.md
  echo
  cat bench/results/node_team.md
  echo
  echo "## Map to problem (bench_mapping)"
  echo
  cat bench/results/mapping.md
  echo
  echo "## Perception (bench_perception)"
  echo
  cat bench/results/perception.md
  echo
  echo "## Stochastic identification: the adaptive policy (bench_adaptive)"
  echo
  cat bench/README.adaptive.md
  echo
  cat bench/results/adaptive.md
  echo
  echo "## Stochastic identification (bench_stochastic)"
  echo
  cat bench/README.stochastic.md
  echo
  echo "### Against the exact adaptive optimum: 4-8 objects x 2-4 viewpoints"
  echo
  cat bench/results/stochastic_small.md
  echo
  echo "### 20, 50 and 100 objects: the scalable policies against each other"
  echo
  cat bench/results/stochastic_large.md
  echo
  echo "## Random-cluster SOP instances (make_random_cluster, bench_sop --dir)"
  echo
  cat bench/README.randomcluster.md
  echo
  cat bench/README.team.md
  echo
  cat bench/README.team_exact.md
  echo
  cat bench/README.notes.md
} > bench/README.md
