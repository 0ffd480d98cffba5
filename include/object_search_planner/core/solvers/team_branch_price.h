// The exact team solver `branch-price` (doc/DESIGN.md section 3a): a set-packing master over
// single-robot tours (columns), each object in one tour at most, each class of identical robots
// (same profile, start, home, budget) at most its count of tours; its LP by CLP; pricing per class
// by an elementary label-setting search (ESPPRC) on the class's own times with the duals as
// prizes, dominance and a fractional-knapsack completion bound, a capped heuristic pass first and
// the exact pass last; branching on "object visited or not"; CBC over the generated columns
// (in a child process) for incumbents. The Lagrangian (Farley) bound LP + sum over classes of
// count x max(0, best reduced profit bound) holds at any time, so a limit still gives a bound.
// The reward is proven; the sum of times among plans of that reward is not (see DESIGN 3a).
#pragma once

#include <cstddef>

#include "object_search_planner/core/solvers/team_solver.h"

namespace osp {

/// Counts that stop the solve (besides time_limit_s and cancel), for tests and experiments.
struct BranchPriceLimits {
  std::size_t max_nodes = 1'000'000;               ///< branch-and-bound nodes
  std::size_t max_labels_per_pricing = 2'000'000;  ///< exact pricing labels, per call
  std::size_t max_objects = 256;                   ///< larger teams: ProblemTooLarge
};

class TeamBranchPriceSolver : public TeamSolver {
 public:
  explicit TeamBranchPriceSolver(BranchPriceLimits limits = {}) : limits_(limits) {}
  std::string name() const override { return "branch-price"; }
  TeamSolveResult solve(const TeamProblem& problem, const TeamSolveOptions& options) override;

 private:
  BranchPriceLimits limits_;
};

}  // namespace osp
