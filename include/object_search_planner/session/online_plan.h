// What the planner node serves after each result, by ~online_policy (doc/DESIGN.md section 9):
// `replan` plans the rest with the one-look model (the solver's plan, one viewpoint per object);
// `replan-multi` with the multi-look open-loop model of core/stochastic/online_policies.h (a
// route may look at an object again from another viewpoint, each look worth its marginal gain),
// the policy the project's Monte-Carlo benchmark ranks best with rollout. The node publishes the
// route; the robot takes its first look and the next result replans: exactly the replan-multi
// policy that object_search_evaluate simulates, run on the robot.
#pragma once

#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/stochastic/online_policies.h"

namespace osp {

/// A route from node 0 of `problem` (original nodes, possibly several of one object) with its
/// times from the start: looks in order, then the drive home.
struct OnlineRoute {
  std::vector<int> nodes;
  std::vector<double> arrival, departure;  ///< per look
  double mission_time = 0.0;               ///< home included (0 for no look)
  double value = 0.0;                      ///< expected reward of the route observed open loop (openLoopValue)
  int rounds = 0;                          ///< planMultiLook's rounds
};

/// The times of `nodes` on `problem` (no budget check).
OnlineRoute timedRoute(const SearchProblem& problem, std::vector<int> nodes);

/// replan-multi's plan from the mission's start (node 0, nothing observed) within options.budget.
OnlineRoute multiLookRoute(const SearchProblem& problem, const OnlinePolicyOptions& options);

}  // namespace osp
