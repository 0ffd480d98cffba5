// The team heuristic (doc/DESIGN.md section 3a): for a team of one, the one-robot HeuristicSolver
// (identical results). For more robots, the tours are built and improved together: greedy
// insertion over all robots by reward per added second, then an iterated local search whose
// moves are the one-robot route moves per tour (2-opt, or-opt, viewpoint re-selection, vns.h on
// each robot's own times), insertion of unvisited objects, replacement of a visited object by a
// more valuable unvisited one, relocation of an object or a run of objects to another robot,
// exchange between tours, 2-opt* (tails exchanged), and random removals as perturbation with
// record-to-record acceptance. Deterministic for a seed and an iteration cap.
#pragma once

#include "object_search_planner/core/solvers/team_solver.h"

namespace osp {

class TeamHeuristicSolver : public TeamSolver {
 public:
  std::string name() const override { return "heuristic"; }
  TeamSolveResult solve(const TeamProblem& problem, const TeamSolveOptions& options) override;
};

}  // namespace osp
