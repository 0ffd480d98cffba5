// `--solver compact-milp`: a polynomial-size MILP over the viewpoint graph solved with CBC.
//   y_v in {0,1}  viewpoint v is visited        x_uw in {0,1}  the robot goes from u to w
//   in(v) = out(v) = y_v for viewpoints, in(s0) = out(s0) <= 1, y_v <= out(s0)
//   sum_{v in V_i} y_v <= 1 (one viewpoint per object)
//   sum t_uw x_uw + sum o_v y_v <= B (budget, with observation times)
//   generalized subtour elimination, lazily: x(delta-(S)) >= y_k for S not holding s0, k in S,
//   separated on LP points by connected components and max-flow / min-cut (a CglCutGenerator)
//   objective: min time - M * reward, M exact for the reward granularity (or two solves).
// Arcs are directed, so asymmetric matrices work as they are.
#pragma once

#include <vector>

#include "object_search_planner/core/solvers/solver.h"

namespace osp {

/// For tests: a limit on the work instead of the clock.
struct CompactMilpSettings {
  int max_cbc_rounds = 0;  ///< > 0: stop after this many CBC solves of the lazy-cut loop (Feasible)
};

class CompactMilpSolver : public Solver {
 public:
  explicit CompactMilpSolver(CompactMilpSettings settings = {}) : settings_(settings) {}
  std::string name() const override { return "compact-milp"; }
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override;

 private:
  CompactMilpSettings settings_;
};

/// A violated generalized subtour elimination cut x(delta-(S)) >= y_k.
struct SubtourCut {
  std::vector<int> set;  ///< S: viewpoint nodes, never the start
  int k = 0;             ///< node of S whose visit the cut links to the start
  double violation = 0;  ///< y_k - x(delta-(S)) at the separated point
};

/// Separates GSECs at a point given by y (per node, y[0] unused) and x (dense N x N, row-major):
/// first connected components of the support graph, then max-flow from s0 to each node k.
std::vector<SubtourCut> separateSubtourCuts(std::size_t num_nodes, const std::vector<double>& y,
                                            const std::vector<double>& x, double tolerance = 1e-6,
                                            std::size_t max_cuts = 50);

/// Smallest g > 0 with every r_i * p_v a multiple of g (so plan rewards differ by >= g), or 0.
double rewardGranularity(const SearchProblem& problem);

}  // namespace osp
