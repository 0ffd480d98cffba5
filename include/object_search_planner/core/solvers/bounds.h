// Cheap upper bounds on the reward of any plan, for solvers that cannot prove optimality.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"

namespace osp {

/// Fractional knapsack relaxation: a tour spends, at each visited viewpoint, its observation time
/// plus half of the arcs in and out of it, so object j weighs at least the minimum over its
/// viewpoints v of o_v + (min arc into v + min arc out of v) / 2 (arcs from other objects or the
/// start), the start half of its cheapest arcs; j is worth at most r_j * max_v p_v. O(N^2);
/// valid for asymmetric and non-metric matrices. Returns 0 when nothing fits.
double knapsackRewardBound(const SearchProblem& problem, double budget);

/// LP bound of an object-level relaxation: one node per object (arc i->j costs the cheapest
/// travel between any of their viewpoints, observing costs the cheapest observation time, the
/// reward the best viewpoint's), the compact arc model's linear relaxation with GSECs separated
/// by max-flow and re-solved until none is violated or time runs out. Every tour maps to a
/// cheaper object tour, so the LP value bounds every plan's reward; a real tour must connect its
/// objects to the start, which the knapsack bound ignores. O(objects^2) columns, independent of
/// the number of viewpoints. nullopt if not even the first LP finished in time_limit_s.
struct LpBound {
  double value = 0.0;
  int cut_rounds = 0;      ///< LP solves after the first
  int cuts = 0;            ///< GSECs added
  bool converged = false;  ///< no violated GSEC left
  // objectRewardBound only:
  double lp_value = 0.0;  ///< the relaxation's value after the cut loop (value <= lp_value)
  bool branched = false;  ///< CBC's branch-and-cut ran and its bound is in value
  bool proven = false;    ///< the object-level model was solved to optimality
  int nodes = 0;          ///< branch-and-cut nodes
};
std::optional<LpBound> lpRewardBound(const SearchProblem& problem, double budget, double time_limit_s);

/// Stronger object-level bounds: the models of ObjectBoundModel, their LP solved with GSECs (over
/// the objects) separated until none is violated; with `branch_and_cut`, CBC (in a child process,
/// cbc_milp.h) then solves the model as a MILP from `start` (a plan), the GSEC generator
/// completing it lazily (and the cuts an integer solution slipped past added as rows, CBC run
/// again). CBC's proven objective bound, the search finished or not, bounds every plan: every
/// plan maps to a point of each model. Stops within time_limit_s; nullopt if no LP finished.
enum class ObjectBoundModel {
  /// lpRewardBound's: one node per object, its cheapest arcs, observation and best reward.
  Objects,
  /// Each object keeps its viewpoints as choice variables (reward r * p_v, observation o_v of
  /// the chosen one), and every arc u -> v between objects I -> J is charged in two budget rows:
  /// as the fastest arc from u into any viewpoint of J, and as the fastest arc from any viewpoint
  /// of I into v (both at most t(u, v)). ~2 x viewpoints x objects columns.
  ArcEnds,
  /// Each object keeps its viewpoints and each viewpoint pair its own arc: the problem itself,
  /// GSECs over the objects (~viewpoints^2 columns, those no tour in the budget uses left out).
  Viewpoints,
};
struct ObjectBoundSettings {
  ObjectBoundModel model = ObjectBoundModel::Viewpoints;
  bool branch_and_cut = true;
  std::optional<Plan> start;
  std::vector<std::string> cbc_args;  ///< more CbcMain1 arguments (CbcSettings::extra_args)
};
std::optional<LpBound> objectRewardBound(const SearchProblem& problem, double budget, double time_limit_s,
                                         const ObjectBoundSettings& settings = {});

}  // namespace osp
