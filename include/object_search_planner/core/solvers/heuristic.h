// Anytime local search for the deterministic problem (the Set Orienteering Problem): greedy
// insertion by reward per added time, then variable neighbourhood search (2-opt, or-opt,
// insert, swap an object in/out, random removals as shaking; a 2-for-1 object swap on each new
// best tour) with exact viewpoint re-selection (given the object order, the best viewpoint of
// each object is a shortest path through the sequence of viewpoint sets; it never lowers an
// object's reward). On tours of more than 16 nodes, insertion slots, 2-opt and or-opt are tried
// only next to each node's nearest tour objects (neighbour lists), not at every position.
// Deterministic for a given seed; stops at the time limit. The moves, each testable on its own,
// are in detail/vns.h.
#pragma once

#include "object_search_planner/core/solvers/solver.h"

namespace osp {

class HeuristicSolver : public Solver {
 public:
  std::string name() const override { return "heuristic"; }
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override;
};

/// Exact viewpoint re-selection: the fastest choice of one viewpoint per object for the given
/// object order (start and end at the start node), optionally only among viewpoints whose reward
/// is at least min_reward[k] at position k. Returns the node sequence, or {} when no choice is
/// allowed and reachable.
std::vector<int> bestViewpointsForOrder(const SearchProblem& problem, const std::vector<int>& object_order,
                                        const std::vector<double>& min_reward = {});

/// The fastest viewpoints for a tour's object order that keep every object's reward (viewpoints
/// differ in p_success): never a lower reward, never a longer time than the tour's own.
std::vector<int> fasterViewpoints(const SearchProblem& problem, const std::vector<int>& nodes);

}  // namespace osp
