// Adaptive policies for stochastic identification (doc/DESIGN.md section 6).
//
// Model: observing object i from viewpoint v identifies it with probability p_v, independently of
// every other observation. Success collects r_i and the object leaves; failure uses v up (at most
// one observation per viewpoint) and the object stays, so another of its viewpoints may be tried,
// up to `max_looks` observations per object. Every outcome branch must be back at the start
// (node 0) within the budget. A policy maps the history to the next viewpoint or "go home".
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"

namespace osp {

/// No cap on the observations of one object.
constexpr int kUnlimitedLooks = std::numeric_limits<int>::max();

/// One decision of a policy: go to `object`'s `viewpoint`, arriving at `arrival` (s since the
/// mission start on this branch), observe, then continue with `on_success` or `on_failure`
/// (indices into Policy::nodes; -1 = go home). Children may be shared (a DAG): a sub-policy
/// depends only on the state it starts from, and every path into a node has the same state.
struct PolicyNode {
  int object = 0;
  int viewpoint = 0;
  double arrival = 0.0;
  int on_success = -1;
  int on_failure = -1;
};

struct Policy {
  std::vector<PolicyNode> nodes;
  int root = -1;  ///< -1: stay home
  bool empty() const { return root < 0; }
};

/// Exact expectations of a policy (linear in the number of DAG nodes).
struct PolicyEvaluation {
  bool valid = true;
  std::string error;  ///< why the policy is invalid (first problem found)
  double expected_reward = 0.0;
  double expected_mission_time = 0.0;  ///< over all outcome branches
  double worst_mission_time = 0.0;     ///< the longest branch, back home
  double expected_looks = 0.0;         ///< observations per mission, in expectation
  std::size_t branches = 0;            ///< leaves of the unfolded tree (saturates at SIZE_MAX)
};

/// What a policy solver (adaptive, adaptive-milp) reports with its policy, typed
/// (SolveResult::policy_summary): its exact expectations and its size.
struct PolicySummary {
  double expected_reward = 0.0;
  double expected_mission_time = 0.0;  ///< over all outcome branches
  double worst_mission_time = 0.0;     ///< the longest branch, back home
  double expected_looks = 0.0;         ///< observations per mission, in expectation
  std::size_t policy_nodes = 0;        ///< nodes of the DAG (Policy::nodes)
  std::size_t branches = 0;            ///< leaves of the unfolded tree (saturates at SIZE_MAX)
  /// Proven upper bound on the expected reward of any policy, when the solver has one.
  std::optional<double> expected_reward_bound;
};

/// Checks every branch of the policy against the model (viewpoints exist, each used once on a
/// branch, identified objects not observed again, at most `max_looks` per object, arrivals
/// equal the travel times along the branch, every branch home within `budget`) and computes the
/// exact expectations. `valid` is false with `error` naming the branch's problem otherwise.
PolicyEvaluation evaluatePolicy(const SearchProblem& problem, const Policy& policy, double budget,
                                int max_looks = kUnlimitedLooks);

/// The summary of `policy` from its evaluation (no bound).
PolicySummary summarizePolicy(const Policy& policy, const PolicyEvaluation& evaluation);

/// The latest time any branch below `node` (inclusive) is back home, from the arrivals stored in
/// the policy; branches of probability 0 (after a certain success) are not counted. -1 = home now.
double latestReturnBelow(const SearchProblem& problem, const Policy& policy, int node);

/// The sub-policy starting at `node`, with its nodes renumbered (for storage or publishing).
Policy subPolicy(const Policy& policy, int node);

/// The branch where every observation succeeds, as a deterministic plan.
Plan allSuccessBranch(const Policy& policy);

/// A policy that follows `plan` whatever happens (one look per object; the plan's next step after
/// both outcomes). Its value is the plan's value r_i p_v summed.
Policy policyFromPlan(const SearchProblem& problem, const Plan& plan);

}  // namespace osp
