// Exact solver: forward label-setting dynamic programming over the acyclic DMDP of the paper's
// Sec. III-B (states = identified-object set x current viewpoint), i.e. the Bellman recursion
// (Eq. 1, gamma = 1) evaluated in topological order (by number of identified objects).
//
// Each state keeps the Pareto set of (time, reward) labels, so the result is the exact
// lexicographic optimum of doc/DESIGN.md section 3 for any non-negative matrix and any p_v, r_i.
// Pruning: the budget (with a lower bound on the time back to the start), dominance within a
// state, and a completion bound: a fractional knapsack over the objects not yet identified that
// are still reachable within the budget (each weighs a lower bound on its added time, is worth
// r_j times its best reachable p_v), against the incumbent; and a bound over (node, remaining
// time): the most reward a walk from the label's node back to the start can collect in the time
// left, objects not repeating within three consecutive stops, precomputed once on integer time
// steps (each arc rounded down to whole steps of at most its cost, so exact for any non-negative
// matrix; not used when a zero-cost arc or the table's size limits forbid it). The table is built
// only once the labels have cost about what it will: small problems finish without it.
#pragma once

#include <cstdint>
#include <optional>

#include "object_search_planner/core/solvers/solver.h"

namespace osp {

/// Tuning for tests and experiments; the defaults are what makeSolver("dp") uses.
struct DpSettings {
  /// Build the walk-bound table once this many labels exist (none: once the labels have cost
  /// about what the table will, so small problems never build it). 0: at the start.
  std::optional<std::size_t> walk_bound_after_labels;
};

class DpSolver : public Solver {
 public:
  explicit DpSolver(DpSettings settings = {}) : settings_(settings) {}
  std::string name() const override { return "dp"; }
  /// Throws ProblemTooLarge above 64 objects or when the labels exceed options.max_states (an
  /// explicit cap; 0: none). The memory limit (options.max_memory_mb, dpMemorySplit) stops the
  /// search instead: the answer is then Feasible with the best plan found, says so in its message
  /// and stats["memory_limit_hit"]. A search stopped by time or memory without options.initial_plan
  /// answers at least the plan of a quick heuristic pass (10% of the time limit is kept for it).
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override;

 private:
  DpSettings settings_;
};

struct DpMemorySplit {
  std::size_t storage_bytes = 0;       ///< labels (40 B) and state-table slots (24 B), as allocated
  std::size_t walk_bound_entries = 0;  ///< the walk-bound table's entries (20 B; at most a tenth)
};
/// How the DP divides max_memory_mb: what it stores never exceeds it, whatever the machine has free.
DpMemorySplit dpMemorySplit(std::size_t max_memory_mb);

/// All-pairs lower bound on the time from node u (after observing there) to node w (observation at w
/// included) over any sequence of viewpoints, row-major N x N.
std::vector<double> shortestPathClosure(const SearchProblem& problem);

/// Lower bound on the time from each node (after observing there) back to the start over any
/// sequence of further viewpoints: shortest paths with arc cost t(u,w) + o_w. Still a lower bound
/// when the matrix violates the triangle inequality, where t(v, start) is not one.
std::vector<double> returnTimeLowerBounds(const SearchProblem& problem);

}  // namespace osp
