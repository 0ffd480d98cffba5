// The planner node: map and candidates in, ~plan_search with a time budget, ordered plan out.
// A thin wrapper: everything from the map to the plan is the core library.
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <object_search_planner/ObservationResult.h>
#include <object_search_planner/PlanSearch.h>
#include <object_search_planner/PlanSearchAction.h>
#include <object_search_planner/PlanTeam.h>
#include <object_search_planner/RobotLost.h>
#include <object_search_planner/TeamPlan.h>
#include <object_search_planner/ViewpointPlan.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/stochastic/policy_follower.h"
#include "object_search_planner/io/parameter_table.h"
#include "object_search_planner/mapping/viewpoint_generator.h"
#include "object_search_planner/ros/parameter_reconfigure.h"
#include "object_search_planner/ros/planner_diagnostics.h"
#include "object_search_planner/session/planning_session.h"

namespace osp {

namespace msgs = ::object_search_planner;

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~PlannerNode();

 private:
  using Clock = std::chrono::steady_clock;

  // The world derived from one map message; replaced, never mutated, when a new map arrives.
  // Its ProblemBuilder keeps the viewpoints and grid distances measured on this map, so a replan
  // recomputes only what changed.
  struct World {
    std::shared_ptr<const ProblemBuilder> builder;
    std::shared_ptr<const OctomapWorld> octomap;
    unsigned version = 0;
  };

  struct PlanRequest {
    double budget = 0.0;
    double min_reward = 0.0;
    std::string solver;
    double timeout = 0.0;           ///< 0 = ~planning_timeout
    std::optional<Point2> home;     ///< unset: back to the pose at the call
    std::set<std::string> exclude;  ///< finished by the caller
  };

  struct PlanOutcome {
    bool success = false;
    std::string message;
    msgs::ViewpointPlan plan;
    Point2 home;
    unsigned resets = 0;  ///< State::resets when the call's snapshot was taken
  };

  // An exact adaptive policy being served: observations advance it, and the next call answers
  // from it without a solve while the outcome is one it foresaw (doc/DESIGN.md section 6).
  struct ServedPolicy {
    std::shared_ptr<PolicyFollower> follower;
    std::shared_ptr<const World> world;  ///< the world it was solved on (paths, markers)
    ros::Time origin;                    ///< policy time 0 (ROS time of the answer)
    std::string solver;
    Point2 home;
    bool advanced = false;          ///< an observation moved it since the last answer
    int observed = -1;              ///< the decision that observation ended
    int next = -1;                  ///< the decision the policy takes now (-1 = home); the
                                    ///< follower itself is read and moved only under state_mutex_
    PolicyFollower::Decision last;  ///< what the policy does next
  };

  /// What a team call asked for, kept for the replans it starts (doc/ros.md, "Teams").
  struct TeamRequest {
    std::string solver;
    double timeout = 0.0;                           ///< 0 = ~planning_timeout
    std::map<std::string, std::string> base_frame;  ///< per robot; "" = its pose is the request's start
  };

  // Everything the callbacks share; one owner, one mutex (state_mutex_).
  struct State {
    std::shared_ptr<const World> world;
    std::string map_error;  ///< why the last map was rejected ("" = none)
    std::vector<Candidate> candidates;
    std::vector<std::string> dropped_candidates;  ///< last message: ids without a transform, duplicates, bad rewards
    std::string dropped_reason;                   ///< a summary: counts and the first few ids
    /// Results (objects finished, views failed) and the team mission's robots: the rules are
    /// the session's (ROS-free); the node converts messages.
    PlanningSession session;
    std::optional<TeamRequest> team;         ///< set by a plan_team call until ~reset
    std::vector<msgs::Viewpoint> last_plan;  ///< the plan last published on ~plan
    ros::Time last_call;                     ///< ROS time: simulated time in simulation
    PlanRequest last_request;
    bool have_last_request = false;
    unsigned map_versions = 0;
    unsigned resets = 0;  ///< ~reset calls: a solve begun before one keeps none of its state
    std::optional<ServedPolicy> policy;
    PlannerHealth health;  ///< for /diagnostics
  };

  /// Progress of the solve in flight, for action feedback and the throttled log.
  struct Progress {
    std::mutex mutex;
    SolveProgress latest;
    bool solving = false;
  };

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onCandidates(const msgs::CandidateObjectArray::ConstPtr& msg);
  void onObservation(const msgs::ObservationResult::ConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  bool onPlanSearch(msgs::PlanSearch::Request& req, msgs::PlanSearch::Response& res);
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void onSearchGoal(const msgs::PlanSearchGoalConstPtr& goal);
  void replanLoop();

  // Teams (planner_team.cpp): plan_team starts a mission; every result of one of its robots, a
  // robot lost or silent, replans the whole team in the background.
  bool onPlanTeam(msgs::PlanTeam::Request& req, msgs::PlanTeam::Response& res);
  bool onRobotLost(msgs::RobotLost::Request& req, msgs::RobotLost::Response& res);
  void onTeamTimer();
  /// One team plan within `deadline`: waits for the solver, prepares under state_mutex_, builds
  /// and solves without it, commits and publishes. The answer says why when it has no plan.
  TeamAnswer planTeamNow(const TeamRequest& request, Clock::time_point deadline, const std::atomic<bool>* cancel,
                         bool background_replan);
  /// tf -> the session's robot poses (a robot without a base frame is kept alive at its start).
  void updateTeamPoses();
  void publishTeam(const World& world, const TeamAnswer& answer, const std::map<std::string, Pose2D>& from);
  msgs::TeamPlan teamPlanMsg(const TeamAnswer& answer) const;
  void requestTeamReplan();

  /// "" when the request is well formed (checked before waiting for a solve in progress).
  std::string validate(const PlanRequest& request) const;

  // One plan call, in steps. A step that cannot go on throws Refusal: its what() is the answer.
  struct Refusal : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  /// What one call works on, copied from state_ so the solve runs without state_mutex_.
  struct Snapshot {
    std::shared_ptr<const World> world;
    std::vector<Candidate> open;                     ///< neither identified, rejected nor excluded by the request
    std::shared_ptr<const PlanningSession> session;  ///< its results (failed views) at the snapshot
    Pose2D start;
    std::string notes;    ///< said with every answer of this call
    unsigned resets = 0;  ///< State::resets when taken
  };
  struct BuiltProblem {
    SearchProblem problem;
    ProblemBuildReport report;
    Point2 home;
  };
  struct Solved {
    SolveOptions options;
    SolveResult result;
  };
  /// progress_.solving while alive.
  class ProgressScope {
   public:
    explicit ProgressScope(Progress& progress);
    ~ProgressScope();
    ProgressScope(const ProgressScope&) = delete;
    ProgressScope& operator=(const ProgressScope&) = delete;

   private:
    Progress& progress_;
  };

  /// Wait, snapshot, build, solve, publish, all within `deadline`; a what-if query that finds no
  /// plan (infeasible min_reward) leaves ~plan as it was.
  PlanOutcome plan(const PlanRequest& request, Clock::time_point deadline, const std::atomic<bool>* cancel = nullptr,
                   bool background_replan = false);
  /// Takes solve_mutex_; refuses at once when the solve in progress may run until this call's
  /// deadline (less kMinSolveS), and cancels a background replan, which a call supersedes.
  std::unique_lock<std::timed_mutex> waitForSolver(Clock::time_point deadline, const std::atomic<bool>* cancel,
                                                   bool background_replan);
  Snapshot snapshotState(const PlanRequest& request);
  BuiltProblem buildProblem(const PlanRequest& request, Snapshot& snap, Clock::time_point deadline);
  Solved solve(const PlanRequest& request, const SearchProblem& problem, const std::string& notes,
               Clock::time_point deadline, const std::atomic<bool>* cancel);
  void publishOutcome(const Snapshot& snap, const BuiltProblem& built, Solved& solved, Clock::time_point t_call,
                      double build_s, PlanOutcome& out);
  /// ~online_policy replan-multi: the multi-look route (looks again after a miss) instead of solve().
  void serveMultiLook(const PlanRequest& request, const Snapshot& snap, const BuiltProblem& built,
                      Clock::time_point deadline, bool background_replan, PlanOutcome& out);

  /// The next plan from the served policy, when the last observation was one it foresaw and the
  /// rest of it fits the request's budget; nullopt = solve (the policy is dropped, said in the log).
  std::optional<PlanOutcome> answerFromPolicy(const PlanRequest& request, Clock::time_point deadline);
  /// The served policy's next decisions (its all-success branch) as a plan, times from now on.
  static msgs::ViewpointPlan policyPlanMsg(const ServedPolicy& served, double budget_left);
  std::string newCandidateFor(const ServedPolicy& served, const std::set<std::string>& exclude) const;

  bool startPose(const World& world, Pose2D& start, std::string& error);
  /// ~plan, the path from `from` through the plan's viewpoints to `home`, and the markers.
  void publish(const World& world, const SearchProblem& problem, const Plan& steps, const Pose2D& from,
               const msgs::ViewpointPlan& plan, const Point2& home);
  void dump(const SearchProblem& problem, const SolveOptions& options, const SolveResult& result);
  void remember(const PlanRequest& request, const PlanOutcome& outcome);
  double timeoutOf(const PlanRequest& request) const {
    return request.timeout > 0 ? request.timeout : params().planning_timeout;
  }
  /// From a PlanSearch::Request or a PlanSearchGoal (the same fields).
  template <typename Request>
  static PlanRequest requestOf(const Request& request);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber map_sub_, cand_sub_, obs_sub_, cloud_sub_;
  ros::Publisher plan_pub_, path_pub_, marker_pub_;
  ros::ServiceServer plan_srv_, reset_srv_, team_srv_, lost_srv_;
  ros::Publisher team_pub_;
  std::mutex robot_pubs_mutex_;
  std::map<std::string, std::pair<ros::Publisher, ros::Publisher>> robot_pubs_;  ///< ~<id>/plan, ~<id>/plan_path
  ros::WallTimer team_timer_;
  std::unique_ptr<actionlib::SimpleActionServer<msgs::PlanSearchAction>> action_;

  // Parameters: read in the constructor from the table in io/parameter_table.h, replaced whole by
  // dynamic_reconfigure (applyParams); every use reads a copy, so a call sees one consistent set.
  mutable std::mutex params_mutex_;
  PlannerParams params_;
  PlannerParams params() const {
    std::lock_guard<std::mutex> l(params_mutex_);
    return params_;
  }
  /// New parameters from ~set_parameters: the next call uses them; changed problem-building
  /// parameters rebuild the world from the current map.
  void applyParams(const PlannerParams& next);
  static std::shared_ptr<World> makeWorld(const OccupancyGrid& grid, const PlannerParams& params);
  /// For /diagnostics: a call answered success false without a plan (bad request, no map, ...).
  void noteRefusal(const std::string& message, bool count_call = true);
  static double wallSeconds() { return ros::WallTime::now().toSec(); }
  std::unique_ptr<ParameterReconfigureServer> reconfigure_;
  diagnostic_updater::Updater diagnostics_{ros::NodeHandle(), ros::NodeHandle("~")};
  ros::WallTimer diagnostics_timer_;
  Pose2D start_param_;  ///< ~start, a list, outside the table
  bool have_start_param_ = false;

  mutable std::mutex state_mutex_;
  State state_;
  std::condition_variable policy_cv_;  // with state_mutex_: an observation advanced the policy

  std::timed_mutex solve_mutex_;              // one solve at a time; waiting counts against the deadline
  std::atomic<Clock::rep> solving_until_{0};  // deadline of the solve holding solve_mutex_
  std::atomic<bool> replan_solving_{false}, replan_cancel_{false};
  Progress progress_;

  std::mutex replan_mutex_;
  std::condition_variable replan_cv_;
  bool replan_pending_ = false, team_replan_pending_ = false, stopping_ = false;
  std::thread replan_thread_;
};

}  // namespace osp
