// Cheap upper bounds on the reward of any plan, for solvers that cannot prove optimality.
#pragma once

#include "object_search_planner/core/problem.h"

namespace osp {

/// Fractional knapsack relaxation: a tour spends, at each visited viewpoint, its observation time
/// plus half of the arcs in and out of it, so object j weighs at least the minimum over its
/// viewpoints v of o_v + (min arc into v + min arc out of v) / 2 (arcs from other objects or the
/// start), the start half of its cheapest arcs; j is worth at most r_j * max_v p_v. O(N^2);
/// valid for asymmetric and non-metric matrices. Returns 0 when nothing fits.
double knapsackRewardBound(const SearchProblem& problem, double budget);

}  // namespace osp
