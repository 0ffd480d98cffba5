// adaptive-milp: the paper's route for stochastic identification (core/stochastic/policy.h).
//
// The history MDP is enumerated: a state is (position, time used, identified objects, used
// viewpoints); time is part of the state, so the MDP is acyclic and every state is visited at
// most once per run. An action observes from one viewpoint (success with p_v: the object's
// reward, the object leaves; failure with 1 - p_v: the viewpoint is used up) or goes home.
// Over occupation measures x(s,a) and binary action indicators d(s,a) (Dolgov and Durfee 2005):
//   maximise   sum r(s,a) x(s,a)                       (r = p_v r_i: the expected reward)
//   subject to sum_a x(s,a) - sum_{s',a'} P(s | s',a') x(s',a') = [s = s0]   (flow)
//              x(s,a) <= X_max(s) d(s,a), sum_a d(s,a) <= 1   (deterministic policy; X_max(s) is
//                the most probability any policy puts on s, <= 1: each state is visited at most
//                once per run; d only where a state has a choice)
//              every-branch mode: only actions whose both outcomes can still get home within
//                B (recursively, through other viewpoints on non-metric matrices) are in the MDP;
//              expected mode: sum c(s,a) x(s,a) <= B   (the paper's CMDP; branches may overrun)
// then a second MILP with the reward fixed at its optimum minimises the expected mission time
// (lexicographic order). min_reward > 0: the fastest policy with expected reward >= min_reward.
// Actions no policy within the budget can take are left out (the shortest way home from the
// viewpoint; in expected mode weighted by the history's probability), exactly.
// Exact but exponential: small instances only (ProblemTooLarge above max_states). CBC runs in a
// child process (solveWithCbc); a time limit or cancel returns the best policy so far (Feasible).
#pragma once

#include "object_search_planner/core/solvers/solver.h"

namespace osp {

/// SolveResult: `policy` the optimal policy, `plan` its all-success branch, `reward` and
/// `mission_time` the policy's EXPECTED reward and mission time; stats expected_reward,
/// expected_mission_time, worst_mission_time, expected_looks, states, columns, ...
class AdaptiveMilpSolver : public Solver {
 public:
  std::string name() const override { return "adaptive-milp"; }
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override;
};

}  // namespace osp
