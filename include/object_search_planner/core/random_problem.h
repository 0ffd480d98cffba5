// Random problems shaped like robot missions, for benchmarks and demos: objects scattered over a
// floor, each with viewpoints on a ring around it; travel times are Euclidean / speed, or, with
// `grid_like`, Manhattan-like detours around walls (asymmetric and non-metric).
#pragma once

#include "object_search_planner/core/problem.h"

namespace osp {

struct RandomMissionSpec {
  int objects = 6;
  int viewpoints_per_object = 3;
  double width_m = 20.0;
  double speed = 0.5;         ///< m/s
  double observe_time = 2.0;  ///< s
  bool unit_rewards = true;   ///< r = 1, p = 1 (the paper's deterministic case)
  bool grid_like = false;
  unsigned seed = 1;
};

SearchProblem makeRandomMission(const RandomMissionSpec& spec);

/// The missions of bench/README.md's tables (bench_missions, bench_bounds) and of the tests that
/// mirror them: `objects` objects with `viewpoints` viewpoints each, grid-like travel on a floor
/// 10 sqrt(objects) m wide, rewards 1-3.
SearchProblem gridMission(int objects, int viewpoints, unsigned seed);
/// The tables' seed for a size: 100 objects + viewpoints, + 7919 per extra seed.
unsigned benchMissionSeed(int objects, int viewpoints, int extra_seed = 0);
/// Their budget: 40% of a greedy tour through every object.
double gridMissionBudget(const SearchProblem& mission);

}  // namespace osp
