// The deterministic MDP of the paper's Sec. III-B, as an explicit reachable state graph.
//
// A state is (current position, set of identified objects); from the known start s0 the actions
// are "go to viewpoint v of an unidentified object and observe it" (cost t + o_v, reward
// r_i * p_v) and "stop" (return to s0, cost t(v, s0), reward 0) into the final absorbing state.
// Every action adds an object, so the graph is acyclic and states are created in topological
// order (by number of identified objects).
#pragma once

#include <cstdint>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp {

struct DmdpState {
  std::uint64_t identified = 0;  ///< bit i: object i identified
  int node = 0;                  ///< current viewpoint node (0 = s0); -1 for the final state
  int first_action = 0;          ///< actions [first_action, first_action + num_actions)
  int num_actions = 0;
};

struct DmdpAction {
  int from = 0;         ///< source state
  int to = 0;           ///< successor state (deterministic: p(s, a, to) = 1)
  int viewpoint = 0;    ///< node observed, 0 for stop
  double cost = 0.0;    ///< C(s, a): travel + observation time (s)
  double reward = 0.0;  ///< R(s, a) = r_i * p_v
};

class Dmdp {
 public:
  /// Builds the reachable graph; throws ProblemTooLarge naming the sizes when the states or
  /// state-action pairs would exceed max_states, or when the graph and its MILP (bytesOf) would
  /// exceed max_memory_mb MiB, naming max_memory_mb (both counted before anything is allocated).
  Dmdp(const SearchProblem& problem, std::size_t max_states, std::size_t max_memory_mb = kDefaultMaxMemoryMb);

  /// Bytes the graph and its MILP.7 (DmdpMilp: column arrays, CLP's copies and its solve) hold
  /// for these many states and state-action pairs. Measured: dmdp-lp's peak RSS grew 830 B a pair
  /// from 8 to 11 objects x 3 viewpoints (35k to 541k pairs, 40 to 464 MB; states ~1/16 of pairs).
  static constexpr double kBytesPerState = 128, kBytesPerPair = 896;
  static double bytesOf(double states, double pairs) { return states * kBytesPerState + pairs * kBytesPerPair; }

  const std::vector<DmdpState>& states() const { return states_; }
  const std::vector<DmdpAction>& actions() const { return actions_; }
  int initialState() const { return 0; }
  int finalState() const { return final_; }

  /// Size of the reachable graph without building it: states, state-action pairs.
  static std::pair<double, double> countReachable(const SearchProblem& problem);

 private:
  std::vector<DmdpState> states_;
  std::vector<DmdpAction> actions_;
  int final_ = 0;
};

}  // namespace osp
