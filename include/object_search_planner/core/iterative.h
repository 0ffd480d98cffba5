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
///   descending  from the largest reward reachable within the budget down to the first that fits
///   bisect      bisection over the reward levels (the fastest time grows with R_min)
///   direct      one MILP with the budget row and the lexicographic objective
/// R_min steps over achievable reward levels; a plan that collects more than R_min skips the
/// levels it already reaches. Every MILP solved is recorded in SolveResult::iterations.
SolveResult solveIterativeMilp(const SearchProblem& problem, const SolveOptions& options);

}  // namespace osp
