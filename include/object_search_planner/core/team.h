// The team problem of doc/DESIGN.md section 3a: several robots share the candidate objects, each
// robot has its own start, home, budget and travel times; every object is looked at by one robot
// at most. One robot is a team of one: robotProblem(0) is exactly the one-robot SearchProblem.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"

namespace osp {

struct RobotSpec {
  std::string id;
  double budget = 0.0;  ///< mission-time budget (s), finite, >= 0
  Pose2D start;
  std::optional<Pose2D> home;  ///< where its mission ends; the start when unset
  double speed = 1.0;          ///< m/s, > 0 (maps and Euclidean times)
  double angular_speed = 0.0;  ///< rad/s, >= 0 (0: turning takes no time)
  std::string motion_profile;  ///< robots of one profile share the viewpoint-to-viewpoint times
};

/// The viewpoint-to-viewpoint travel times of one motion profile: numViewpoints()^2, row-major,
/// indexed by node - 1.
struct TravelProfile {
  std::string name;
  std::vector<double> between;
};

/// One robot's own legs: from its start to every viewpoint, from every viewpoint to its home
/// (indexed by node - 1), and start to home; plus the profile it shares.
struct RobotTravel {
  int profile = 0;
  std::vector<double> from_start;
  std::vector<double> to_home;
  double start_to_home = 0.0;
};

/// Node numbering as in SearchProblem: 0 = the robot's start (as origin) or home (as
/// destination), then the viewpoints object by object in file order, shared by every robot.
class TeamProblem {
 public:
  std::string name;
  std::vector<SearchObject> objects;
  std::vector<RobotSpec> robots;
  std::vector<TravelProfile> profiles;
  std::vector<RobotTravel> robot_travel;  ///< one per robot

  /// Builds the node index (call after objects change); with no profiles given, fills one
  /// Euclidean profile per distinct speed (distance / speed; turning ignored) and every
  /// robot's start and home legs.
  void finalize();

  std::size_t numRobots() const { return robots.size(); }
  std::size_t numNodes() const { return node_object_.size(); }
  std::size_t numObjects() const { return objects.size(); }
  std::size_t numViewpoints() const { return node_object_.empty() ? 0 : node_object_.size() - 1; }
  int node(int obj, int vp) const { return first_node_[obj] + vp; }
  int objectOf(int node) const { return node_object_[node]; }
  int viewpointIndexOf(int node) const { return node_object_[node] < 0 ? -1 : node - first_node_[node_object_[node]]; }
  const Viewpoint& viewpointAt(int node) const {
    return objects[node_object_[node]].viewpoints[viewpointIndexOf(node)];
  }
  double observeTime(int node) const { return node == 0 ? 0.0 : viewpointAt(node).observe_time; }
  double nodeReward(int node) const {
    return node == 0 ? 0.0 : objects[node_object_[node]].reward * viewpointAt(node).p_success;
  }

  /// Robot k's travel time from node `from` to node `to` (0 = its start as origin, its home as
  /// destination).
  double travel(int robot, int from, int to) const {
    const RobotTravel& rt = robot_travel[robot];
    if (from == 0) return to == 0 ? rt.start_to_home : rt.from_start[to - 1];
    if (to == 0) return rt.to_home[from - 1];
    return profiles[rt.profile].between[static_cast<std::size_t>(from - 1) * numViewpoints() + (to - 1)];
  }

  /// Robot k's one-robot problem: the shared objects, its start and its times (into node 0 =
  /// to its home), budget = its budget. Its plans are robot k's tours.
  SearchProblem robotProblem(int robot) const;

  /// Sum over objects of r_i times its best p_v: no team plan collects more.
  double maxReward() const;

 private:
  std::vector<int> node_object_;
  std::vector<int> first_node_;
};

/// The team of one robot `id` with `budget` on a one-robot problem: robotProblem(0) equals
/// `problem` (objects, start, every travel time).
TeamProblem teamOfOne(const SearchProblem& problem, double budget, const std::string& id = "robot_0");

/// `m` identical robots on a one-robot problem (all at its node 0, one shared profile), each
/// with `budget` (the STOP benchmark's ceil(TMAX / m)); ids robot_0 .. robot_{m-1}.
TeamProblem identicalRobots(const SearchProblem& problem, int m, double budget);

/// Throws InputError naming the field: no robots, empty or duplicate robot ids, budgets or
/// speeds that are negative / not finite, matrix sizes, plus every rule of validateProblem.
void validateTeamProblem(const TeamProblem& problem);

/// One tour per robot, in the order of TeamProblem::robots.
struct TeamPlan {
  std::vector<Plan> tours;
};

struct TeamPlanEvaluation {
  bool valid = true;
  std::string error;                   ///< why the plan is invalid (names the robot and step)
  double reward = 0.0;                 ///< total over robots
  double mission_time = 0.0;           ///< sum of the robots' mission times
  double makespan = 0.0;               ///< the latest return
  std::vector<PlanEvaluation> robots;  ///< per robot, as evaluatePlan on its robotProblem
  std::vector<bool> within_budget;     ///< per robot: fitsBudget(its time, its budget)
};

/// Reward and times of any team plan (doc/DESIGN.md section 3a); invalid when a tour is
/// malformed or an object appears twice in the team. Budgets are reported, not enforced.
TeamPlanEvaluation evaluateTeamPlan(const TeamProblem& problem, const TeamPlan& plan);

/// The team's order: more total reward first, then the smaller sum of mission times.
inline bool teamLexBetter(const TeamPlanEvaluation& a, const TeamPlanEvaluation& b) {
  return lexBetter(a.reward, a.mission_time, b.reward, b.mission_time);
}

}  // namespace osp
