// A mission as the planner sees it, ROS-free (doc/DESIGN.md section 9): the candidates, the
// results (objects finished, views failed, keyed by view id), and for a team each robot's
// RobotSession (pose, budget left, current goal, plan). The planner node converts messages and
// calls it; the rules live here and are unit-tested without a ROS master:
//  - a result from any robot replans the team from where each robot is, each with its budget left;
//  - a robot on its way keeps its current goal: its replan starts at that viewpoint, when it will
//    leave it, and no other robot is given that object;
//  - a robot that drops out (lost: UNREACHED twice in a row, robot_lost, no pose for a while)
//    gives its objects back to the others, and the answer says so.
// Times are seconds on the caller's mission clock (ROS time in the node). Not thread-safe: the
// node holds its state mutex around every call except planTeam's solve (see planTeam).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/solvers/team_solver.h"
#include "object_search_planner/core/team.h"
#include "object_search_planner/mapping/viewpoint_generator.h"

namespace osp {

/// "<object_id>#<k>" for a map viewpoint (Viewpoint::sample = k); "" when it has no sample.
std::string viewIdOf(const std::string& object_id, const Viewpoint& viewpoint);

enum class ResultKind { Identified, Rejected, Failed, Unreached };

/// One ObservationResult.
struct ObservationEvent {
  std::string robot_id;  ///< "" = the one robot
  std::string object_id;
  std::string view_id;          ///< "" = unknown: the robot's goal (team) or the pose (one robot)
  std::optional<Pose2D> where;  ///< where the look was made, when known
  ResultKind kind = ResultKind::Failed;
  double time = 0.0;
};

/// One step of a robot's plan, times in s from the plan's origin (PlanningSession time).
struct PlannedView {
  std::string object_id, view_id;
  Pose2D pose;
  double observe_time = 0.0, p_success = 1.0, reward = 1.0;
  double arrival = 0.0, departure = 0.0;
};

struct RobotPlanOut {
  std::string robot_id;
  std::vector<PlannedView> views;  ///< in order; the kept goal first when there is one
  bool kept_goal = false;          ///< views[0] is the goal it was already heading to
  double mission_time = 0.0;       ///< s from the plan's origin to its home (or end point)
  double expected_reward = 0.0;
  double budget_left = 0.0;  ///< at the plan's origin
};

/// Lost: dropped out (a fault; reported in TeamPlan.lost_robots). Done: ended its mission (home).
enum class RobotStatus { Active, Lost, Done };

struct RobotSession {
  std::string id;
  double budget = 0.0;            ///< s, from mission_start
  double mission_start = 0.0;     ///< session time of the team call
  std::optional<Point2> home;     ///< unset: the plan ends where the robot is
  Pose2D pose;                    ///< last known
  double pose_time = 0.0;         ///< when `pose` was last updated
  std::vector<PlannedView> plan;  ///< views not yet reported, in order; plan[0] is its goal
  double plan_origin = 0.0;       ///< session time the plan's times count from
  RobotStatus status = RobotStatus::Active;
  std::string lost_reason;
  int unreached_in_a_row = 0;
  std::vector<std::string> identified;  ///< objects it identified, in order

  double budgetLeft(double now) const { return budget - (now - mission_start); }
  /// The view it is heading to or looking from (the first of its plan), if any.
  const PlannedView* goal() const { return plan.empty() ? nullptr : &plan.front(); }
};

/// A robot of a team call.
struct TeamRobotRequest {
  std::string id;
  double budget = 0.0;  ///< s from the call
  Pose2D start;         ///< where it is (tf, or the request's start)
  std::optional<Point2> home;
};

struct TeamAnswer {
  bool success = false;
  std::string message;                ///< why not, or notes (lost robots, skipped candidates, not proven optimal)
  std::string status = "not solved";  ///< optimal | feasible | infeasible | not solved (TeamPlan.status)
  std::string solver;
  double origin = 0.0;              ///< session time the plans' times count from
  std::vector<RobotPlanOut> plans;  ///< one per robot of the mission, in call order (lost: empty)
  double expected_reward = 0.0;     ///< over the plans, kept goals included
  double makespan = 0.0;            ///< s from origin, the latest end
  std::size_t objects = 0;          ///< planned objects, kept goals included
  std::vector<std::string> lost_robots;
  std::vector<std::string> given_back;  ///< objects lost robots had in their plans, open again
  unsigned replans = 0;                 ///< team plans since the call, this one included minus one
  ProblemBuildReport report;
  TeamSolveResult result;
};

struct SessionOptions {
  /// A robot without a pose update for this long is lost (0: never by time).
  double robot_timeout = 0.0;
  /// UNREACHED results in a row after which a robot is lost.
  int max_unreached = 2;
};

class PlanningSession {
 public:
  explicit PlanningSession(SessionOptions options = {}) : options_(options) {}
  void setOptions(const SessionOptions& options) { options_ = options; }

  /// The candidates now (the last candidates message, in the map frame).
  void setCandidates(std::vector<Candidate> candidates) { candidates_ = std::move(candidates); }
  const std::vector<Candidate>& candidates() const { return candidates_; }
  bool knowsCandidate(const std::string& id) const;

  /// Starts a team mission (replacing one in progress): the robots with their budgets from `now`;
  /// `exclude`: objects the caller has finished. Results already recorded are kept (~reset forgets).
  /// Throws InputError naming the field: no robots, empty or duplicate ids, bad budgets or poses.
  void startTeam(const std::vector<TeamRobotRequest>& robots, const std::set<std::string>& exclude, double now);
  bool teamActive() const { return !robots_.empty(); }
  const std::vector<RobotSession>& robots() const { return robots_; }
  const RobotSession* robot(const std::string& id) const;

  void updatePose(const std::string& robot_id, const Pose2D& pose, double now);

  /// Records a result. Returns "" when it changes the mission (replan), else why it was ignored
  /// (an unknown object or robot). A FAILED look uses up its view (by view_id, else the robot's
  /// goal for that object, else the one-robot plan's viewpoint at `where`); UNREACHED also, and
  /// counts towards losing the robot. The robot's goal for that object is done.
  std::string onResult(const ObservationEvent& event);

  /// The robot drops out (`done`: it ended its mission); returns the objects it had in its plan
  /// (open again). Idempotent; "" robot ids and unknown robots return nothing.
  std::vector<std::string> loseRobot(const std::string& robot_id, const std::string& reason, bool done = false);
  /// Robots whose pose is older than options.robot_timeout at `now`: lost (their ids).
  std::vector<std::string> loseSilentRobots(double now);

  /// What a team replan starts from, copied out of the session at `now`: the active robots'
  /// starts (a kept goal's pose) and budgets left, the goals they keep, the open candidates.
  struct TeamJob {
    double now = 0.0;
    std::vector<std::size_t> robot_index;           ///< into robots(): the active robots, in order
    std::vector<RobotSpec> specs;                   ///< speeds unset (planTeamJob takes the builder's)
    std::vector<std::optional<PlannedView>> goals;  ///< the goal each keeps, times from `now`
    std::vector<double> goal_wait;                  ///< s from now until it leaves its goal
    std::vector<Candidate> open;
    /// The mission's first plan (the call): a robot the map refuses is bad input then; in a
    /// replan it is left out of that replan, named.
    bool first = true;
    std::vector<std::string> lost, given_back;  ///< since the last plan
    std::set<std::string> failed_views;
    std::vector<std::pair<std::string, Pose2D>> failed_poses;
  };
  /// Takes the job (robots silent for robot_timeout are lost first). Under the caller's lock.
  TeamJob prepareTeam(double now);
  /// Builds and solves a job on `builder` within `deadline` (at most half of it for the build)
  /// with the team solver `solver`; touches no session state (run it without the lock).
  static TeamAnswer planTeamJob(const TeamJob& job, const ProblemBuilder& builder, const std::string& solver,
                                TeamSolveOptions options, Deadline deadline);
  /// Stores the answer's plans as the robots' plans, less what results reported meanwhile
  /// (objects finished, views failed, goals reached): the next replan starts from them. Under
  /// the caller's lock.
  void commitTeam(const TeamJob& job, TeamAnswer& answer);
  /// prepareTeam + planTeamJob + commitTeam (one thread).
  TeamAnswer planTeam(const ProblemBuilder& builder, const std::string& solver, TeamSolveOptions options,
                      Deadline deadline, double now);

  /// A view that failed (the one-robot path filters its problem with it too).
  bool viewFailed(const std::string& object_id, const Viewpoint& viewpoint) const;
  const std::set<std::string>& finished() const { return finished_; }
  std::size_t failedViewCount() const { return failed_views_.size() + failed_poses_.size(); }
  /// Forgets results, robots and plans (~reset); the candidates stay.
  void reset();

 private:
  SessionOptions options_;
  std::vector<Candidate> candidates_;
  std::set<std::string> finished_;                            ///< identified or rejected
  std::set<std::string> failed_views_;                        ///< view ids
  std::vector<std::pair<std::string, Pose2D>> failed_poses_;  ///< views without an id
  std::vector<RobotSession> robots_;
  std::set<std::string> exclude_;
  std::vector<std::string> lost_since_last_plan_, given_back_since_last_plan_;
  unsigned plans_ = 0;
};

}  // namespace osp
