// Alg. 1 of the paper (iterative MILP) and the strategies that choose R_min (its line 6).
#pragma once

#include <string>
#include <vector>

#include "object_search_planner/core/solvers/solver.h"

namespace osp {

/// Strategy names accepted by SolveOptions::strategy ("" = ascending, the paper's loop).
std::vector<std::string> iterativeStrategies();

/// Distinct rewards that some plan collects (sums of r_i * p_v with at most one viewpoint per
/// object), ascending, 0 first; equal within tolerance counts once. ProblemTooLarge above `cap`.
std::vector<double> achievableRewardLevels(const SearchProblem& problem, std::size_t cap = 2'000'000);

/// Solves with MILP.7 under Alg. 1:
///   ascending   R_min = l1, l2, ... until the fastest plan exceeds the budget (the paper's loop)
///   descending  from the largest reward reachable within the budget downwards, in growing steps
///               (top, top-1, top-3, top-7, ...) until a plan fits, then bisection between that
///               plan's reward and the lowest level that did not fit: O(log) MILPs, not one per
///               level (weighted rewards have thousands of levels)
///   bisect      bisection over the reward levels (the fastest time grows with R_min)
///   direct      one MILP with the budget row and the lexicographic objective
/// R_min steps over achievable reward levels; a plan that collects more than R_min skips the
/// levels it already reaches. Every MILP solved is recorded in SolveResult::iterations. Every
/// strategy returns the best plan within the budget that any iteration found (also when a limit
/// stops it), and never less than the greedy-insertion plan or options.initial_plan when stopped.
SolveResult solveIterativeMilp(const SearchProblem& problem, const SolveOptions& options);

/// Work limits besides SolveOptions::time_limit_s (deterministic, for tests and benchmarks).
struct IterativeLimits {
  std::size_t max_milps = 0;  ///< stop after this many MILPs (0 = no limit); the result is then Feasible
};
SolveResult solveIterativeMilp(const SearchProblem& problem, const SolveOptions& options,
                               const IterativeLimits& limits);

}  // namespace osp
