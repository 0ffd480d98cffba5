// The deterministic object-search problem of doc/DESIGN.md section 3: a start, objects with rewards
// and viewpoints, a travel-time matrix over {start} + all viewpoints, and plans over it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "object_search_planner/core/geometry.h"

namespace osp {

struct Viewpoint {
  Pose2D pose;
  double observe_time = 0.0;  ///< seconds spent observing, >= 0
  double p_success = 1.0;     ///< identification probability, in (0, 1]
  /// Its pose's index among the candidate's sampled poses (ProblemBuilder; stable while the map
  /// and the candidate stay): what a view id names. -1 when the viewpoint is not from a map.
  int sample = -1;
};

struct SearchObject {
  std::string id;
  double reward = 1.0;  ///< > 0
  std::vector<Viewpoint> viewpoints;
};

/// The node numbering of every problem: node 0 is the start, the viewpoints follow object by
/// object in file order (node -> object, -1 for the start; object -> its first node). Throws
/// InputError above kMaxProblemNodes.
void indexNodes(const std::vector<SearchObject>& objects, std::vector<int>& node_object, std::vector<int>& first_node);
/// Sum over objects of r_i times its best p_v: no plan, of one robot or a team, collects more.
double maxRewardOf(const std::vector<SearchObject>& objects);

/// Node 0 is the start; viewpoints follow object by object in file order.
class SearchProblem {
 public:
  std::string name;
  Pose2D start;
  std::optional<double> budget;  ///< budget (s) from the file, if any; solvers take theirs from options
  std::vector<SearchObject> objects;

  /// Builds the node index (call after objects change) and fills the matrix with Euclidean
  /// distance / speed when `travel` is empty.
  void finalize(double speed_for_euclidean = 1.0);

  std::size_t numNodes() const { return node_object_.size(); }
  std::size_t numObjects() const { return objects.size(); }
  std::size_t numViewpoints() const { return node_object_.empty() ? 0 : node_object_.size() - 1; }

  /// Node index of viewpoint `vp` of object `obj`.
  int node(int obj, int vp) const { return first_node_[obj] + vp; }
  /// Object of a node (-1 for the start).
  int objectOf(int node) const { return node_object_[node]; }
  /// Index of a node within its object's viewpoint list (-1 for the start).
  int viewpointIndexOf(int node) const { return node_object_[node] < 0 ? -1 : node - first_node_[node_object_[node]]; }
  const Viewpoint& viewpointAt(int node) const {
    return objects[node_object_[node]].viewpoints[viewpointIndexOf(node)];
  }
  double observeTime(int node) const { return node == 0 ? 0.0 : viewpointAt(node).observe_time; }
  /// Reward collected by observing from `node`: r_i * p_v.
  double nodeReward(int node) const {
    return node == 0 ? 0.0 : objects[node_object_[node]].reward * viewpointAt(node).p_success;
  }
  const Pose2D& poseOf(int node) const { return node == 0 ? start : viewpointAt(node).pose; }

  double travel(int from, int to) const { return travel_[static_cast<std::size_t>(from) * numNodes() + to]; }
  void setTravel(int from, int to, double t) { travel_[static_cast<std::size_t>(from) * numNodes() + to] = t; }
  /// Row-major (numNodes x numNodes) matrix; empty until set or finalized.
  std::vector<double>& travelMatrix() { return travel_; }
  const std::vector<double>& travelMatrix() const { return travel_; }
  /// True when t(u,w) == t(w,u) for all pairs.
  bool isSymmetric() const;
  /// Sum of all object rewards weighted by their best p_success: an upper bound on any plan's reward.
  double maxReward() const;

 private:
  std::vector<double> travel_;
  std::vector<int> node_object_;
  std::vector<int> first_node_;
};

/// Throws InputError naming the field when the problem breaks the rules of doc/DESIGN.md section 3
/// (ids, rewards, probabilities, times, matrix size, finite numbers). Expects finalize() done.
void validateProblem(const SearchProblem& problem);
/// The object rules of validateProblem alone (ids, rewards, viewpoints' poses, times, p_success).
void validateObjects(const std::vector<SearchObject>& objects);

struct PlanStep {
  int object = 0;     ///< index into SearchProblem::objects
  int viewpoint = 0;  ///< index into that object's viewpoints
};

/// An ordered list of viewpoints, at most one per object; the return to start is implicit.
struct Plan {
  std::vector<PlanStep> steps;
};

struct PlanEvaluation {
  bool valid = true;
  std::string error;  ///< why the plan is invalid
  double mission_time = 0.0;
  double reward = 0.0;
  std::vector<double> arrival;    ///< per step
  std::vector<double> departure;  ///< per step (arrival + observe time)
};

/// Mission time and reward of any plan, exactly as doc/DESIGN.md section 3 defines them.
PlanEvaluation evaluatePlan(const SearchProblem& problem, const Plan& plan);

/// The problem without the viewpoints `drop` selects (and without objects left with none); the
/// travel times between the remaining nodes are kept.
SearchProblem withoutViewpoints(const SearchProblem& problem,
                                const std::function<bool(int object, const Viewpoint&)>& drop);

/// Plan from a node sequence (start excluded).
Plan planFromNodes(const SearchProblem& problem, const std::vector<int>& nodes);
std::vector<int> nodesOfPlan(const SearchProblem& problem, const Plan& plan);

/// Largest start + viewpoint count accepted (the dense matrix then takes 3.2 GB).
constexpr std::size_t kMaxProblemNodes = 20000;

// Tolerances shared by every solver so that they agree on ties and on "T = B is feasible".
constexpr double kRelTolerance = 1e-9;
inline double toleranceFor(double value) { return kRelTolerance * (value < 0 ? -value : value) + kRelTolerance; }
inline bool fitsBudget(double mission_time, double budget) { return mission_time <= budget + toleranceFor(budget); }
inline bool rewardReaches(double reward, double min_reward) { return reward >= min_reward - toleranceFor(min_reward); }
/// Lexicographic order of doc/DESIGN.md section 3: more reward first, then less time.
bool lexBetter(double reward_a, double time_a, double reward_b, double time_b);

}  // namespace osp
