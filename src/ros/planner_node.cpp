#include "object_search_planner/ros/planner_node.h"

#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <unordered_set>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/bounds.h"
#include "object_search_planner/io/parameter_table.h"
#include "object_search_planner/io/plan_json.h"
#include "object_search_planner/io/problem_yaml.h"
#include "object_search_planner/ros/conversions.h"
#include "object_search_planner/ros/node_params.h"
#include "object_search_planner/ros/planner_diagnostics.h"
#include "object_search_planner/session/online_plan.h"
#include "object_search_planner/sim/map_image.h"

namespace osp {

namespace {

bool isAdaptive(const std::string& solver) { return solver == "adaptive" || solver == "adaptive-milp"; }

// The same colour per object as the mission drawings (sim/map_image.h).
std_msgs::ColorRGBA colour(int i, float alpha = 1.0f) { return toColorMsg(objectColour(i), alpha); }

// "3 x: a, b, c" with the first few ids only: a message of 100,000 candidates made 5 MB answers.
constexpr std::size_t kIdsShown = 5;
std::string countWithFirstIds(const std::vector<std::string>& ids) {
  std::string s = std::to_string(ids.size()) + " (";
  for (std::size_t i = 0; i < ids.size() && i < kIdsShown; ++i) s += (i ? ", " : "") + ids[i];
  return s + (ids.size() > kIdsShown ? ", ...)" : ")");
}

}  // namespace

PlannerNode::PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  params_ = readPrivateParams<PlannerParams>(pnh_, "object_search_planner", &validatePlannerParams);
  warnUnknownPrivateParams<PlannerParams>(pnh_, "object_search_planner");
  std::vector<double> start;  // a list: not in the parameter table
  if (pnh_.getParam("start", start)) {
    if (start.size() < 2)
      ROS_WARN("~start: expected [x, y] or [x, y, yaw]; ignored");
    else
      start_param_ = {start[0], start[1], start.size() > 2 ? start[2] : 0.0}, have_start_param_ = true;
  }
  if (!params_.inject_cbc_fault.empty())
    ROS_WARN("object_search_planner: ~inject_cbc_fault=%s: every CBC solve will fail (tests only)",
             params_.inject_cbc_fault.c_str());

  plan_pub_ = pnh_.advertise<msgs::ViewpointPlan>("plan", 1, true);
  path_pub_ = pnh_.advertise<nav_msgs::Path>("plan_path", 1, true);
  marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  map_sub_ = nh_.subscribe("map", 1, &PlannerNode::onMap, this);
  cand_sub_ = nh_.subscribe("candidates", 10, &PlannerNode::onCandidates, this);
  obs_sub_ = nh_.subscribe("observation_results", 10, &PlannerNode::onObservation, this);
  cloud_sub_ = nh_.subscribe("cloud", 1, &PlannerNode::onCloud, this);
  plan_srv_ = pnh_.advertiseService("plan_search", &PlannerNode::onPlanSearch, this);
  reset_srv_ = pnh_.advertiseService("reset", &PlannerNode::onReset, this);
  team_pub_ = pnh_.advertise<msgs::TeamPlan>("team_plan", 1, true);
  team_srv_ = pnh_.advertiseService("plan_team", &PlannerNode::onPlanTeam, this);
  lost_srv_ = pnh_.advertiseService("robot_lost", &PlannerNode::onRobotLost, this);
  state_.session.setOptions(SessionOptions{params_.robot_timeout});
  team_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { onTeamTimer(); });
  action_ = std::make_unique<actionlib::SimpleActionServer<msgs::PlanSearchAction>>(
      pnh_, "search", [this](const msgs::PlanSearchGoalConstPtr& g) { onSearchGoal(g); }, false);
  action_->start();
  replan_thread_ = std::thread(&PlannerNode::replanLoop, this);
  reconfigure_ =
      std::make_unique<ParameterReconfigureServer>(pnh_, params_, [this](const PlannerParams& p) { applyParams(p); });
  diagnostics_.setHardwareID("none");
  diagnostics_.add("planner", [this](diagnostic_updater::DiagnosticStatusWrapper& stat) {
    PlannerHealth h;
    {
      std::lock_guard<std::mutex> l(state_mutex_);
      h = state_.health;
    }
    reportHealth(h, wallSeconds(), stat);
  });
  diagnostics_timer_ =
      nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_.update(); });
  ROS_INFO("object_search_planner: ready (solver %s, map frame %s, base frame %s)", params_.solver.c_str(),
           params_.map_frame.c_str(), params_.base_frame.c_str());
}

PlannerNode::~PlannerNode() {
  {
    std::lock_guard<std::mutex> l(replan_mutex_);
    stopping_ = true;
  }
  replan_cv_.notify_all();
  if (replan_thread_.joinable()) replan_thread_.join();
  if (action_) action_->shutdown();
}

void PlannerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  try {
    const OccupancyGrid grid = fromGridMsg(*msg);
    const PlannerParams p = params();
    if (!msg->header.frame_id.empty() && msg->header.frame_id != p.map_frame)
      ROS_WARN_THROTTLE(10, "map: frame '%s' differs from map_frame '%s'", msg->header.frame_id.c_str(),
                        p.map_frame.c_str());
    const std::shared_ptr<World> w = makeWorld(grid, p);
    std::lock_guard<std::mutex> l(state_mutex_);
    w->version = ++state_.map_versions;
    state_.world = w;  // a solve in progress keeps its own snapshot
    state_.map_error.clear();
    state_.health.map_received_s = wallSeconds();
    char summary[96];
    std::snprintf(summary, sizeof summary, "%dx%d at %.3f m", grid.width, grid.height, grid.resolution);
    state_.health.map_summary = summary;
    state_.health.map_error.clear();
    ROS_INFO("object_search_planner: map %dx%d at %.3f m received (planning grid %.3f m)", grid.width, grid.height,
             grid.resolution, w->builder->planner().planningResolution());
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> l(state_mutex_);
    state_.map_error = std::string("the last map on ") + map_sub_.getTopic() + " was rejected: " + e.what() +
                       (state_.world ? " (planning on the previous map)" : "");
    state_.health.map_error = e.what();
    ROS_WARN_THROTTLE(5, "map: dropped: %s", e.what());
  }
}

void PlannerNode::onCandidates(const msgs::CandidateObjectArray::ConstPtr& msg) {
  std::vector<Candidate> out;
  std::vector<std::string> dropped;
  std::string reason;  // of the transform
  const std::string frame = msg->header.frame_id.empty() ? params().map_frame : msg->header.frame_id;
  // One lookup per message, with a short wait: the callback must not stall the spinner threads.
  std::optional<geometry_msgs::TransformStamped> tf;
  if (frame != params().map_frame) {
    try {
      tf = tf_buffer_.lookupTransform(params().map_frame, frame, msg->header.stamp,
                                      ros::Duration(params().candidate_tf_timeout));
    } catch (const tf2::TransformException& e) {
      reason = "without a transform " + frame + " -> " + params().map_frame + ": " + e.what();
    }
  }
  // Dropped with a note, never failing every call: no transform, a repeated id (the first is
  // kept), a reward outside [kMinCandidateReward, kMaxCandidateReward].
  std::vector<std::string> no_tf, duplicate, bad_reward;
  std::set<std::string> ids;
  std::size_t index = 0;
  for (const auto& c : msg->candidates) {
    const std::string id = c.id.empty() ? c.label + "_" + std::to_string(index) : c.id;
    ++index;
    if (frame != params().map_frame && !tf) {
      no_tf.push_back(id);
      continue;
    }
    if (!ids.insert(id).second) {
      duplicate.push_back(id);
      continue;
    }
    Candidate k = fromCandidateMsg(c);
    if (!validCandidateReward(k.reward)) {
      bad_reward.push_back(id + "=" + std::to_string(k.reward));
      continue;
    }
    geometry_msgs::Point mapped = c.position;
    if (tf) tf2::doTransform(c.position, mapped, *tf);
    k.id = id;
    k.x = mapped.x;
    k.y = mapped.y;
    k.z = mapped.z;
    out.push_back(k);
  }
  std::vector<std::string> why;
  if (!no_tf.empty()) why.push_back(countWithFirstIds(no_tf) + " " + reason);
  if (!duplicate.empty()) why.push_back(countWithFirstIds(duplicate) + " repeated an earlier id (the first kept)");
  if (!bad_reward.empty())
    why.push_back(countWithFirstIds(bad_reward) + " with a reward outside " + kCandidateRewardRange);
  for (auto* list : {&no_tf, &duplicate, &bad_reward}) dropped.insert(dropped.end(), list->begin(), list->end());
  reason.clear();
  for (const auto& w : why) reason += (reason.empty() ? "" : "; ") + w;
  if (!dropped.empty())
    ROS_WARN_THROTTLE(5, "candidates: dropped %zu candidate(s): %s", dropped.size(), reason.c_str());
  bool new_for_the_team = false;  // a team mission replans when a candidate appears
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    if (state_.team && state_.session.teamActive()) {
      std::unordered_set<std::string> known;
      for (const Candidate& c : state_.candidates) known.insert(c.id);
      for (const Candidate& c : out)
        if (!known.count(c.id)) new_for_the_team = true;
    }
    state_.candidates = std::move(out);
    state_.session.setCandidates(state_.candidates);
    state_.dropped_candidates = std::move(dropped);
    state_.dropped_reason = reason;
    state_.health.candidates = state_.candidates.size();
    state_.health.dropped_candidates = state_.dropped_candidates.size();
  }
  if (new_for_the_team) requestTeamReplan();
}

void PlannerNode::onObservation(const msgs::ObservationResult::ConstPtr& msg) {
  std::optional<ServedPolicy> served;  // the policy foresaw this outcome: publish its next plan
  msgs::ViewpointPlan next;
  bool team_result = false;  // a team robot's: replans the team
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    // A result for an id the planner does not know (not in the last candidates message) says
    // nothing about its plan: no replan, nothing for ~reset to forget.
    if (std::none_of(state_.candidates.begin(), state_.candidates.end(),
                     [&](const Candidate& c) { return c.id == msg->object_id; })) {
      ROS_WARN("observation_results: unknown candidate id '%s' ignored", msg->object_id.c_str());
      return;
    }
    ObservationEvent e;
    e.robot_id = msg->robot_id;
    e.object_id = msg->object_id;
    e.view_id = msg->viewpoint_id;
    e.time = (msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp).toSec();
    switch (msg->result) {
      case msgs::ObservationResult::IDENTIFIED: e.kind = ResultKind::Identified; break;
      case msgs::ObservationResult::REJECTED: e.kind = ResultKind::Rejected; break;
      case msgs::ObservationResult::FAILED: e.kind = ResultKind::Failed; break;
      case msgs::ObservationResult::UNREACHED: e.kind = ResultKind::Unreached; break;
      default:
        ROS_WARN_THROTTLE(5, "observation_results: unknown result %d for '%s' ignored", msg->result,
                          msg->object_id.c_str());
        return;
    }
    team_result = !msg->robot_id.empty() && state_.team && state_.session.teamActive();
    // A one-robot result without a view id is about the viewpoint planned for its object.
    if (!team_result && e.view_id.empty())
      for (const auto& v : state_.last_plan)
        if (v.object_id == msg->object_id) e.where = fromPoseMsg(v.pose);
    const std::string ignored = state_.session.onResult(e);
    if (!ignored.empty()) {
      ROS_WARN("observation_results: %s: ignored", ignored.c_str());
      return;
    }
    if (state_.policy && !team_result) {
      ServedPolicy& sp = *state_.policy;
      const bool left = msg->result != msgs::ObservationResult::FAILED;
      const int observed = sp.follower->current();
      PolicyFollower::Decision d = sp.follower->observe(msg->object_id, left, (ros::Time::now() - sp.origin).toSec());
      if (d.followed) {
        const std::string stale = newCandidateFor(sp, {});
        if (!stale.empty()) d.followed = false, d.reason = stale;
      }
      if (d.followed) {
        sp.advanced = true;
        sp.observed = observed;
        sp.next = sp.follower->current();
        sp.last = d;
        served = sp;
        next = policyPlanMsg(sp, state_.last_request.budget - (ros::Time::now() - state_.last_call).toSec());
        next.header.frame_id = params().map_frame;
        next.header.stamp = ros::Time::now();
        state_.last_plan = next.viewpoints;  // a FAILED result for it uses its viewpoints up
        ROS_INFO("object_search_planner: adaptive policy: %s", d.reason.c_str());
      } else {
        ROS_INFO("object_search_planner: adaptive policy dropped (%s); the next call solves again", d.reason.c_str());
        state_.policy.reset();
      }
    }
  }
  policy_cv_.notify_all();
  ROS_INFO("object_search_planner: %s%s %s", msg->robot_id.empty() ? "" : (msg->robot_id + ": ").c_str(),
           msg->object_id.c_str(),
           msg->result == msgs::ObservationResult::UNREACHED ? "unreached" : observationResultToString(msg->result));
  if (team_result) {
    requestTeamReplan();
    return;
  }
  if (served) {
    // The outcome is in the policy: its next decisions go out at once, no replan.
    const SearchProblem& p = served->follower->problem();
    const PolicyNode& observed = served->follower->policy().nodes[served->observed];
    publish(*served->world, p, served->last.remaining, p.objects[observed.object].viewpoints[observed.viewpoint].pose,
            next, served->home);
    return;
  }
  if (params().replan_on_result) {
    std::lock_guard<std::mutex> l(replan_mutex_);
    replan_pending_ = true;
    replan_cv_.notify_one();
  }
}

void PlannerNode::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  std::shared_ptr<const World> w;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    w = state_.world;
  }
  if (!w) return;
  try {
    const auto tf =
        tf_buffer_.lookupTransform(params().map_frame, msg->header.frame_id, msg->header.stamp, ros::Duration(0.2));
    std::vector<Point3> pts;
    sensor_msgs::PointCloud2ConstIterator<float> x(*msg, "x"), y(*msg, "y"), z(*msg, "z");
    for (; x != x.end(); ++x, ++y, ++z) {
      geometry_msgs::Point p, q;
      p.x = *x, p.y = *y, p.z = *z;
      tf2::doTransform(p, q, tf);
      pts.push_back({q.x, q.y, q.z});
    }
    const auto& t = tf.transform.translation;
    // The OcTree is shared with solves in progress only through const access; insertion replaces it.
    auto copy = std::make_shared<World>(*w);
    auto octomap = std::make_shared<OctomapWorld>(w->octomap->clone());
    octomap->insertCloud(pts, {t.x, t.y, t.z}, params().build.viewpoints.max_range * 3);
    copy->octomap = octomap;
    copy->builder = std::make_shared<ProblemBuilder>(w->builder->withWorld(octomap));
    std::lock_guard<std::mutex> l(state_mutex_);
    if (state_.world == w) state_.world = copy;
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE(5, "cloud: dropped: %s", e.what());
  }
}

bool PlannerNode::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> l(state_mutex_);
  res.message = "forgot " + std::to_string(state_.session.finished().size()) + " identified/rejected objects, " +
                std::to_string(state_.session.failedViewCount()) + " failed views, " +
                (state_.team ? "the team mission (" + std::to_string(state_.session.robots().size()) + " robots), "
                             : std::string()) +
                "and the last request";
  state_.session.reset();
  state_.team.reset();
  state_.have_last_request = false;
  state_.policy.reset();
  ++state_.resets;  // a solve in progress keeps none of its state when it returns
  res.success = true;
  ROS_INFO("object_search_planner: reset: %s", res.message.c_str());
  return true;
}

bool PlannerNode::startPose(const World& world, Pose2D& start, std::string& error) {
  if (params().start_from_tf) {
    try {
      const auto tf =
          tf_buffer_.lookupTransform(params().map_frame, params().base_frame, ros::Time(0), ros::Duration(0.5));
      start = {tf.transform.translation.x, tf.transform.translation.y, tf2::getYaw(tf.transform.rotation)};
      return true;
    } catch (const tf2::TransformException& e) {
      error = "cannot look up the robot pose " + params().map_frame + " -> " + params().base_frame + ": " + e.what();
      return false;
    }
  }
  start = have_start_param_ ? start_param_ : world.builder->grid().origin;
  return true;
}

std::string PlannerNode::validate(const PlanRequest& r) const {
  if (!std::isfinite(r.budget) || !(r.budget > 0))
    return "time_budget must be a finite number > 0 (got " + std::to_string(r.budget) + ")";
  if (!std::isfinite(r.min_reward) || r.min_reward < 0) return "min_reward must be a finite number >= 0";
  if (!std::isfinite(r.timeout) || r.timeout < 0) return "planning_timeout must be a finite number >= 0";
  if (r.timeout > kMaxTimeLimitS)
    return "planning_timeout must be at most 1e6 s (got " + std::to_string(r.timeout) + ")";
  const std::string solver = r.solver.empty() ? params().solver : r.solver;
  if (solver == "dmdp-lp")
    return "solver dmdp-lp is an offline diagnostic of the LP relaxation (its plan may break the budget); use it with "
           "object_search_solve on a dumped problem (~dump_dir), not for a robot";
  try {
    makeSolver(solver);
  } catch (const InputError& e) {
    return e.what();
  }
  if (r.home && (!std::isfinite(r.home->x) || !std::isfinite(r.home->y))) return "home must be finite";
  return "";
}

// PlanSearch::Request and PlanSearchGoal carry the same fields: both become one PlanRequest.
template <typename Request>
PlannerNode::PlanRequest PlannerNode::requestOf(const Request& g) {
  PlanRequest r{g.time_budget, g.min_reward, g.solver, g.planning_timeout, {}, {}};
  if (g.return_home) r.home = Point2{g.home.x, g.home.y};  // checked by buildSearchProblem
  r.exclude.insert(g.exclude_objects.begin(), g.exclude_objects.end());
  return r;
}

void PlannerNode::remember(const PlanRequest& r, const PlanOutcome& out) {
  if (!out.success) return;
  std::lock_guard<std::mutex> l(state_mutex_);
  if (out.resets != state_.resets) return;  // ~reset during the solve: it stays reset
  state_.last_request = r;
  state_.last_request.home = out.home;
  state_.have_last_request = true;
  state_.last_call = ros::Time::now();
}

bool PlannerNode::onPlanSearch(msgs::PlanSearch::Request& req, msgs::PlanSearch::Response& res) {
  const auto t0 = Clock::now();
  const PlanRequest r = requestOf(req);
  const std::string bad = validate(r);
  if (!bad.empty()) {
    res.success = false;
    res.message = bad;
    res.plan.status = "not solved";
    ROS_WARN("object_search_planner: plan_search: %s", bad.c_str());
    noteRefusal(bad);
    return true;
  }
  const PlanOutcome out =
      plan(r, t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutOf(r))));
  res.success = out.success;
  res.message = out.message;
  res.plan = out.plan;
  remember(r, out);
  return true;
}

void PlannerNode::onSearchGoal(const msgs::PlanSearchGoalConstPtr& goal) {
  const auto t0 = Clock::now();
  const PlanRequest r = requestOf(*goal);
  msgs::PlanSearchResult result;
  const std::string bad = validate(r);
  if (!bad.empty()) {
    result.success = false;
    result.message = bad;
    result.plan.status = "not solved";
    noteRefusal(bad);
    action_->setAborted(result, bad);
    return;
  }
  std::atomic<bool> cancel{false};
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutOf(r)));
  std::future<PlanOutcome> solving = std::async(std::launch::async, [&] { return plan(r, deadline, &cancel); });
  // Feedback twice a second; preemption polled at 20 Hz (cancel answers within 1 s).
  auto next_feedback = Clock::now();
  while (solving.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
    if (action_->isPreemptRequested() || !ros::ok()) cancel = true;
    if (Clock::now() < next_feedback) continue;
    next_feedback += std::chrono::milliseconds(500);
    msgs::PlanSearchFeedback fb;
    {
      std::lock_guard<std::mutex> l(progress_.mutex);
      fb.solver = progress_.solving ? progress_.latest.solver : "waiting for the solve in progress";
      fb.incumbent_reward = progress_.latest.reward;
      fb.bound = progress_.latest.bound ? *progress_.latest.bound : -1.0;
    }
    fb.elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    fb.gap = fb.bound > 0 ? std::max(0.0, fb.bound - fb.incumbent_reward) / fb.bound : -1.0;
    action_->publishFeedback(fb);
  }
  const PlanOutcome out = solving.get();
  remember(r, out);
  result.success = out.success;
  result.message = out.message;
  result.plan = out.plan;
  if (cancel && action_->isPreemptRequested())
    action_->setPreempted(result, out.message);
  else if (out.success)
    action_->setSucceeded(result, out.message);
  else
    action_->setAborted(result, out.message);
}

void PlannerNode::replanLoop() {
  for (;;) {
    std::unique_lock<std::mutex> l(replan_mutex_);
    replan_cv_.wait(l, [&] { return replan_pending_ || team_replan_pending_ || stopping_; });
    if (stopping_) return;
    if (team_replan_pending_) {
      team_replan_pending_ = false;
      l.unlock();
      std::optional<TeamRequest> team;
      {
        std::lock_guard<std::mutex> sl(state_mutex_);
        team = state_.team;
      }
      if (!team) continue;  // ~reset since
      const double timeout = team->timeout > 0 ? team->timeout : params().planning_timeout;
      const auto deadline =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
      replan_cancel_ = false;
      const TeamAnswer a = planTeamNow(*team, deadline, &replan_cancel_, true);
      if (!a.success) ROS_WARN("object_search_planner: team replan: %s", a.message.c_str());
      continue;
    }
    replan_pending_ = false;
    l.unlock();
    PlanRequest r;
    {
      std::lock_guard<std::mutex> sl(state_mutex_);
      if (!state_.have_last_request) {
        ROS_INFO(
            "object_search_planner: observation: no replan, no plan_search call since the start or the last ~reset");
        continue;
      }
      r = state_.last_request;
      r.budget = state_.last_request.budget - (ros::Time::now() - state_.last_call).toSec();
    }
    if (!(r.budget > 0)) {
      ROS_INFO("object_search_planner: budget spent; no replan");
      continue;
    }
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutOf(r)));
    replan_cancel_ = false;
    const PlanOutcome out = plan(r, deadline, &replan_cancel_, true);
    if (!out.success) ROS_WARN("object_search_planner: replan failed: %s", out.message.c_str());
  }
}

// One call: wait for the solver, snapshot the state, build the problem, solve, publish. A step
// that cannot go on throws Refusal with the answer's message.
PlannerNode::PlanOutcome PlannerNode::plan(const PlanRequest& req, Clock::time_point deadline,
                                           const std::atomic<bool>* cancel, bool background_replan) {
  PlanOutcome out;
  out.plan.status = "not solved";  // a refusal: no solver said anything about feasibility
  if (isAdaptive(req.solver.empty() ? params().solver : req.solver) && req.min_reward <= 0)
    if (std::optional<PlanOutcome> served = answerFromPolicy(req, deadline)) return *served;
  try {
    const std::unique_lock<std::timed_mutex> serial = waitForSolver(deadline, cancel, background_replan);
    struct Release {  // solving_until_ and replan_solving_ describe the holder of solve_mutex_
      PlannerNode& node;
      ~Release() { node.solving_until_ = 0, node.replan_solving_ = false; }
    } release{*this};
    solving_until_ = deadline.time_since_epoch().count();
    replan_solving_ = background_replan;
    const auto t_call = Clock::now();
    const ProgressScope in_progress(progress_);
    Snapshot snap = snapshotState(req);
    out.resets = snap.resets;
    BuiltProblem built = buildProblem(req, snap, deadline);
    out.home = built.home;
    const double build_s = std::chrono::duration<double>(Clock::now() - t_call).count();
    const std::string solver_name = req.solver.empty() ? params().solver : req.solver;
    if (params().online_policy == "replan-multi" && !isAdaptive(solver_name) && req.min_reward <= 0) {
      serveMultiLook(req, snap, built, deadline, background_replan, out);
    } else {
      Solved solved = solve(req, built.problem, snap.notes, deadline, cancel);
      if (background_replan && replan_cancel_)
        throw Refusal("replan superseded by a plan_search call; nothing published");
      publishOutcome(snap, built, solved, t_call, build_s, out);
    }
  } catch (const Refusal& r) {
    out.success = false;
    out.message = r.what();
    ROS_WARN("object_search_planner: plan_search: %s", r.what());
    noteRefusal(out.message, false);
  }
  std::lock_guard<std::mutex> l(state_mutex_);
  ++state_.health.calls;
  return out;
}

void PlannerNode::noteRefusal(const std::string& message, bool count_call) {
  PlannerHealth::Solve refused;
  refused.at_s = wallSeconds();
  refused.status = "refused";
  refused.message = message;
  std::lock_guard<std::mutex> l(state_mutex_);
  ++state_.health.refused_calls;
  if (count_call) ++state_.health.calls;  // a request refused before plan() counts here
  state_.health.last_solve = refused;
}

std::shared_ptr<PlannerNode::World> PlannerNode::makeWorld(const OccupancyGrid& grid, const PlannerParams& p) {
  // Refused before the OcTree and the masks are built when they would not fit max_memory_mb.
  requireMapFitsMemory(grid, p.build, static_cast<std::size_t>(p.max_memory_mb), "map");
  auto w = std::make_shared<World>();
  w->octomap =
      std::make_shared<OctomapWorld>(OctomapWorld::fromGrid(grid, p.build.obstacle_height, p.build.octomap_resolution));
  w->builder = std::make_shared<ProblemBuilder>(grid, w->octomap, p.build);
  return w;
}

void PlannerNode::applyParams(const PlannerParams& next) {
  bool build_changed = false;
  {
    std::lock_guard<std::mutex> l(params_mutex_);
    for (const ParamSpec& spec : plannerParamTable())
      if (std::string(spec.field).rfind("build.", 0) == 0 && paramValue(params_, spec) != paramValue(next, spec))
        build_changed = true;
    params_ = next;
  }
  std::shared_ptr<const World> current;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    current = state_.world;
    state_.session.setOptions(SessionOptions{next.robot_timeout});
  }
  if (!build_changed || !current) return;
  // The cached viewpoints and grid distances were measured with the old parameters.
  try {
    const std::shared_ptr<World> w = makeWorld(current->builder->grid(), next);
    std::lock_guard<std::mutex> l(state_mutex_);
    w->version = ++state_.map_versions;
    state_.world = w;
    ROS_INFO("object_search_planner: problem-building parameters changed: the map's world was rebuilt");
  } catch (const std::exception& e) {
    ROS_WARN("object_search_planner: rebuilding the world with the new parameters failed: %s (the old one is kept)",
             e.what());
  }
}

PlannerNode::ProgressScope::ProgressScope(Progress& progress) : progress_(progress) {
  std::lock_guard<std::mutex> l(progress_.mutex);
  progress_.latest = SolveProgress{"building the problem", 0.0, 0.0, std::nullopt};
  progress_.solving = true;
}

PlannerNode::ProgressScope::~ProgressScope() {
  std::lock_guard<std::mutex> l(progress_.mutex);
  progress_.solving = false;
}

// Solves are serialised; waiting for the one in progress counts against this call's deadline.
// A call that could only start with less than kMinSolveS left answers at once (it would hold a
// spinner thread while calls behind it queue unseen); a background replan gives way to a call.
constexpr double kMinSolveS = 0.5;
std::unique_lock<std::timed_mutex> PlannerNode::waitForSolver(Clock::time_point deadline,
                                                              const std::atomic<bool>* cancel, bool background_replan) {
  std::unique_lock<std::timed_mutex> serial(solve_mutex_, std::defer_lock);
  const auto min_solve = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kMinSolveS));
  while (!serial.try_lock_until(std::min(deadline, Clock::now() + std::chrono::milliseconds(50)))) {
    if (Clock::now() >= deadline)
      throw Refusal("another solve was still running when this call's planning_timeout ran out");
    if (cancel && cancel->load()) throw Refusal("cancelled while waiting for another solve");
    if (!background_replan && replan_solving_) {
      replan_cancel_ = true;
      continue;
    }
    const Clock::rep until = solving_until_;
    if (until != 0 && Clock::time_point(Clock::duration(until)) + min_solve > deadline)
      throw Refusal(
          "another solve may run until " +
          std::to_string(
              std::chrono::duration<double>(Clock::time_point(Clock::duration(until)) - Clock::now()).count()) +
          " s from now, and this call's planning_timeout ends before it could solve: answered at once");
  }
  return serial;
}

// A copy of what the callbacks share (under state_mutex_ for as short as possible), the open
// candidates and the start pose; no map or no candidate refuses the call.
PlannerNode::Snapshot PlannerNode::snapshotState(const PlanRequest& req) {
  Snapshot snap;
  std::vector<Candidate> candidates;
  std::vector<std::string> dropped;
  std::string dropped_reason, map_error;
  std::set<std::string> finished;
  unsigned resets = 0;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    snap.world = state_.world;
    map_error = state_.map_error;
    candidates = state_.candidates;
    dropped = state_.dropped_candidates;
    dropped_reason = state_.dropped_reason;
    finished = state_.session.finished();
    snap.session = std::make_shared<const PlanningSession>(state_.session);
    resets = state_.resets;
  }
  if (!map_error.empty()) snap.notes += " [" + map_error + "]";
  if (!snap.world) throw Refusal("no map received yet on " + map_sub_.getTopic() + snap.notes);
  if (!dropped.empty())
    snap.notes += " [" + std::to_string(dropped.size()) + " candidate(s) dropped: " + dropped_reason + "]";
  snap.resets = resets;
  if (candidates.empty())
    throw Refusal((dropped.empty() ? "no candidates received yet on " + cand_sub_.getTopic()
                                   : "every candidate on " + cand_sub_.getTopic() + " was dropped") +
                  snap.notes);
  for (const auto& c : candidates)
    if (!finished.count(c.id) && !req.exclude.count(c.id)) snap.open.push_back(c);
  std::string error;
  if (!startPose(*snap.world, snap.start, error)) throw Refusal(error + snap.notes);
  return snap;
}

// Share of a call's time left that building the problem may use (the solver gets the rest).
constexpr double kBuildShare = 0.5;

// The problem of the open candidates on the snapshot's world, less the viewpoints whose
// observation failed; skipped candidates and build warnings go into snap.notes.
PlannerNode::BuiltProblem PlannerNode::buildProblem(const PlanRequest& req, Snapshot& snap,
                                                    Clock::time_point deadline) {
  BuiltProblem b;
  // Replans keep the first call's destination, so the robot still ends the mission at home.
  b.home = req.home ? *req.home : Point2{snap.start.x, snap.start.y};
  try {
    // Half of what is left for building at the most (sampling and grid searches stop there,
    // keeping every object's best viewpoints first); the solver gets the rest.
    const double seconds_left = std::chrono::duration<double>(deadline - Clock::now()).count();
    const auto build_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(kBuildShare * seconds_left));
    b.problem = snap.world->builder->build(snap.start, snap.open, b.home, b.report, nullptr, build_deadline);
  } catch (const std::exception& e) {
    throw Refusal(std::string("cannot build the problem: ") + e.what() + snap.notes);
  }
  // Viewpoints whose observation failed are used up.
  if (snap.session && snap.session->failedViewCount() > 0)
    b.problem = withoutViewpoints(
        b.problem, [&](int obj, const Viewpoint& v) { return snap.session->viewFailed(b.problem.objects[obj].id, v); });
  // The adaptive solvers' state space grows ~2^viewpoints: each object keeps its most probable.
  if (isAdaptive(req.solver.empty() ? params().solver : req.solver)) {
    const std::size_t keep = static_cast<std::size_t>(params().adaptive_viewpoints_per_object);
    std::set<const Viewpoint*> kept;
    for (const SearchObject& o : b.problem.objects) {
      std::vector<const Viewpoint*> best;
      for (const Viewpoint& v : o.viewpoints) best.push_back(&v);
      std::stable_sort(best.begin(), best.end(),
                       [](const Viewpoint* a, const Viewpoint* c) { return a->p_success > c->p_success; });
      best.resize(std::min(best.size(), keep));
      kept.insert(best.begin(), best.end());
    }
    const std::size_t before = b.problem.numViewpoints();
    b.problem = withoutViewpoints(b.problem, [&](int, const Viewpoint& v) { return !kept.count(&v); });
    if (b.problem.numViewpoints() < before)
      snap.notes += " [adaptive: the " + std::to_string(keep) + " most probable viewpoints per object, " +
                    std::to_string(b.problem.numViewpoints()) + " of " + std::to_string(before) + "]";
  }
  std::string skipped;  // the first few with their reasons, then a count
  for (std::size_t i = 0; i < b.report.skipped.size() && i < kIdsShown; ++i)
    skipped += (skipped.empty() ? "" : "; ") + b.report.skipped[i].first + ": " + b.report.skipped[i].second;
  if (b.report.skipped.size() > kIdsShown)
    skipped += "; and " + std::to_string(b.report.skipped.size() - kIdsShown) + " more (" +
               std::to_string(b.report.skipped.size()) + " skipped)";
  if (!skipped.empty()) ROS_WARN_THROTTLE(5, "candidates skipped: %s", skipped.c_str());
  if (!skipped.empty()) snap.notes += " (skipped: " + skipped + ")";
  for (const auto& w : b.report.warnings) snap.notes += " [" + w + "]";
  if (b.problem.numObjects() == 0) {
    throw Refusal((snap.open.empty() ? std::string("every candidate is already identified or rejected")
                                     : "no candidate has a valid viewpoint") +
                  snap.notes);
  }
  b.problem.name = "plan_search";
  b.problem.budget = req.budget;
  return b;
}

// The request's solver (or ~solver) on the problem, with what is left of the deadline; its
// progress goes to progress_ for the action's feedback and the throttled log.
PlannerNode::Solved PlannerNode::solve(const PlanRequest& req, const SearchProblem& problem, const std::string& notes,
                                       Clock::time_point deadline, const std::atomic<bool>* cancel) {
  Solved s;
  const std::string solver_name = req.solver.empty() ? params().solver : req.solver;
  std::unique_ptr<Solver> solver = makeSolver(solver_name);  // validated before
  SolveOptions& so = s.options;
  so.budget = req.budget;
  so.min_reward = req.min_reward;
  so.cancel = cancel;
  so.inject_cbc_fault = params().inject_cbc_fault;
  so.max_memory_mb = static_cast<std::size_t>(params().max_memory_mb);
  if (params().max_looks > 0) so.max_looks = params().max_looks;
  // What is left of the deadline, less a reserve for publishing the plan and its path.
  constexpr double kPublishReserve = 0.3;
  const auto time_left = [&] {
    return std::max(0.05, std::chrono::duration<double>(deadline - Clock::now()).count() - kPublishReserve);
  };
  so.time_limit_s = time_left();
  const auto t_solve = Clock::now();
  so.on_progress = [this, t_solve](const SolveProgress& p) {
    std::lock_guard<std::mutex> l(progress_.mutex);
    const std::optional<double> known = progress_.latest.bound;  // a bound stays until a better one
    const double best = progress_.latest.reward;
    progress_.latest = p;
    progress_.latest.reward = std::max(best, p.reward);
    if (known) progress_.latest.bound = p.bound ? std::min(*p.bound, *known) : *known;
    ROS_INFO_THROTTLE(1.0, "object_search_planner: solving: %s, %.1f s, reward %.3f%s", p.solver.c_str(), p.elapsed_s,
                      p.reward, p.bound ? (", bound " + std::to_string(*p.bound)).c_str() : "");
  };
  {
    std::lock_guard<std::mutex> l(progress_.mutex);
    progress_.latest.solver = solver_name;
    if (so.min_reward <= 0)
      progress_.latest.bound = knapsackRewardBound(problem, so.budget);  // until a solver says better
  }
  try {
    try {
      s.result = solver->solve(problem, so);
    } catch (const ProblemTooLarge& e) {
      // A robot gets a plan: the adaptive solvers' exact state spaces end at a few dozen
      // viewpoints, so a larger scene is planned one look per object (and replanned after
      // every result) by auto, in the time left.
      if (!isAdaptive(solver_name)) throw;
      so.time_limit_s = time_left();
      s.result = makeSolver("auto")->solve(problem, so);
      s.result.message = std::string(solver_name) + " refused the problem (" + e.what() +
                         "); auto's one-look plan instead" + (s.result.message.empty() ? "" : ": " + s.result.message);
      if (s.result.status == SolveStatus::Optimal) s.result.status = SolveStatus::Feasible;  // not the adaptive optimum
    }
  } catch (const std::exception& e) {
    throw Refusal(std::string("solver ") + solver_name + ": " + e.what() + notes);
  }
  // Solvers stopped by the cancel flag say "time limit reached": the caller asked.
  if (cancel && cancel->load() && s.result.status != SolveStatus::Optimal)
    s.result.message = "cancelled: the best plan found before the cancel";
  return s;
}

// The answer: the plan message, then (when there is a plan) ~plan, its path and markers, the
// dump and one log line. A what-if query without a plan leaves ~plan as it was.
// ~online_policy replan-multi: the multi-look route from here (session/online_plan.h). The robot
// takes its first look; the next result replans, so the node runs the replan-multi policy.
void PlannerNode::serveMultiLook(const PlanRequest& req, const Snapshot& snap, const BuiltProblem& built,
                                 Clock::time_point deadline, bool background_replan, PlanOutcome& out) {
  const SearchProblem& problem = built.problem;
  OnlinePolicyOptions o;
  o.budget = req.budget;
  o.solver = req.solver.empty() ? params().solver : req.solver;
  constexpr double kPublishReserve = 0.3;
  o.time_limit_s = std::max(0.05, std::chrono::duration<double>(deadline - Clock::now()).count() - kPublishReserve);
  o.max_memory_mb = static_cast<std::size_t>(params().max_memory_mb);
  if (params().max_looks > 0) o.max_looks = params().max_looks;
  OnlineRoute route;
  try {
    route = multiLookRoute(problem, o);
  } catch (const std::exception& e) {
    throw Refusal(std::string("replan-multi: ") + e.what() + snap.notes);
  }
  if (background_replan && replan_cancel_) throw Refusal("replan superseded by a plan_search call; nothing published");
  msgs::ViewpointPlan m;
  m.header.frame_id = params().map_frame;
  m.header.stamp = ros::Time::now();
  Plan steps;
  std::set<int> objects;
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    const int obj = problem.objectOf(route.nodes[k]), vp = problem.viewpointIndexOf(route.nodes[k]);
    m.viewpoints.push_back(toViewpointMsg(problem, obj, vp, route.arrival[k]));
    steps.steps.push_back({obj, vp});
    objects.insert(obj);
  }
  m.time_budget = req.budget;
  m.mission_time = route.mission_time;
  m.expected_reward = route.value;
  m.objects = static_cast<std::uint32_t>(objects.size());
  m.solver = "replan-multi/" + o.solver;
  m.status = toString(SolveStatus::Feasible);  // a multi-look route is not proven optimal
  out.success = true;
  out.plan = m;
  char head[200];
  std::snprintf(head, sizeof head,
                "replan-multi: %zu looks at %zu objects, expected reward %.3f (a miss may be followed by another "
                "look; not proven optimal)",
                route.nodes.size(), objects.size(), route.value);
  out.message = head + snap.notes;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    state_.last_plan = m.viewpoints;
    state_.policy.reset();
  }
  publish(*snap.world, problem, steps, problem.start, m, out.home);
  ROS_INFO("object_search_planner: %s, %.1f / %.1f s", head, route.mission_time, req.budget);
}

void PlannerNode::publishOutcome(const Snapshot& snap, const BuiltProblem& built, Solved& solved,
                                 Clock::time_point t_call, double build_s, PlanOutcome& out) {
  const SearchProblem& problem = built.problem;
  const SolveOptions& so = solved.options;
  SolveResult& result = solved.result;
  const ros::Time stamp = ros::Time::now();
  out.plan = toPlanMsg(problem, so, result);
  out.plan.header.frame_id = params().map_frame;
  out.plan.header.stamp = stamp;
  out.success = result.status != SolveStatus::Infeasible;
  // An empty plan that is not proven optimal says only that a limit came first: not a plan.
  const bool emptied_by_a_limit = result.plan.steps.empty() && result.status != SolveStatus::Optimal;
  if (emptied_by_a_limit) out.success = false;
  if (built.report.cut_by_deadline && result.status == SolveStatus::Optimal) {
    // Optimal for what was measured in time, not for every candidate: say so.
    result.status = SolveStatus::Feasible;
    result.message =
        "optimal for the candidates and viewpoints measured before the deadline, not proven optimal for all";
    out.plan.status = toString(result.status);
  }
  out.message = (result.status == SolveStatus::Optimal ? std::string("optimal") : result.message) + snap.notes;
  {
    PlannerHealth::Solve record;
    record.at_s = wallSeconds();
    record.solver = result.solver;
    record.status = toString(result.status);
    record.message = result.message;
    record.reward = result.reward;
    record.bound = result.bound;
    record.solve_s = result.solve_time_s;
    record.call_s = std::chrono::duration<double>(Clock::now() - t_call).count();
    std::lock_guard<std::mutex> l(state_mutex_);
    if (mentionsSolverFault(result.message)) ++state_.health.solver_faults;
    state_.health.last_solve = record;
  }
  if (!out.success) {
    // A what-if query without a plan (infeasible min_reward), or a limit that left none, leaves
    // ~plan and the plan the identifier follows as they were.
    out.message = "no plan: " + out.message + "; ~plan unchanged";
    ROS_WARN("object_search_planner: plan_search: %s", out.message.c_str());
    return;
  }
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    state_.last_plan = out.plan.viewpoints;
  }
  publish(*snap.world, problem, result.plan, problem.start, out.plan, out.home);
  {
    // Serve an exact policy; a fallback (not proven) is a one-look plan: replanning does better.
    // A ~reset during the solve keeps the node reset: no policy from before it.
    std::lock_guard<std::mutex> l(state_mutex_);
    state_.policy.reset();
    if (snap.resets == state_.resets && result.policy && !result.policy->empty() &&
        result.status == SolveStatus::Optimal && so.min_reward <= 0) {
      ServedPolicy sp;
      sp.follower =
          std::make_shared<PolicyFollower>(std::make_shared<const SearchProblem>(problem), result.policy, so.budget);
      sp.world = snap.world;
      sp.origin = stamp;
      sp.solver = result.solver;
      sp.home = out.home;
      state_.policy = std::move(sp);
    }
  }
  if (!params().dump_dir.empty()) dump(problem, so, result);
  std::string proof = "proven optimal";
  if (result.status != SolveStatus::Optimal) {
    proof = "not proven optimal: " + result.message;
    if (result.bound)
      proof += " (reward " + std::to_string(result.reward) + ", bound " + std::to_string(*result.bound) + ")";
  }
  const double call_s = std::chrono::duration<double>(Clock::now() - t_call).count();
  ROS_INFO(
      "object_search_planner: plan: %zu of %zu objects, %.1f / %.1f s, %s, built in %.3f s (%zu of %zu candidates "
      "cached, %zu grid searches), solved in %.3f s, answered in %.3f s, %s",
      result.plan.steps.size(), problem.numObjects(), result.mission_time, so.budget, result.solver.c_str(), build_s,
      built.report.candidates_cached, snap.open.size(), built.report.cells_searched, result.solve_time_s, call_s,
      proof.c_str());
}

void PlannerNode::publish(const World& world, const SearchProblem& p, const Plan& steps, const Pose2D& from,
                          const msgs::ViewpointPlan& plan, const Point2& home) {
  plan_pub_.publish(plan);
  // The path through the grid, from -> viewpoints -> home.
  std::vector<Point2> stops{{from.x, from.y}};
  for (const auto& s : steps.steps) {
    const Pose2D& v = p.objects[s.object].viewpoints[s.viewpoint].pose;
    stops.push_back({v.x, v.y});
  }
  if (stops.size() > 1) stops.push_back(home);
  path_pub_.publish(gridPathMsg(world.builder->planner(), stops, plan.header));
  // Markers: every viewpoint coloured per object, chosen ones larger with their order.
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  int id = 0;
  std::map<std::pair<int, int>, int> order;
  for (std::size_t k = 0; k < steps.steps.size(); ++k)
    order[{steps.steps[k].object, steps.steps[k].viewpoint}] = static_cast<int>(k) + 1;
  for (std::size_t i = 0; i < p.numObjects(); ++i)
    for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v) {
      const auto it = order.find({static_cast<int>(i), static_cast<int>(v)});
      const bool chosen = it != order.end();
      visualization_msgs::Marker m;
      m.header = plan.header;
      m.ns = chosen ? "chosen_viewpoints" : "viewpoints";
      m.id = id++;
      m.type = visualization_msgs::Marker::ARROW;
      m.pose = toPoseMsg(p.objects[i].viewpoints[v].pose, 0.05);
      m.scale.x = chosen ? 0.5 : 0.25;
      m.scale.y = m.scale.z = chosen ? 0.1 : 0.05;
      m.color = colour(static_cast<int>(i), chosen ? 1.0f : 0.5f);
      markers.markers.push_back(m);
      if (chosen) {
        visualization_msgs::Marker t = m;
        t.ns = "order";
        t.id = id++;
        t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
        t.text = std::to_string(it->second) + ": " + p.objects[i].id;
        t.pose.position.z = 0.6;
        t.scale.x = t.scale.y = 0;
        t.scale.z = 0.3;
        markers.markers.push_back(t);
      }
    }
  marker_pub_.publish(markers);
}

// How long a call waits for the result of the observation the policy is waiting for: the
// identifier's ObservationResult may trail the executor's call by a few messages.
constexpr double kPolicyResultWait = 1.0;

// The policy knows only the candidates it was solved on: a new one needs a new policy. Under
// state_mutex_; "" = none.
std::string PlannerNode::newCandidateFor(const ServedPolicy& sp, const std::set<std::string>& exclude) const {
  std::set<std::string> known;
  for (const SearchObject& o : sp.follower->problem().objects) known.insert(o.id);
  for (const Candidate& c : state_.candidates)
    if (!known.count(c.id) && !state_.session.finished().count(c.id) && !exclude.count(c.id))
      return "a new candidate '" + c.id + "'";
  return "";
}

std::optional<PlannerNode::PlanOutcome> PlannerNode::answerFromPolicy(const PlanRequest& req,
                                                                      Clock::time_point deadline) {
  std::unique_lock<std::mutex> l(state_mutex_);
  if (!state_.policy) return std::nullopt;
  const auto wait_end = std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                              std::chrono::duration<double>(kPolicyResultWait)));
  policy_cv_.wait_until(l, wait_end, [&] { return !state_.policy || state_.policy->advanced; });
  if (!state_.policy) return std::nullopt;
  ServedPolicy& sp = *state_.policy;
  std::string why;
  if (!sp.advanced) {
    why = "no result for '" + sp.follower->expectedObject() + "' since the last plan";
  } else if (sp.world != state_.world) {
    why = "a new map arrived";
  } else if (!fitsBudget(sp.last.planned_return - sp.last.planned_now, req.budget)) {
    why = "its longest branch needs " + std::to_string(sp.last.planned_return - sp.last.planned_now) +
          " s, the call gives " + std::to_string(req.budget) + " s";
  } else {
    for (const PlanStep& s : sp.last.remaining.steps) {
      const std::string& id = sp.follower->problem().objects[s.object].id;
      if (req.exclude.count(id) || state_.session.finished().count(id)) why = "'" + id + "' is finished";
    }
    if (why.empty()) why = newCandidateFor(sp, req.exclude);
  }
  if (!why.empty()) {
    ROS_INFO("object_search_planner: adaptive policy dropped (%s): solving again", why.c_str());
    state_.policy.reset();
    return std::nullopt;
  }
  sp.advanced = false;
  const ServedPolicy served = sp;
  l.unlock();
  PlanOutcome out;
  out.plan = policyPlanMsg(served, req.budget);
  out.plan.header.frame_id = params().map_frame;
  out.plan.header.stamp = ros::Time::now();
  out.home = req.home ? *req.home : served.home;
  out.success = true;
  out.message = "optimal: from the adaptive policy, no re-solve (" + served.last.reason + ")";
  // ~plan, its path and markers went out when the observation advanced the policy.
  ROS_INFO("object_search_planner: plan: %zu objects from the adaptive policy, %.1f / %.1f s (longest branch %.1f s)",
           out.plan.viewpoints.size(), out.plan.mission_time, req.budget,
           served.last.planned_return - served.last.planned_now);
  return out;
}

msgs::ViewpointPlan PlannerNode::policyPlanMsg(const ServedPolicy& served, double budget_left) {
  const SearchProblem& p = served.follower->problem();
  const Policy& pol = served.follower->policy();
  const double now = served.last.planned_now;
  msgs::ViewpointPlan msg;
  int here = p.node(pol.nodes[served.observed].object, pol.nodes[served.observed].viewpoint);
  double end = now;
  for (int i = served.next; i >= 0; i = pol.nodes[i].on_success) {
    const PolicyNode& n = pol.nodes[i];
    const Viewpoint& v = p.objects[n.object].viewpoints[n.viewpoint];
    msg.viewpoints.push_back(toViewpointMsg(p, n.object, n.viewpoint, n.arrival - now));
    msg.expected_reward += p.objects[n.object].reward * v.p_success;
    here = p.node(n.object, n.viewpoint);
    end = n.arrival + v.observe_time;
  }
  msg.mission_time = msg.viewpoints.empty() ? 0.0 : end + p.travel(here, 0) - now;
  msg.time_budget = budget_left;
  msg.objects = static_cast<std::uint32_t>(msg.viewpoints.size());
  msg.solver = served.solver;
  msg.status = "optimal";
  return msg;
}

void PlannerNode::dump(const SearchProblem& p, const SolveOptions& so, const SolveResult& r) {
  try {
    std::filesystem::create_directories(params().dump_dir);
    const auto stamp = std::to_string(
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
    writeProblemYamlFile(p, params().dump_dir + "/problem_" + stamp + ".yaml");
    std::ofstream(params().dump_dir + "/plan_" + stamp + ".json") << planToJson(p, so, r).dump(2) << "\n";
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE(10, "dump_dir: %s", e.what());
  }
}

}  // namespace osp
