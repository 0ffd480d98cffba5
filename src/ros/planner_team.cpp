// The planner node's team calls (doc/ros.md, "Teams"): plan_team starts a mission for several
// robots; a result of any of them, a robot lost (robot_lost, UNREACHED twice, no pose for
// robot_timeout s) replans the whole team in the background. The rules are PlanningSession's;
// this file converts messages, looks poses up in tf and publishes.
#include <tf2/utils.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/ros/conversions.h"
#include "object_search_planner/ros/planner_node.h"
#include "object_search_planner/sim/mission_report.h"

namespace osp {
namespace {

std_msgs::ColorRGBA robotColourMsg(std::size_t k, float alpha = 1.0f) { return toColorMsg(robotColour(k), alpha); }

std::string defaultBaseFrame(const std::string& id) { return id + "/base_link"; }

}  // namespace

bool PlannerNode::onPlanTeam(msgs::PlanTeam::Request& req, msgs::PlanTeam::Response& res) {
  const auto t0 = Clock::now();
  res.plan.status = "not solved";
  auto refuse = [&](const std::string& why) {
    res.success = false;
    res.message = why;
    res.plan.message = why;
    ROS_WARN("object_search_planner: plan_team: %s", why.c_str());
    noteRefusal(why);
    return true;
  };
  const PlannerParams p = params();
  TeamRequest team;
  team.solver = req.solver.empty() ? p.team_solver : req.solver;
  team.timeout = req.planning_timeout;
  if (!std::isfinite(team.timeout) || team.timeout < 0 || team.timeout > kMaxTimeLimitS)
    return refuse("planning_timeout must be a finite number in [0, 1e6] s (0 = ~planning_timeout)");
  try {
    makeTeamSolver(team.solver);
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  if (req.robots.empty()) return refuse("robots: at least one robot");
  std::vector<TeamRobotRequest> robots;
  for (std::size_t k = 0; k < req.robots.size(); ++k) {
    const msgs::RobotRequest& r = req.robots[k];
    const std::string field = "robots[" + std::to_string(k) + "]";
    // Robot ids name topics (~<id>/plan) and frames (<id>/base_link): one plain name, a letter
    // then letters, digits and '_' ("r1/" and "r1" would share a topic; "~r1" is private).
    const bool plain = !r.id.empty() && std::isalpha(static_cast<unsigned char>(r.id.front())) &&
                       std::all_of(r.id.begin(), r.id.end(),
                                   [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
    if (!plain)
      return refuse(field + ".id: '" + r.id +
                    "' is not a plain ROS name (a letter, then letters, digits and '_': e.g. robot_0)");
    if (!std::isfinite(r.time_budget) || !(r.time_budget > 0))
      return refuse(field + ".time_budget: must be a finite number > 0 (robot '" + r.id + "')");
    TeamRobotRequest t;
    t.id = r.id;
    t.budget = r.time_budget;
    if (r.return_home) {
      if (!std::isfinite(r.home.x) || !std::isfinite(r.home.y)) return refuse(field + ".home: not finite");
      t.home = Point2{r.home.x, r.home.y};
    }
    if (r.use_start) {
      t.start = fromPoseMsg(r.start);
      team.base_frame[r.id] = "";
    } else {
      const std::string frame = r.base_frame.empty() ? defaultBaseFrame(r.id) : r.base_frame;
      try {
        const auto tf = tf_buffer_.lookupTransform(p.map_frame, frame, ros::Time(0), ros::Duration(0.5));
        t.start = {tf.transform.translation.x, tf.transform.translation.y, tf2::getYaw(tf.transform.rotation)};
      } catch (const tf2::TransformException& e) {
        return refuse(field + ": cannot look up robot '" + r.id + "' (" + p.map_frame + " -> " + frame +
                      "): " + e.what() + " (set base_frame, or use_start with a start pose)");
      }
      team.base_frame[r.id] = frame;
    }
    robots.push_back(t);
  }
  const double timeout = team.timeout > 0 ? team.timeout : p.planning_timeout;
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
  std::string refused;  // said after the lock: refuse() takes state_mutex_ (diagnostics)
  // The mission this call replaces, kept until the new one has a plan: a call refused while
  // building (a start off the map) must not end the robots' mission in progress.
  std::optional<PlanningSession> previous_session;
  std::optional<TeamRequest> previous_team;
  unsigned resets = 0;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    if (!state_.world) {
      refused = "no map received yet on " + map_sub_.getTopic();
    } else if (state_.candidates.empty()) {
      refused = "no candidates received yet on " + cand_sub_.getTopic();
    } else {
      try {
        previous_session = state_.session;
        previous_team = state_.team;
        resets = state_.resets;
        state_.session.startTeam(robots, {req.exclude_objects.begin(), req.exclude_objects.end()},
                                 ros::Time::now().toSec());
        state_.team = team;
        state_.policy.reset();  // a one-robot policy does not survive a team mission
      } catch (const InputError& e) {
        refused = e.what();
      }
    }
  }
  if (!refused.empty()) return refuse(refused);
  // A one-robot replan must not publish over the team's plans.
  {
    std::lock_guard<std::mutex> l(replan_mutex_);
    replan_pending_ = false;
  }
  const TeamAnswer a = planTeamNow(team, deadline, nullptr, false);
  if (!a.success) {
    std::lock_guard<std::mutex> l(state_mutex_);
    if (resets == state_.resets && previous_session) {
      state_.session = *previous_session;
      state_.team = previous_team;
      if (state_.team) {
        res.message = a.message + " (the team mission in progress goes on)";
        res.success = false;
        res.plan = teamPlanMsg(a);
        return true;
      }
    }
  }
  res.success = a.success;
  res.message = a.message;
  res.plan = teamPlanMsg(a);
  return true;
}

TeamAnswer PlannerNode::planTeamNow(const TeamRequest& team, Clock::time_point deadline,
                                    const std::atomic<bool>* cancel, bool background_replan) {
  TeamAnswer a;
  try {
    const std::unique_lock<std::timed_mutex> serial = waitForSolver(deadline, cancel, background_replan);
    struct Release {
      PlannerNode& node;
      ~Release() { node.solving_until_ = 0, node.replan_solving_ = false; }
    } release{*this};
    solving_until_ = deadline.time_since_epoch().count();
    replan_solving_ = background_replan;
    const ProgressScope in_progress(progress_);
    updateTeamPoses();
    PlanningSession::TeamJob job;
    std::shared_ptr<const World> world;
    unsigned resets = 0;
    {
      std::lock_guard<std::mutex> l(state_mutex_);
      if (!state_.team || !state_.world) throw Refusal("no team mission (reset) or no map");
      world = state_.world;
      resets = state_.resets;
      job = state_.session.prepareTeam(ros::Time::now().toSec());
    }
    const PlannerParams p = params();
    TeamSolveOptions options;
    options.base.max_memory_mb = static_cast<std::size_t>(p.max_memory_mb);
    options.base.stop_on_stagnation = true;  // a robot waits for this answer
    options.base.inject_cbc_fault = p.inject_cbc_fault;
    // What is left of the deadline, less a reserve for publishing the plans and their paths.
    constexpr double kPublishReserve = 0.3;
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count() - kPublishReserve;
    a = PlanningSession::planTeamJob(job, *world->builder, team.solver, options,
                                     Deadline(std::max(0.05, left), cancel));
    if (background_replan && replan_cancel_) throw Refusal("team replan superseded by a call; nothing published");
    std::map<std::string, Pose2D> from;
    {
      std::lock_guard<std::mutex> l(state_mutex_);
      if (resets != state_.resets || !state_.team) throw Refusal("~reset during the team solve: nothing published");
      state_.session.commitTeam(job, a);
      for (const RobotSession& r : state_.session.robots()) from[r.id] = r.pose;
      ++state_.health.calls;
    }
    if (a.success) {
      publishTeam(*world, a, from);
    } else if (job.specs.empty()) {
      team_pub_.publish(teamPlanMsg(a));  // every robot is out: say so on the latched topic
    }
    ROS_INFO("object_search_planner: team plan %u: %s", a.replans, a.message.c_str());
  } catch (const Refusal& r) {
    a.success = false;
    a.message = r.what();
    noteRefusal(a.message, false);
  }
  return a;
}

void PlannerNode::updateTeamPoses() {
  std::map<std::string, std::string> frames;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    if (!state_.team) return;
    frames = state_.team->base_frame;
  }
  const std::string map_frame = params().map_frame;
  const double now = ros::Time::now().toSec();
  std::vector<std::tuple<std::string, Pose2D, double>> poses;
  for (const auto& [id, frame] : frames) {
    if (frame.empty()) {
      poses.emplace_back(id, Pose2D{std::nan(""), 0, 0}, now);  // no tf: alive at its last pose
      continue;
    }
    try {
      const auto tf = tf_buffer_.lookupTransform(map_frame, frame, ros::Time(0));
      const double stamp = tf.header.stamp.isZero() ? now : tf.header.stamp.toSec();
      poses.emplace_back(
          id, Pose2D{tf.transform.translation.x, tf.transform.translation.y, tf2::getYaw(tf.transform.rotation)},
          stamp);
    } catch (const tf2::TransformException&) {
      // No pose: the robot's last one ages until robot_timeout.
    }
  }
  std::lock_guard<std::mutex> l(state_mutex_);
  for (const auto& [id, pose, stamp] : poses) {
    const RobotSession* r = state_.session.robot(id);
    if (!r) continue;
    state_.session.updatePose(id, std::isfinite(pose.x) ? pose : r->pose, stamp);
  }
}

void PlannerNode::onTeamTimer() {
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    if (!state_.team) return;
  }
  updateTeamPoses();
  std::vector<std::string> lost;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    lost = state_.session.loseSilentRobots(ros::Time::now().toSec());
  }
  for (const std::string& id : lost)
    ROS_WARN("object_search_planner: robot %s lost: no pose for %.1f s; its objects go to the others", id.c_str(),
             params().robot_timeout);
  if (!lost.empty()) requestTeamReplan();
}

bool PlannerNode::onRobotLost(msgs::RobotLost::Request& req, msgs::RobotLost::Response& res) {
  std::vector<std::string> given;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    const RobotSession* r = state_.team ? state_.session.robot(req.robot_id) : nullptr;
    if (!r) {
      res.success = false;
      res.message = state_.team ? "robot_id: '" + req.robot_id + "' is not in the team mission"
                                : std::string("no team mission (call plan_team first)");
      return true;
    }
    if (r->status != RobotStatus::Active) {
      res.success = true;
      res.message = "robot '" + req.robot_id + "' is already out of the mission (" + r->lost_reason + ")";
      return true;
    }
    const std::string reason = req.reason.empty() ? std::string("robot_lost called") : req.reason;
    given = state_.session.loseRobot(req.robot_id, reason, req.done);
  }
  res.success = true;
  res.message = "robot '" + req.robot_id + "' " + (req.done ? "ended its mission" : "lost") + "; " +
                std::to_string(given.size()) + " object(s) go back to the team";
  for (std::size_t i = 0; i < given.size(); ++i) res.message += (i ? ", " : ": ") + given[i];
  ROS_INFO("object_search_planner: %s (%s)", res.message.c_str(), req.reason.c_str());
  requestTeamReplan();
  return true;
}

void PlannerNode::requestTeamReplan() {
  std::lock_guard<std::mutex> l(replan_mutex_);
  team_replan_pending_ = true;
  replan_cv_.notify_one();
}

msgs::TeamPlan PlannerNode::teamPlanMsg(const TeamAnswer& a) const {
  msgs::TeamPlan m;
  m.header.frame_id = params().map_frame;
  m.header.stamp = ros::Time(std::max(0.0, a.origin));
  m.expected_reward = a.expected_reward;
  m.makespan = a.makespan;
  m.objects = static_cast<std::uint32_t>(a.objects);
  m.solver = a.result.solver.empty() ? a.solver : a.result.solver;
  m.status = a.status;
  m.lost_robots = a.lost_robots;
  m.replans = a.replans;
  m.message = a.message;
  for (const RobotPlanOut& r : a.plans) {
    msgs::ViewpointPlan vp;
    vp.header = m.header;
    for (const PlannedView& v : r.views) {
      msgs::Viewpoint w;
      w.object_id = v.object_id;
      w.viewpoint_id = v.view_id;
      w.pose = toPoseMsg(v.pose);
      w.observe_time = v.observe_time;
      w.p_success = v.p_success;
      w.arrival_time = v.arrival;
      w.departure_time = v.departure;
      vp.viewpoints.push_back(w);
    }
    vp.time_budget = r.budget_left;
    vp.mission_time = r.mission_time;
    vp.expected_reward = r.expected_reward;
    vp.objects = static_cast<std::uint32_t>(r.views.size());
    vp.solver = m.solver;
    vp.status = a.status;
    m.robot_ids.push_back(r.robot_id);
    m.plans.push_back(vp);
  }
  return m;
}

void PlannerNode::publishTeam(const World& world, const TeamAnswer& a, const std::map<std::string, Pose2D>& from) {
  const msgs::TeamPlan m = teamPlanMsg(a);
  team_pub_.publish(m);
  std::map<std::string, Point2> homes;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    for (const RobotSession& r : state_.session.robots())
      if (r.home) homes[r.id] = *r.home;
  }
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  int marker_id = 0;
  for (std::size_t k = 0; k < m.plans.size(); ++k) {
    const std::string& id = m.robot_ids[k];
    std::pair<ros::Publisher, ros::Publisher> pubs;
    {
      std::lock_guard<std::mutex> l(robot_pubs_mutex_);
      auto it = robot_pubs_.find(id);
      if (it == robot_pubs_.end())
        it = robot_pubs_
                 .emplace(id, std::make_pair(pnh_.advertise<msgs::ViewpointPlan>(id + "/plan", 1, true),
                                             pnh_.advertise<nav_msgs::Path>(id + "/plan_path", 1, true)))
                 .first;
      pubs = it->second;
    }
    pubs.first.publish(m.plans[k]);
    // The path through the grid: from where the robot is, through its viewpoints, to its home.
    std::vector<Point2> stops;
    if (from.count(id)) stops.push_back({from.at(id).x, from.at(id).y});
    for (const msgs::Viewpoint& v : m.plans[k].viewpoints) stops.push_back({v.pose.position.x, v.pose.position.y});
    if (stops.size() > 1 && homes.count(id)) stops.push_back(homes.at(id));
    const nav_msgs::Path path = gridPathMsg(world.builder->planner(), stops, m.header);
    pubs.second.publish(path);
    // Markers in the robot's colour: its path, its viewpoints with their order.
    visualization_msgs::Marker line;
    line.header = m.header;
    line.ns = id + "/path";
    line.id = marker_id++;
    line.type = visualization_msgs::Marker::LINE_STRIP;
    line.scale.x = 0.05;
    line.color = robotColourMsg(k, 0.8f);
    line.pose.orientation.w = 1.0;
    for (const auto& ps : path.poses) line.points.push_back(ps.pose.position);
    if (line.points.size() > 1) markers.markers.push_back(line);
    for (std::size_t v = 0; v < m.plans[k].viewpoints.size(); ++v) {
      const msgs::Viewpoint& w = m.plans[k].viewpoints[v];
      visualization_msgs::Marker arrow;
      arrow.header = m.header;
      arrow.ns = id + "/viewpoints";
      arrow.id = marker_id++;
      arrow.type = visualization_msgs::Marker::ARROW;
      arrow.pose = w.pose;
      arrow.pose.position.z = 0.05;
      arrow.scale.x = 0.5;
      arrow.scale.y = arrow.scale.z = 0.1;
      arrow.color = robotColourMsg(k);
      markers.markers.push_back(arrow);
      visualization_msgs::Marker text = arrow;
      text.ns = id + "/order";
      text.id = marker_id++;
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      text.text = id + " " + std::to_string(v + 1) + ": " + w.object_id;
      text.pose.position.z = 0.6;
      text.scale.x = text.scale.y = 0;
      text.scale.z = 0.25;
      markers.markers.push_back(text);
    }
  }
  marker_pub_.publish(markers);
}

}  // namespace osp
