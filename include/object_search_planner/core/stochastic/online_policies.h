// Policies for stochastic identification that scale to hundreds of objects (issue 15): they decide
// the next move from the mission's history as it unfolds instead of holding a whole policy tree.
// The model is the one of policy.h: each look at object i from viewpoint v identifies it with
// probability p_v; a viewpoint is observed at most once, an object at most max_looks times, and
// every outcome branch must be back home (node 0) within the budget.
//
//  - replan:       after every outcome, plan the rest with the deterministic one-look model (what
//                  the ROS executor does) and take the first step;
//  - replan-multi: the same with the multi-look open-loop model (several looks per object, each
//                  worth its marginal gain; see multiLookProblem and planMultiLook);
//  - open-loop:    one multi-look plan at the start, executed without replanning (looks at
//                  objects identified meanwhile are skipped);
//  - adaptive:     a Policy tree (SolveResult::policy), followed branch by branch;
//  - rollout:      one step of lookahead on replan-multi: each candidate next look (the plan's and
//                  the nearest others) is worth p (r + V(found)) + (1 - p) V(missed), V the
//                  multi-look plan's value from that outcome; 2 plans per candidate per decision.
//
// Every planning policy keeps a committed route whose time (from the current node, back home) fits
// what is left of the budget, and only replaces it by a new plan that fits too. Skipping looks at
// identified objects never lengthens the route: the robot goes to the next look by the shortest
// way through the skipped viewpoints (passing them without observing, in the planned order), which
// with non-metric travel times may be the planned route itself.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/stochastic/policy.h"

namespace osp {

/// What has happened so far on one mission.
struct MissionState {
  int here = 0;                  ///< current node (0 = start/home)
  double time_used = 0.0;        ///< s since the mission start
  std::vector<char> identified;  ///< per object
  std::vector<char> used;        ///< per node: observed already (a failed look uses it up)
  std::vector<int> looks;        ///< per object: observations made
  static MissionState start(const SearchProblem& problem);
};

/// The next move: observe `node`, or only pass through it (`observe` false: a skipped look on the
/// planned route), or go home (`node` < 0), which ends the mission.
struct Move {
  int node = -1;
  bool observe = true;
  bool home() const { return node < 0; }
};

class OnlinePolicy {
 public:
  virtual ~OnlinePolicy() = default;
  virtual std::string name() const = 0;
  /// A new mission starts (state = MissionState::start).
  virtual void begin() = 0;
  virtual Move next(const MissionState& state) = 0;
  /// The look at `node` (just returned by next) identified its object or not.
  virtual void observed(int node, bool identified) = 0;
  /// A copy in the same mission state (to follow both outcomes of a look).
  virtual std::unique_ptr<OnlinePolicy> clone() const = 0;
};

struct OnlinePolicyOptions {
  double budget = 0.0;
  int max_looks = kUnlimitedLooks;
  std::string solver = "auto";                      ///< makeSolver name for the planning policies
  double time_limit_s = 1.0;                        ///< per (re)plan
  std::size_t max_memory_mb = kDefaultMaxMemoryMb;  ///< per (re)plan (SolveOptions::max_memory_mb)
  unsigned seed = 1;
  /// The heuristic stops when it stops improving (a decision within a fraction of the limit).
  bool stop_on_stagnation = true;
  /// rollout: next looks compared per decision (the committed route's and the nearest others).
  int rollout_candidates = 4;
};

/// Replaces every travel time by the shortest path through other nodes (Floyd-Warshall). On such
/// a matrix passing a viewpoint never shortens a leg, so the policies here move exactly as a
/// Policy tree can (policy.h has no pass-through move): the setting to compare them with it.
void closeUnderShortestPaths(SearchProblem& problem);

/// Names accepted by makeOnlinePolicy: adaptive, replan, replan-multi, open-loop, rollout.
std::vector<std::string> onlinePolicyNames();

/// Throws InputError for an unknown name, an adaptive policy without a tree, or bad options. The
/// problem (and the tree) must outlive the policy.
std::unique_ptr<OnlinePolicy> makeOnlinePolicy(const std::string& name, const SearchProblem& problem,
                                               const OnlinePolicyOptions& options, const Policy* tree = nullptr);

/// The deterministic problem left at `state`: node 0 leaves from the current node (its row is the
/// current node's outgoing arcs) and is home for the arcs into it; identified objects, objects
/// without looks left and used viewpoints are dropped. Solve it with budget - time_used.
struct RemainingProblem {
  SearchProblem problem;
  std::vector<int> original_node;  ///< per node of `problem` (0 -> the current node)
};
RemainingProblem remainingProblem(const SearchProblem& problem, const MissionState& state, int max_looks);

/// The multi-look open-loop model as a deterministic problem with additive rewards, built in
/// rounds. An open-loop route that looks at object i from the viewpoint set S_i (and skips the
/// rest once i is identified) collects r_i (1 - prod_{S_i} (1 - p)) in expectation, whatever
/// the order. Given the looks `fixed[i]` an earlier round chose for i (original nodes), object i
/// becomes one pseudo-object per fixed look f_k (that one viewpoint, worth its marginal gain
/// r_i p_{f_k} prod_{j<k} (1 - p_{f_j})) and, while it has looks left, one more pseudo-object
/// whose alternatives are its other unused viewpoints w, worth r_i p_w prod_k (1 - p_{f_k}). With
/// no fixed looks this is the one-look problem. A route's pseudo-rewards sum to its exact
/// open-loop value when it keeps every fixed look, and to less otherwise (a lower bound).
/// planMultiLook solves round after round, fixing the looks each round chose.
struct MultiLookProblem : RemainingProblem {
  std::vector<int> source_object;  ///< per object of `problem`: the original object it stands for
  std::vector<char> open;          ///< per object of `problem`: the new-look pseudo-object
};
MultiLookProblem multiLookProblem(const SearchProblem& problem, const MissionState& state, int max_looks,
                                  const std::vector<std::vector<int>>& fixed);

/// Exact expected reward of an open-loop route (original nodes, observed in order, looks at
/// identified objects skipped) from `state`: sum over objects of r_i (1 - prod (1 - p)).
double openLoopValue(const SearchProblem& problem, const MissionState& state, const std::vector<int>& route);

/// A multi-look plan from `state` (up to `kMultiLookRounds` rounds, each with a share of the time
/// limit, each seeded with the last round's route; the best route by open-loop value is kept):
/// the route (original nodes), what the reduction claims for it (the pseudo-rewards' sum in its
/// round), whether it kept every fixed look (then the claim is exact) and its open-loop value.
/// `seed_route` (original nodes) gives the first round's fixed looks and incumbent.
constexpr int kMultiLookRounds = 4;
struct MultiLookPlan {
  std::vector<int> route;
  double claimed_value = 0.0;
  bool claim_exact = true;
  double open_loop_value = 0.0;
  int rounds = 0;
};
MultiLookPlan planMultiLook(const SearchProblem& problem, const MissionState& state, const OnlinePolicyOptions& options,
                            const std::vector<int>& seed_route = {});

}  // namespace osp
