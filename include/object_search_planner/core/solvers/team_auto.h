// `auto` for teams (doc/DESIGN.md section 3a): a team of one is the one-robot auto (identical
// results); more robots: the team heuristic for an incumbent, then the exact team solver
// `branch-price` when it is registered, warm-started from it, its bound reported; otherwise the
// heuristic for the whole time.
#pragma once

#include "object_search_planner/core/solvers/team_solver.h"

namespace osp {

class TeamAutoSolver : public TeamSolver {
 public:
  std::string name() const override { return "auto"; }
  TeamSolveResult solve(const TeamProblem& problem, const TeamSolveOptions& options) override;
};

}  // namespace osp
