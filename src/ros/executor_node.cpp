// object_search_executor_node: runs a mission. Looks around (turns on the spot through
// move_base), asks ~plan_search for a plan within the budget, drives to the first viewpoint
// through a move_base_msgs/MoveBaseAction client, asks the identifier, replans with what is
// left of the budget (excluding what it has finished, ending at home), and repeats until the
// plan is empty or the budget is spent; then drives home, prints the mission report and writes
// mission.json / mission.png. It owns the mission's state, so a planner that restarts mid-mission
// loses nothing: the executor waits for plan_search to come back and goes on.
// What to do next is MissionStateMachine's decision; this file carries its commands out.
// Team mode (~robot_id set, issue 24): plans come from the team planner (the lead calls
// ~plan_team once; then every robot waits for its ~<id>/plan made after its last result), a
// failed drive is published as UNREACHED on /observation_results, the report goes to
// output_dir/<id>/, and the lead writes the team's report into output_dir.
#include "object_search_planner/ros/executor_node.h"

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <object_search_planner/Identify.h>
#include <object_search_planner/ObservationResult.h>
#include <object_search_planner/PlanSearch.h>
#include <object_search_planner/PlanTeam.h>
#include <object_search_planner/RobotLost.h>
#include <ros/package.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <map>
#include <optional>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/problem.h"
#include "object_search_planner/ros/conversions.h"
#include "object_search_planner/ros/node_params.h"
#include "object_search_planner/sim/mission_report.h"
#include "object_search_planner/session/mission_state_machine.h"

namespace osp {
namespace {

namespace msgs = ::object_search_planner;
using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
using Command = MissionCommand::Type;

MissionPlan toMissionPlan(const msgs::ViewpointPlan& plan) {
  MissionPlan p;
  p.mission_time = plan.mission_time;
  for (const auto& v : plan.viewpoints)
    p.viewpoints.push_back({v.object_id, v.arrival_time, v.departure_time, v.viewpoint_id});
  return p;
}

}  // namespace

class ExecutorNode::Impl {
 public:
  Impl(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh),
        p_(readPrivateParams<ExecutorParams>(pnh, "object_search_executor")),
        tf_listener_(tf_),
        move_base_("move_base", true) {
    warnUnknownPrivateParams<ExecutorParams>(pnh, "object_search_executor");
    mission_ = MissionStateMachine(p_.max_failures_per_object);
    if (!p_.robot_id.empty()) setUpTeam(pnh);
    if (p_.robot_id.empty() && p_.team_lead) {
      ROS_FATAL("object_search_executor: bad parameter: team_lead: true needs a robot_id");
      throw InputError("team_lead: true needs a robot_id");
    }
    if (!p_.world_file.empty()) world_ = readSimWorld(p_.world_file, ros::package::getPath("object_search_planner"));
    report_pub_ = pnh.advertise<std_msgs::String>("report", 1, true);
    cand_sub_ = nh_.subscribe("candidates", 1, &Impl::onCandidates, this);
    map_sub_ = nh_.subscribe("map", 1, &Impl::onMap, this);
    traj_timer_ = nh_.createTimer(ros::Duration(0.5), &Impl::onTrajectoryTimer, this);
  }

  bool shutdownWhenDone() const { return p_.shutdown_when_done; }

  // Team mode: the lists, the planner's plan for this robot, the results topic, the lead's view
  // of the other robots' reports.
  void setUpTeam(ros::NodeHandle& pnh) {
    mission_.setTeam(p_.team_lead);
    auto bad = [](const std::string& what) {
      ROS_FATAL("object_search_executor: bad parameter: %s", what.c_str());
      throw InputError(what);
    };
    if (pnh.hasParam("team_robots") && !pnh.getParam("team_robots", team_robots_))
      bad("team_robots: expected a list of robot ids");
    if (team_robots_.empty()) team_robots_ = {p_.robot_id};
    for (std::size_t k = 0; k < team_robots_.size(); ++k)
      if (team_robots_[k].empty() || std::count(team_robots_.begin(), team_robots_.end(), team_robots_[k]) > 1)
        bad("team_robots: ids must be non-empty and unique ('" + team_robots_[k] + "')");
    if (p_.team_lead && std::find(team_robots_.begin(), team_robots_.end(), p_.robot_id) == team_robots_.end())
      bad("team_robots: the lead's robot_id '" + p_.robot_id + "' is not in it");
    if (pnh.hasParam("team_budgets")) {
      if (!pnh.getParam("team_budgets", team_budgets_)) bad("team_budgets: expected a list of numbers (s)");
      if (team_budgets_.size() != team_robots_.size())
        bad("team_budgets: " + std::to_string(team_budgets_.size()) + " budgets for " +
            std::to_string(team_robots_.size()) + " team_robots");
      for (double b : team_budgets_)
        if (!std::isfinite(b) || b <= 0) bad("team_budgets: every budget must be finite and > 0");
    }
    result_pub_ = nh_.advertise<msgs::ObservationResult>("/observation_results", 10);
    const std::string plan_topic = p_.planner_ns + "/" + p_.robot_id + "/plan";
    team_plan_sub_ = nh_.subscribe(plan_topic, 1, &Impl::onTeamPlan, this);
    if (!p_.team_lead) return;
    std::string name = ros::this_node::getName();
    name = name.substr(name.rfind('/') + 1);
    for (const std::string& id : team_robots_) {
      if (id == p_.robot_id) continue;
      auto cb =
          boost::function<void(const std_msgs::String::ConstPtr&)>([this, id](const std_msgs::String::ConstPtr& m) {
            std::lock_guard<std::mutex> l(mutex_);
            team_reports_[id] = m->data;
          });
      report_subs_.push_back(nh_.subscribe<std_msgs::String>("/" + id + "/" + name + "/report", 1, cb));
    }
  }

  bool team() const { return !p_.robot_id.empty(); }

  void run() {
    log_.world = world_ ? world_->name : "robot";
    log_.robot_id = p_.robot_id;
    log_.budget = p_.budget;
    ROS_INFO("executor: waiting for move_base and %s", p_.plan_service.c_str());
    while (ros::ok() && !move_base_.waitForServer(ros::Duration(1.0))) {}
    if (!waitForPose(log_.start)) return;
    home_ = log_.start;
    recordPose(log_.start);
    const ros::Time look_start = ros::Time::now();
    if (p_.look_around && p_.budget > 0) {
      ROS_INFO("executor: looking around (%d turns)", p_.look_around_steps);
      for (int k = 1; k <= p_.look_around_steps && ros::ok(); ++k)
        drive({home_.x, home_.y, home_.yaw + 2 * M_PI * k / p_.look_around_steps}, p_.look_around_timeout);
    }
    ros::Duration(p_.settle_time).sleep();
    log_.look_around_time = (ros::Time::now() - look_start).toSec();
    mission_start_ = ros::Time::now();
    log_.start_time = mission_start_.toSec();
    if (!p_.plan) {
      log_.end_reason = "look-around only (~plan false)";
      finish();
      return;
    }
    leg_end_ = mission_start_;
    MissionCommand cmd = withMission([&](MissionStateMachine& m) { return m.start(budgetLeft()); });
    while (ros::ok() && cmd.type != Command::Finish && cmd.type != Command::None) {
      if (!cmd.unreached_object.empty())
        publishResult(cmd.unreached_object, cmd.unreached_viewpoint, msgs::ObservationResult::UNREACHED);
      switch (cmd.type) {
        case Command::RequestPlan: cmd = requestPlan(cmd); break;
        case Command::DriveToViewpoint: cmd = runLeg(cmd); break;
        case Command::DriveHome: cmd = driveHome(cmd); break;
        default: cmd = MissionCommand(); break;  // Observe comes only inside a leg
      }
    }
    log_.time_used = (ros::Time::now() - mission_start_).toSec();
    Pose2D last;
    if (currentPose(last)) recordPose(last);
    finish();
    if (team() && p_.team_lead) writeTeamReport();
  }

 private:
  // Every call into the state machine under mutex_: the candidates callback feeds it too.
  template <typename F>
  MissionCommand withMission(F f) {
    std::lock_guard<std::mutex> l(mutex_);
    return f(mission_);
  }

  // One leg: drive to the plan's first viewpoint, observe it; the state machine then says what next.
  MissionCommand runLeg(const MissionCommand& drive_cmd) {
    const msgs::Viewpoint v = current_plan_.viewpoints.front();
    ROS_INFO("executor: -> %s at (%.2f, %.2f), %.1f s of budget left", v.object_id.c_str(), v.pose.position.x,
             v.pose.position.y, budgetLeft());
    const double d0 = distanceDriven();
    MissionLog::Leg leg = startLeg(v.object_id, v.arrival_time, v.departure_time - v.arrival_time);
    leg.plan = drive_cmd.plan_index;
    const bool arrived = drive(fromPoseMsg(v.pose), p_.drive_timeout_factor * v.arrival_time + p_.drive_timeout);
    const ros::Time arrived_at = ros::Time::now();
    leg.drive = (arrived_at - leg_start_).toSec();
    leg.reached = arrived;
    if (!arrived) {
      ROS_WARN("executor: could not reach the viewpoint of %s; leaving it out", v.object_id.c_str());
      endLeg(leg, d0);
      return withMission([&](MissionStateMachine& m) { return m.onDriveFailed(budgetLeft()); });
    }
    const MissionCommand observe_cmd = withMission([](MissionStateMachine& m) { return m.onArrived(); });
    ros::Duration(p_.observe_settle_time).sleep();  // a frame from the final pose
    const ObservationOutcome outcome = observe(observe_cmd.object_id, v.viewpoint_id);
    leg.observe = (ros::Time::now() - arrived_at).toSec();
    endLeg(leg, d0);
    return withMission(
        [&](MissionStateMachine& m) { return m.onObservation(observe_cmd.object_id, outcome, budgetLeft()); });
  }

  MissionCommand driveHome(const MissionCommand& cmd) {
    log_.end_reason = cmd.reason;
    ROS_INFO("executor: going home (%s)", log_.end_reason.c_str());
    if (cmd.leave_team) leaveTeam(cmd.reason);
    const double d0 = distanceDriven();
    MissionLog::Leg home = startLeg("", cmd.planned_home_drive.value_or(std::numeric_limits<double>::quiet_NaN()), 0.0);
    home.plan = cmd.plan_index;
    // Home at the start's yaw: the final turn sweeps the camera over the start's view, where new
    // candidates (the office's hall tin) are often first seen, for another round. The planner does
    // not plan that turn (PlanSearch's home has no yaw), so it stops where the budget ends: the
    // budget is hard (it ran 0.5-1.4 s over in tight demos).
    log_.returned_home = drive(home_, p_.home_timeout, /*stop_turning_at_budget=*/true);
    home.drive = (ros::Time::now() - leg_start_).toSec();
    home.reached = log_.returned_home;
    endLeg(home, d0);
    const MissionCommand next =
        withMission([&](MissionStateMachine& m) { return m.onHomeDriveDone(log_.returned_home, budgetLeft()); });
    if (next.type == Command::RequestPlan) {
      ROS_INFO("executor: new candidates since the last plan; round %d", mission_.round());
      log_.end_reason.clear();
    }
    return next;
  }

  // A leg starts when its drive does; the mission time since the last leg ended went to planning.
  MissionLog::Leg startLeg(const std::string& object_id, double planned_drive, double planned_observe) {
    MissionLog::Leg leg;
    leg_start_ = ros::Time::now();
    leg.object_id = object_id;
    leg.start = (leg_start_ - mission_start_).toSec();
    leg.replan = (leg_start_ - leg_end_).toSec();
    leg.planned_drive = planned_drive;
    leg.planned_observe = planned_observe;
    return leg;
  }

  void endLeg(MissionLog::Leg& leg, double distance_at_start) {
    leg_end_ = ros::Time::now();
    Pose2D p;
    if (currentPose(p)) recordPose(p, 0.05);
    std::lock_guard<std::mutex> l(mutex_);
    leg.distance = log_.distance - distance_at_start;
    log_.legs.push_back(leg);
  }

  double distanceDriven() {
    Pose2D p;
    if (currentPose(p)) recordPose(p, 0.05);
    std::lock_guard<std::mutex> l(mutex_);
    return log_.distance;
  }

  double budgetLeft() const { return p_.budget - (ros::Time::now() - mission_start_).toSec(); }

  void onCandidates(const msgs::CandidateObjectArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    log_.candidates.clear();
    std::vector<std::string> ids;
    for (const auto& msg : m->candidates) {
      const Candidate c = fromCandidateMsg(msg);
      log_.candidates.push_back({c.id, c.label, {c.x, c.y, c.z}});
      ids.push_back(c.id);
    }
    mission_.setCandidates(std::move(ids));
  }

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& m) {
    try {
      OccupancyGrid g = fromGridMsg(*m);
      std::lock_guard<std::mutex> l(mutex_);
      grid_ = std::move(g);
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(10, "executor: map dropped: %s", e.what());
    }
  }

  bool currentPose(Pose2D& p) {
    try {
      const auto t = tf_.lookupTransform(p_.map_frame, p_.base_frame, ros::Time(0), ros::Duration(p_.tf_timeout));
      p = {t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
      return true;
    } catch (const tf2::TransformException&) {
      return false;
    }
  }

  bool waitForPose(Pose2D& p) {
    while (ros::ok()) {
      if (currentPose(p)) return true;
      ROS_WARN_THROTTLE(5, "executor: waiting for tf %s -> %s", p_.map_frame.c_str(), p_.base_frame.c_str());
      ros::WallDuration(0.1).sleep();
    }
    return false;
  }

  // Appends to the trajectory unless closer than min_step to its last pose.
  void recordPose(const Pose2D& p, double min_step = 0.0) {
    std::lock_guard<std::mutex> l(mutex_);
    const double step =
        log_.trajectory.empty() ? 0.0 : std::hypot(p.x - log_.trajectory.back().x, p.y - log_.trajectory.back().y);
    if (!log_.trajectory.empty() && step < min_step) return;
    log_.distance += step;
    log_.trajectory.push_back(p);
  }

  void onTrajectoryTimer(const ros::TimerEvent&) {
    Pose2D p;
    if (started_ && currentPose(p)) recordPose(p, 0.05);
  }

  // false when move_base aborts, rejects or times out (the goal is cancelled then). With
  // stop_turning_at_budget, a robot at the target's position that is still turning to its yaw
  // stops when the budget has kReserveForStop s left: arrived.
  bool drive(const Pose2D& target, double timeout, bool stop_turning_at_budget = false) {
    constexpr double kPositionTolerance = 0.05, kReserveForStop = 0.2;  // m; s of ROS time for the cancel
    started_ = true;
    move_base_msgs::MoveBaseGoal goal;
    goal.target_pose.header.frame_id = p_.map_frame;
    goal.target_pose.header.stamp = ros::Time::now();
    goal.target_pose.pose = toPoseMsg(target);
    move_base_.sendGoal(goal);
    const ros::Time give_up = ros::Time::now() + ros::Duration(timeout);
    for (;;) {
      if (move_base_.waitForResult(ros::Duration(stop_turning_at_budget ? 0.02 : timeout))) break;
      if (ros::Time::now() >= give_up || !ros::ok()) {
        move_base_.cancelGoal();
        ROS_WARN("executor: move_base timed out after %.0f s", timeout);
        return false;
      }
      Pose2D here;
      if (stop_turning_at_budget && budgetLeft() <= kReserveForStop && currentPose(here) &&
          std::hypot(here.x - target.x, here.y - target.y) <= kPositionTolerance) {
        move_base_.cancelGoal();
        ROS_INFO("executor: home; the turn to the start's yaw stopped where the budget ends");
        return true;
      }
    }
    const auto state = move_base_.getState();
    if (state != actionlib::SimpleClientGoalState::SUCCEEDED) {
      ROS_WARN("executor: move_base: %s (%s)", state.toString().c_str(), state.getText().c_str());
      return false;
    }
    return true;
  }

  // Asks the identifier; an unavailable identifier is a failed observation. Logged in the report.
  ObservationOutcome observe(const std::string& object_id, const std::string& viewpoint_id) {
    msgs::Identify srv;
    srv.request.object_id = object_id;
    if (team()) {
      srv.request.robot_id = p_.robot_id;
      srv.request.viewpoint_id = viewpoint_id;
      // The identifier stamps its result at the look's end, after this: a replan that includes
      // it is stamped at or after plan_after_.
      plan_after_ = ros::Time::now();
    }
    ObservationOutcome outcome = ObservationOutcome::Failed;
    if (ros::service::waitForService(p_.identify_service, ros::Duration(p_.identify_wait)) &&
        ros::service::call(p_.identify_service, srv)) {
      outcome = fromObservationResult(srv.response.result);
      ROS_INFO("executor: %s %s (%s)", object_id.c_str(), toString(outcome), srv.response.message.c_str());
    } else {
      ROS_WARN("executor: %s: identifier %s unavailable", object_id.c_str(), p_.identify_service.c_str());
      // Nobody else tells the team planner; without a result it would not replan for this robot.
      if (team()) publishResult(object_id, viewpoint_id, msgs::ObservationResult::FAILED);
    }
    Pose2D where;
    currentPose(where);
    std::lock_guard<std::mutex> l(mutex_);
    log_.observations.push_back({object_id, toString(outcome), (ros::Time::now() - mission_start_).toSec(), where});
    return outcome;
  }

  // Carries out RequestPlan: waits (counted in the report) while plan_search is away; the plan
  // (an unsuccessful call is an empty plan) or its absence goes to the state machine.
  // What a plan may use of the budget left: less the longest plan call so far (the robot waits
  // for it, in ROS time), budget_reserve (drive and observation latency of the next leg) and
  // budget_margin of it (the drives' error against the plan: -8% to +7% measured in the demo).
  double plannableBudget() const {
    const double left = budgetLeft();
    return left - longest_call_ - p_.budget_reserve - p_.budget_margin * left;
  }

  MissionCommand requestPlan(const MissionCommand& first) {
    if (first.source != MissionCommand::Source::PlanSearch) return requestTeamPlan(first);
    // A plan that no longer fits when it arrives (the call took longer than reserved) is asked
    // for again with what is left; then, still too long, it is not followed.
    constexpr int kAttempts = 3;
    MissionCommand cmd = first;
    for (int attempt = 1;; ++attempt) {
      const MissionCommand next = requestPlanOnce(cmd);
      if (next.type != Command::DriveToViewpoint ||
          fitsBudget(current_plan_.mission_time, budgetLeft() - p_.budget_reserve))
        return next;
      ROS_WARN("executor: a plan of %.1f s arrived with %.1f s left%s", current_plan_.mission_time, budgetLeft(),
               attempt < kAttempts ? ": asking again" : ": going home");
      if (attempt >= kAttempts)
        return withMission([](MissionStateMachine& m) { return m.abandonPlan("no plan fits the budget left"); });
      cmd = withMission([&](MissionStateMachine& m) { return m.replanInstead(budgetLeft()); });
      if (cmd.type != Command::RequestPlan) return cmd;
    }
  }

  MissionCommand requestPlanOnce(const MissionCommand& cmd) {
    msgs::PlanSearch srv;
    // The planner refuses a budget <= 0: a tiny one gives the empty plan (home from here).
    srv.request.time_budget = std::max(1e-3, std::min(cmd.budget_left, plannableBudget()));
    srv.request.planning_timeout = p_.planning_timeout;
    srv.request.return_home = true;
    srv.request.home.x = home_.x;
    srv.request.home.y = home_.y;
    srv.request.exclude_objects = cmd.exclude;
    const ros::WallTime wait_start = ros::WallTime::now();
    bool waited = false;
    for (;;) {
      if (!ros::ok()) return withMission([](MissionStateMachine& m) { return m.onNoPlan("no plan"); });
      if (ros::service::exists(p_.plan_service, false)) {
        const ros::WallTime t0 = ros::WallTime::now();
        const ros::Time t0_ros = ros::Time::now();
        if (ros::service::call(p_.plan_service, srv)) {
          longest_call_ = std::max(longest_call_, (ros::Time::now() - t0_ros).toSec());
          record(srv, (ros::WallTime::now() - t0).toSec(), cmd.budget_left);
          if (!srv.response.success) {
            ROS_INFO("executor: no plan: %s", srv.response.message.c_str());
            current_plan_ = msgs::ViewpointPlan();
          } else {
            current_plan_ = srv.response.plan;
          }
          return withMission(
              [&](MissionStateMachine& m) { return m.onPlan(toMissionPlan(current_plan_), budgetLeft()); });
        }
      }
      if (!waited) {
        waited = true;
        ++log_.planner_restarts_waited;
        ROS_WARN("executor: %s is not answering; waiting up to %.0f s", p_.plan_service.c_str(), p_.planner_wait);
      }
      if ((ros::WallTime::now() - wait_start).toSec() > p_.planner_wait)
        return withMission([](MissionStateMachine& m) { return m.onNoPlan("planner unavailable"); });
      ros::WallDuration(0.5).sleep();
    }
  }

  void record(const msgs::PlanSearch& srv, double seconds, double left) {
    record(srv.response.plan, srv.response.success, srv.response.message, seconds, left);
  }

  void record(const msgs::ViewpointPlan& plan, bool success, const std::string& message, double seconds, double left) {
    MissionLog::PlanRecord r;
    r.time = (ros::Time::now() - mission_start_).toSec();
    r.budget_left = left;
    r.viewpoints = static_cast<int>(plan.viewpoints.size());
    r.mission_time = plan.mission_time;
    r.expected_reward = plan.expected_reward;
    r.call_seconds = seconds;
    r.status = success ? plan.status : "no plan";
    r.solver = plan.solver;
    r.message = message;
    {
      std::lock_guard<std::mutex> l(mutex_);
      r.candidates_open = mission_.openCandidates();
      log_.plans.push_back(r);
    }
    ROS_INFO("executor: plan %zu: %d viewpoints, %.1f of %.1f s, %s, %.3f s", log_.plans.size(), r.viewpoints,
             r.mission_time, left, r.status.c_str(), seconds);
  }

  void finish() {
    std::lock_guard<std::mutex> l(mutex_);
    const SimWorld* w = world_ ? &*world_ : nullptr;
    const std::string text = formatMissionReport(log_, w);
    std::cout << "\n" << text << std::flush;
    const nlohmann::json j = missionToJson(log_, w);
    const std::string dir = team() && !p_.output_dir.empty() ? p_.output_dir + "/" + p_.robot_id : p_.output_dir;
    if (!dir.empty()) {
      try {
        std::filesystem::create_directories(dir);
        std::ofstream(dir + "/mission.json") << j.dump(2) << "\n";
        std::ofstream(dir + "/mission_report.txt") << text;
        if (grid_.width > 0)
          cv::imwrite(dir + "/mission.png", drawMission(grid_, log_, w));
        else
          ROS_WARN("executor: no map received; mission.png not written");
        ROS_INFO("executor: wrote %s/mission.json, %smission_report.txt", dir.c_str(),
                 grid_.width > 0 ? "mission.png, " : "");
      } catch (const std::exception& e) {
        ROS_ERROR("executor: output_dir %s: %s", dir.c_str(), e.what());
      }
    }
    std_msgs::String s;
    s.data = j.dump();
    report_pub_.publish(s);
  }

  // ---- team mode

  void onTeamPlan(const msgs::ViewpointPlan::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    latest_team_plan_ = *m;
  }

  void publishResult(const std::string& object_id, const std::string& viewpoint_id, std::uint8_t result) {
    msgs::ObservationResult r;
    r.header.stamp = ros::Time::now();
    r.header.frame_id = p_.map_frame;
    r.object_id = object_id;
    r.robot_id = p_.robot_id;
    r.viewpoint_id = viewpoint_id;
    r.result = result;
    result_pub_.publish(r);
    plan_after_ = r.header.stamp;
    ROS_INFO("executor: published %s for %s (%s)",
             result == msgs::ObservationResult::UNREACHED ? "UNREACHED" : "FAILED", object_id.c_str(),
             viewpoint_id.c_str());
  }

  // RequestPlan in team mode: the lead's plan_team call, or the wait for the planner's replan.
  MissionCommand requestTeamPlan(const MissionCommand& cmd) {
    const bool got = cmd.source == MissionCommand::Source::TeamCall ? callPlanTeam() : waitForTeamPlan(cmd);
    if (!got) return withMission([](MissionStateMachine& m) { return m.onNoPlan("no team plan"); });
    const MissionCommand next =
        withMission([&](MissionStateMachine& m) { return m.onPlan(toMissionPlan(current_plan_), budgetLeft()); });
    if (next.type != Command::DriveToViewpoint) return next;
    // Its times count from its origin; the planner owns the team's budgets, the budget here is hard.
    const double left = current_plan_.mission_time - (ros::Time::now() - current_plan_.header.stamp).toSec();
    if (fitsBudget(left, budgetLeft() - p_.budget_reserve)) return next;
    ROS_WARN("executor: the team plan needs %.1f s more, %.1f s are left: going home", left, budgetLeft());
    return withMission([](MissionStateMachine& m) { return m.abandonPlan("team plan does not fit the budget left"); });
  }

  // Robot k's budget for the plan: its own (team_budgets) or the lead's, less what the lead has
  // used and the same reserves as plannableBudget.
  double teamBudget(std::size_t k) const {
    if (team_budgets_.empty()) return std::max(1e-3, plannableBudget());
    const double left = team_budgets_[k] - (ros::Time::now() - mission_start_).toSec();
    return std::max(1e-3, left - longest_call_ - p_.budget_reserve - p_.budget_margin * left);
  }

  bool callPlanTeam() {
    const std::string service = p_.planner_ns + "/plan_team";
    msgs::PlanTeam srv;
    for (std::size_t k = 0; k < team_robots_.size(); ++k) {
      msgs::RobotRequest r;
      r.id = team_robots_[k];
      r.time_budget = teamBudget(k);
      // The robots are at their starts after the look-around: a plan that ends where the robot is
      // ends at home. The lead knows its home exactly.
      if (r.id == p_.robot_id) {
        r.base_frame = p_.base_frame;
        r.return_home = true;
        r.home.x = home_.x;
        r.home.y = home_.y;
      }
      srv.request.robots.push_back(r);
    }
    srv.request.planning_timeout = p_.planning_timeout;
    ROS_INFO("executor: plan_team for %zu robots", team_robots_.size());
    if (!ros::service::waitForService(service, ros::Duration(p_.planner_wait))) {
      ROS_WARN("executor: %s unavailable after %.0f s", service.c_str(), p_.planner_wait);
      return false;
    }
    const ros::WallTime t0 = ros::WallTime::now();
    const ros::Time t0_ros = ros::Time::now();
    const double left = budgetLeft();
    if (!ros::service::call(service, srv)) {
      ROS_WARN("executor: %s failed", service.c_str());
      return false;
    }
    longest_call_ = std::max(longest_call_, (ros::Time::now() - t0_ros).toSec());
    current_plan_ = msgs::ViewpointPlan();  // an unsuccessful call: the empty plan
    current_plan_.header.stamp = ros::Time::now();
    const auto& ids = srv.response.plan.robot_ids;
    const auto mine = std::find(ids.begin(), ids.end(), p_.robot_id);
    if (srv.response.success && mine != ids.end() && std::size_t(mine - ids.begin()) < srv.response.plan.plans.size())
      current_plan_ = srv.response.plan.plans[mine - ids.begin()];
    else
      ROS_INFO("executor: no team plan: %s", srv.response.message.c_str());
    record(current_plan_, srv.response.success, srv.response.message, (ros::WallTime::now() - t0).toSec(), left);
    return true;
  }

  // The planner's plan for this robot stamped at or after plan_after_ (its last result; ros::Time()
  // = any), waited for up to planner_wait (the first) or team_plan_wait.
  bool waitForTeamPlan(const MissionCommand& cmd) {
    if (cmd.stale) plan_after_ = current_plan_.header.stamp + ros::Duration(0, 1);
    const bool idle = cmd.stale && current_plan_.viewpoints.empty();  // an empty plan: nothing to do yet
    const double idle_home_drive = current_plan_.mission_time;
    const bool first = plan_after_.isZero();
    const double wait = first ? p_.planner_wait : p_.team_plan_wait;
    const ros::WallTime t0 = ros::WallTime::now();
    const double left = budgetLeft();
    for (;;) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        if (latest_team_plan_ && latest_team_plan_->header.stamp >= plan_after_) {
          current_plan_ = *latest_team_plan_;
          break;
        }
      }
      if (!ros::ok()) return false;
      // Waiting idle after an empty plan spends budget (simulated time runs on): no longer than
      // what is left beyond its drive home.
      if (idle && budgetLeft() <= idle_home_drive + p_.budget_reserve) {
        ROS_INFO("executor: idle until the budget left (%.1f s) is the drive home: no new plan came", budgetLeft());
        return false;
      }
      if ((ros::WallTime::now() - t0).toSec() > wait) {
        ROS_WARN("executor: no plan on %s/%s/plan newer than %.2f within %.0f s", p_.planner_ns.c_str(),
                 p_.robot_id.c_str(), plan_after_.toSec(), wait);
        return false;
      }
      ros::WallDuration(0.02).sleep();
    }
    record(current_plan_, true, cmd.stale ? "after a stale plan" : "", (ros::WallTime::now() - t0).toSec(), left);
    return true;
  }

  void leaveTeam(const std::string& reason) {
    const std::string service = p_.planner_ns + "/robot_lost";
    msgs::RobotLost srv;
    srv.request.robot_id = p_.robot_id;
    srv.request.reason = "executor going home: " + reason;
    srv.request.done = reason.rfind("lost", 0) != 0;  // "lost: ..." is a fault; anything else ends its mission
    if (ros::service::waitForService(service, ros::Duration(1.0)) && ros::service::call(service, srv))
      ROS_INFO("executor: left the team (%s): %s", reason.c_str(), srv.response.message.c_str());
    else
      ROS_WARN("executor: %s unavailable; the planner may still plan for this robot", service.c_str());
  }

  // The lead, after its own mission: every robot's report (bounded wait), then the team's.
  void writeTeamReport() {
    const ros::WallTime t0 = ros::WallTime::now();
    auto have = [&] {
      std::lock_guard<std::mutex> l(mutex_);
      return team_reports_.size() + 1 >= team_robots_.size();
    };
    ROS_INFO("executor: waiting up to %.0f s for the team's reports", p_.team_report_wait);
    while (ros::ok() && !have() && (ros::WallTime::now() - t0).toSec() < p_.team_report_wait)
      ros::WallDuration(0.1).sleep();
    std::lock_guard<std::mutex> l(mutex_);
    TeamMission team;
    for (const std::string& id : team_robots_) {
      if (id == p_.robot_id) {
        team.robots.push_back(log_);
        continue;
      }
      const auto it = team_reports_.find(id);
      if (it == team_reports_.end()) {
        team.missing.push_back(id);
        continue;
      }
      try {
        team.robots.push_back(missionFromJson(nlohmann::json::parse(it->second)));
        if (team.robots.back().robot_id.empty()) team.robots.back().robot_id = id;
      } catch (const std::exception& e) {
        ROS_WARN("executor: %s's report unreadable: %s", id.c_str(), e.what());
        team.missing.push_back(id);
      }
    }
    const SimWorld* w = world_ ? &*world_ : nullptr;
    const std::string text = formatTeamReport(team, w);
    std::cout << "\n" << text << std::flush;
    const std::string& dir = p_.output_dir;
    if (dir.empty()) return;
    try {
      std::filesystem::create_directories(dir);
      std::ofstream(dir + "/mission.json") << teamToJson(team, w).dump(2) << "\n";
      std::ofstream(dir + "/mission_report.txt") << text;
      if (grid_.width > 0) cv::imwrite(dir + "/mission.png", drawTeamMission(grid_, team, w));
      ROS_INFO("executor: wrote the team's %s/mission.json, %smission_report.txt", dir.c_str(),
               grid_.width > 0 ? "mission.png, " : "");
    } catch (const std::exception& e) {
      ROS_ERROR("executor: output_dir %s: %s", dir.c_str(), e.what());
    }
  }

  ros::NodeHandle nh_;
  const ExecutorParams p_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  MoveBaseClient move_base_;
  ros::Publisher report_pub_;
  ros::Subscriber cand_sub_, map_sub_;
  // Team mode.
  std::vector<std::string> team_robots_;
  std::vector<double> team_budgets_;
  ros::Publisher result_pub_;
  ros::Subscriber team_plan_sub_;
  std::vector<ros::Subscriber> report_subs_;
  std::optional<msgs::ViewpointPlan> latest_team_plan_;  // under mutex_
  std::map<std::string, std::string> team_reports_;      // id -> JSON, under mutex_
  ros::Time plan_after_;                                 // the last result's time (mission thread)
  ros::Timer traj_timer_;
  double longest_call_ = 0;  // ROS seconds of the longest plan_search call so far
  std::optional<SimWorld> world_;

  std::mutex mutex_;  // log_, grid_, mission_
  MissionLog log_;
  OccupancyGrid grid_;
  MissionStateMachine mission_;
  Pose2D home_;
  msgs::ViewpointPlan current_plan_;               // the plan last received (mission thread only)
  ros::Time mission_start_, leg_start_, leg_end_;  // leg_*: the mission thread's current leg
  std::atomic<bool> started_{false};               // set by the mission thread, read by the timer
};

ExecutorNode::ExecutorNode(ros::NodeHandle nh, ros::NodeHandle pnh) : impl_(std::make_unique<Impl>(nh, pnh)) {}
ExecutorNode::~ExecutorNode() = default;
void ExecutorNode::run() { impl_->run(); }
bool ExecutorNode::shutdownWhenDone() const { return impl_->shutdownWhenDone(); }

}  // namespace osp
