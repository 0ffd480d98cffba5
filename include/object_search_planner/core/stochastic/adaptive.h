// The exact optimal adaptive policy for stochastic identification (core/stochastic/policy.h):
// dynamic programming over the history, memoised per state = (position, the viewpoints still
// usable; an identified object or one out of looks has all of its viewpoints marked used), packed
// in one 64-bit word. The value of a state is a step function of the time left (more time is
// never worse): each stored piece is the exact optimum on an interval [lo, hi) of remaining time:
// lo is where the chosen option's value starts (values only grow with time, so no rival gains
// below it), hi the first point above where the chosen option changes or a rival could win (its
// own value changes and its upper bound reaches the best). Options whose upper bound (sum of r_i (1 - prod (1 - p_v))
// over the unused viewpoints still reachable and back home, per shortest paths) cannot reach the best value are pruned
// without being expanded. Exact for any real-valued times (no grid): the intervals' ends are sums of the problem's
// times, so integer times give integer ends and few pieces.
#pragma once

#include <cstddef>

#include "object_search_planner/core/solvers/solver.h"

namespace osp {

/// Value pieces stored at most (40 bytes each plus the hash table): 1-1.5 GB at the cap.
constexpr std::size_t kDefaultAdaptiveMaxStates = 20'000'000;

/// Value pieces that fit max_memory_mb (MiB), counted as allocated at worst (192 bytes a piece,
/// growth included, beyond the table's first 768 KiB); the solver stores at most the smaller of
/// this and max_states.
std::size_t adaptiveMemoryCap(std::size_t max_memory_mb);

/// `adaptive`: maximises the expected reward with every outcome branch home within the budget,
/// then minimises the expected mission time. SolveResult::policy is the policy DAG, `plan` its
/// all-success branch (a sub-policy reached again with the same state and times is shared, e.g.
/// after "found" and "out of looks"); stats hold expected_reward, expected_mission_time,
/// worst_mission_time, expected_looks, branches (all from evaluatePolicy, which re-checks every
/// branch: a violation is a SolverError), policy_nodes, states, value_pieces, expansions,
/// memo_hits, pruned_options, memory_mb, memory_limit_mb, memory_limit_hit. Throws
/// ProblemTooLarge above options.max_states value pieces (default kDefaultAdaptiveMaxStates) or
/// 58 viewpoints; at the time limit, on cancel or when the pieces fill max_memory_mb
/// (adaptiveMemoryCap; stats.memory_limit_hit, a message naming max_memory_mb) returns the
/// heuristic's one-look plan as a policy (Feasible).
class AdaptiveSolver : public Solver {
 public:
  std::string name() const override { return "adaptive"; }
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override;
};

}  // namespace osp
