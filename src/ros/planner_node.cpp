#include "object_search_planner/ros/planner_node.h"

#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/bounds.h"
#include "object_search_planner/io/plan_json.h"
#include "object_search_planner/io/problem_yaml.h"
#include "object_search_planner/ros/conversions.h"

namespace osp {

namespace {

std_msgs::ColorRGBA colour(int i, float alpha = 1.0f) {
  static const float palette[][3] = {{0.86f, 0.16f, 0.16f}, {0.16f, 0.63f, 0.16f}, {0.12f, 0.47f, 0.86f}, {0.78f, 0.16f, 0.78f},
                                     {0.86f, 0.78f, 0.12f}, {0.63f, 0.24f, 0.47f}, {1.0f, 0.55f, 0.0f}, {0.0f, 0.63f, 0.63f},
                                     {0.55f, 0.35f, 0.2f}, {0.47f, 0.47f, 1.0f}};
  std_msgs::ColorRGBA c;
  c.r = palette[i % 10][0];
  c.g = palette[i % 10][1];
  c.b = palette[i % 10][2];
  c.a = alpha;
  return c;
}

template <typename T>
T param(ros::NodeHandle& nh, const std::string& name, T fallback) {
  T v;
  nh.param(name, v, fallback);
  return v;
}

}  // namespace

PlannerNode::PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  map_frame_ = param<std::string>(pnh_, "map_frame", "map");
  base_frame_ = param<std::string>(pnh_, "base_frame", "base_link");
  start_from_tf_ = param(pnh_, "start_from_tf", true);
  solver_ = param<std::string>(pnh_, "solver", "auto");
  planning_timeout_ = param(pnh_, "planning_timeout", 10.0);
  replan_on_result_ = param(pnh_, "replan_on_result", true);
  dump_dir_ = param<std::string>(pnh_, "dump_dir", "");
  candidate_tf_timeout_ = param(pnh_, "candidate_tf_timeout", candidate_tf_timeout_);
  inject_cbc_fault_ = param<std::string>(pnh_, "inject_cbc_fault", "");
  std::vector<double> start;
  if (pnh_.getParam("start", start)) {
    if (start.size() < 2) ROS_WARN("~start: expected [x, y] or [x, y, yaw]; ignored");
    else start_param_ = {start[0], start[1], start.size() > 2 ? start[2] : 0.0}, have_start_param_ = true;
  }
  ProblemBuildOptions& b = build_;
  b.speed = param(pnh_, "speed", b.speed);
  b.angular_speed = param(pnh_, "angular_speed", b.angular_speed);
  b.traversability.robot_radius = param(pnh_, "robot_radius", b.traversability.robot_radius);
  b.traversability.allow_unknown = param(pnh_, "allow_unknown", b.traversability.allow_unknown);
  b.paths.planning_resolution = param(pnh_, "planning_resolution", b.paths.planning_resolution);
  b.paths.max_planning_cells = static_cast<std::size_t>(param(pnh_, "max_planning_cells", static_cast<int>(b.paths.max_planning_cells)));
  b.obstacle_height = param(pnh_, "obstacle_height", b.obstacle_height);
  b.octomap_resolution = param(pnh_, "octomap_resolution", b.octomap_resolution);
  ViewpointParams& v = b.viewpoints;
  v.min_range = param(pnh_, "min_range", v.min_range);
  v.max_range = param(pnh_, "max_range", v.max_range);
  v.range_step = param(pnh_, "range_step", v.range_step);
  v.angle_step_deg = param(pnh_, "angle_step", v.angle_step_deg);
  v.sensor_height = param(pnh_, "sensor_height", v.sensor_height);
  v.object_radius = param(pnh_, "object_radius", v.object_radius);
  v.ignore_unknown = param(pnh_, "ignore_unknown", v.ignore_unknown);
  v.optimal_range = param(pnh_, "optimal_range", v.optimal_range);
  v.range_sigma = param(pnh_, "range_sigma", v.range_sigma);
  v.max_elevation_deg = param(pnh_, "max_elevation", v.max_elevation_deg);
  v.p_max = param(pnh_, "p_max", v.p_max);
  v.min_p_success = param(pnh_, "min_p_success", v.min_p_success);
  v.use_detection_score = param(pnh_, "use_detection_score", v.use_detection_score);
  v.observe_time = param(pnh_, "observe_time", v.observe_time);
  v.max_viewpoints_per_object = param(pnh_, "max_viewpoints_per_object", v.max_viewpoints_per_object);
  v.max_viewpoints_total = param(pnh_, "max_viewpoints_total", v.max_viewpoints_total);
  v.min_separation_deg = param(pnh_, "min_separation", v.min_separation_deg);
  v.skip_candidates_in_obstacles = param(pnh_, "skip_candidates_in_obstacles", v.skip_candidates_in_obstacles);
  try {
    validateBuildOptions(b);
    makeSolver(solver_);
    if (!std::isfinite(planning_timeout_) || !(planning_timeout_ > 0)) throw InputError("planning_timeout: must be a finite number > 0");
    if (!std::isfinite(candidate_tf_timeout_) || candidate_tf_timeout_ < 0)
      throw InputError("candidate_tf_timeout: must be a finite number >= 0");
    SolveOptions fault;
    fault.inject_cbc_fault = inject_cbc_fault_;
    validateOptions(fault);
  } catch (const InputError& e) {
    ROS_FATAL("object_search_planner: bad parameter: %s", e.what());
    throw;
  }
  if (!inject_cbc_fault_.empty()) ROS_WARN("object_search_planner: ~inject_cbc_fault=%s: every CBC solve will fail (tests only)", inject_cbc_fault_.c_str());

  plan_pub_ = pnh_.advertise<msgs::ViewpointPlan>("plan", 1, true);
  path_pub_ = pnh_.advertise<nav_msgs::Path>("plan_path", 1, true);
  marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  map_sub_ = nh_.subscribe("map", 1, &PlannerNode::onMap, this);
  cand_sub_ = nh_.subscribe("candidates", 10, &PlannerNode::onCandidates, this);
  obs_sub_ = nh_.subscribe("observation_results", 10, &PlannerNode::onObservation, this);
  cloud_sub_ = nh_.subscribe("cloud", 1, &PlannerNode::onCloud, this);
  plan_srv_ = pnh_.advertiseService("plan_search", &PlannerNode::onPlanSearch, this);
  reset_srv_ = pnh_.advertiseService("reset", &PlannerNode::onReset, this);
  action_ = std::make_unique<actionlib::SimpleActionServer<msgs::PlanSearchAction>>(
      pnh_, "search", [this](const msgs::PlanSearchGoalConstPtr& g) { onSearchGoal(g); }, false);
  action_->start();
  replan_thread_ = std::thread(&PlannerNode::replanLoop, this);
  ROS_INFO("object_search_planner: ready (solver %s, map frame %s, base frame %s)", solver_.c_str(), map_frame_.c_str(),
           base_frame_.c_str());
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
    auto w = std::make_shared<World>();
    const OccupancyGrid grid = fromGridMsg(*msg);
    if (!msg->header.frame_id.empty() && msg->header.frame_id != map_frame_)
      ROS_WARN_THROTTLE(10, "map: frame '%s' differs from map_frame '%s'", msg->header.frame_id.c_str(), map_frame_.c_str());
    w->octomap = std::make_shared<OctomapWorld>(OctomapWorld::fromGrid(grid, build_.obstacle_height, build_.octomap_resolution));
    w->builder = std::make_shared<ProblemBuilder>(grid, w->octomap, build_);
    std::lock_guard<std::mutex> l(state_mutex_);
    w->version = ++state_.map_versions;
    state_.world = w;  // a solve in progress keeps its own snapshot
    state_.map_error.clear();
    ROS_INFO("object_search_planner: map %dx%d at %.3f m received (planning grid %.3f m)", grid.width, grid.height,
             grid.resolution, w->builder->planner().planningResolution());
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> l(state_mutex_);
    state_.map_error = std::string("the last map on ") + map_sub_.getTopic() + " was rejected: " + e.what() +
                       (state_.world ? " (planning on the previous map)" : "");
    ROS_WARN_THROTTLE(5, "map: dropped: %s", e.what());
  }
}

void PlannerNode::onCandidates(const msgs::CandidateObjectArray::ConstPtr& msg) {
  std::vector<Candidate> out;
  std::vector<std::string> dropped;
  std::string reason;
  const std::string frame = msg->header.frame_id.empty() ? map_frame_ : msg->header.frame_id;
  // One lookup per message, with a short wait: the callback must not stall the spinner threads.
  std::optional<geometry_msgs::TransformStamped> tf;
  if (frame != map_frame_) {
    try {
      tf = tf_buffer_.lookupTransform(map_frame_, frame, msg->header.stamp, ros::Duration(candidate_tf_timeout_));
    } catch (const tf2::TransformException& e) {
      reason = "no transform " + frame + " -> " + map_frame_ + ": " + e.what();
    }
  }
  for (const auto& c : msg->candidates) {
    const std::string id = c.id.empty() ? c.label + "_" + std::to_string(out.size() + dropped.size()) : c.id;
    if (frame != map_frame_ && !tf) {
      dropped.push_back(id);
      continue;
    }
    geometry_msgs::Point mapped = c.position;
    if (tf) tf2::doTransform(c.position, mapped, *tf);
    Candidate k = fromCandidateMsg(c);
    k.id = id;
    k.x = mapped.x;
    k.y = mapped.y;
    k.z = mapped.z;
    out.push_back(k);
  }
  if (!dropped.empty())
    ROS_WARN_THROTTLE(5, "candidates: dropped %zu candidate(s): %s", dropped.size(), reason.c_str());
  std::lock_guard<std::mutex> l(state_mutex_);
  state_.candidates = std::move(out);
  state_.dropped_candidates = std::move(dropped);
  state_.dropped_reason = reason;
}

void PlannerNode::onObservation(const msgs::ObservationResult::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    if (msg->result == msgs::ObservationResult::IDENTIFIED || msg->result == msgs::ObservationResult::REJECTED) {
      state_.finished_objects.insert(msg->object_id);
    } else if (msg->result == msgs::ObservationResult::FAILED) {
      // That view did not work: the viewpoint planned for this object is used up.
      for (const auto& v : state_.last_plan)
        if (v.object_id == msg->object_id) state_.failed_views.push_back({v.object_id, fromPoseMsg(v.pose)});
    } else {
      ROS_WARN_THROTTLE(5, "observation_results: unknown result %d for '%s' ignored", msg->result, msg->object_id.c_str());
      return;
    }
  }
  ROS_INFO("object_search_planner: %s %s", msg->object_id.c_str(),
           msg->result == msgs::ObservationResult::IDENTIFIED ? "identified"
           : msg->result == msgs::ObservationResult::REJECTED ? "rejected"
                                                              : "observation failed");
  if (replan_on_result_) {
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
    const auto tf = tf_buffer_.lookupTransform(map_frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(0.2));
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
    octomap->insertCloud(pts, {t.x, t.y, t.z}, build_.viewpoints.max_range * 3);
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
  res.message = "forgot " + std::to_string(state_.finished_objects.size()) + " identified/rejected objects, " +
                std::to_string(state_.failed_views.size()) + " failed views and the last request";
  state_.finished_objects.clear();
  state_.failed_views.clear();
  state_.have_last_request = false;
  res.success = true;
  ROS_INFO("object_search_planner: reset: %s", res.message.c_str());
  return true;
}

bool PlannerNode::startPose(const World& world, Pose2D& start, std::string& error) {
  if (start_from_tf_) {
    try {
      const auto tf = tf_buffer_.lookupTransform(map_frame_, base_frame_, ros::Time(0), ros::Duration(0.5));
      start = {tf.transform.translation.x, tf.transform.translation.y, tf2::getYaw(tf.transform.rotation)};
      return true;
    } catch (const tf2::TransformException& e) {
      error = "cannot look up the robot pose " + map_frame_ + " -> " + base_frame_ + ": " + e.what();
      return false;
    }
  }
  start = have_start_param_ ? start_param_ : world.builder->grid().origin;
  return true;
}

// Share of a call's time left that building the problem may use (the solver gets the rest).
constexpr double kBuildShare = 0.5;

std::string PlannerNode::validate(const PlanRequest& r) const {
  if (!std::isfinite(r.budget) || !(r.budget > 0)) return "time_budget must be a finite number > 0 (got " + std::to_string(r.budget) + ")";
  if (!std::isfinite(r.min_reward) || r.min_reward < 0) return "min_reward must be a finite number >= 0";
  if (!std::isfinite(r.timeout) || r.timeout < 0) return "planning_timeout must be a finite number >= 0";
  const std::string solver = r.solver.empty() ? solver_ : r.solver;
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

PlannerNode::PlanRequest PlannerNode::requestOf(const msgs::PlanSearchGoal& g) {
  PlanRequest r{g.time_budget, g.min_reward, g.solver, g.planning_timeout, {}, {}};
  if (g.return_home) r.home = Point2{g.home.x, g.home.y};  // checked by buildSearchProblem
  r.exclude.insert(g.exclude_objects.begin(), g.exclude_objects.end());
  return r;
}

void PlannerNode::remember(const PlanRequest& r, const PlanOutcome& out) {
  if (!out.success) return;
  std::lock_guard<std::mutex> l(state_mutex_);
  state_.last_request = r;
  state_.last_request.home = out.home;
  state_.have_last_request = true;
  state_.last_call = ros::Time::now();
}

bool PlannerNode::onPlanSearch(msgs::PlanSearch::Request& req, msgs::PlanSearch::Response& res) {
  const auto t0 = Clock::now();
  msgs::PlanSearchGoal g;
  g.time_budget = req.time_budget, g.min_reward = req.min_reward, g.solver = req.solver;
  g.planning_timeout = req.planning_timeout, g.return_home = req.return_home, g.home = req.home;
  g.exclude_objects = req.exclude_objects;
  const PlanRequest r = requestOf(g);
  const std::string bad = validate(r);
  if (!bad.empty()) {
    res.success = false;
    res.message = bad;
    res.plan.status = "infeasible";
    ROS_WARN("object_search_planner: plan_search: %s", bad.c_str());
    return true;
  }
  const PlanOutcome out = plan(r, t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutOf(r))));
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
    result.plan.status = "infeasible";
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
  if (cancel && action_->isPreemptRequested()) action_->setPreempted(result, "cancelled: " + out.message);
  else if (out.success) action_->setSucceeded(result, out.message);
  else action_->setAborted(result, out.message);
}

void PlannerNode::replanLoop() {
  for (;;) {
    std::unique_lock<std::mutex> l(replan_mutex_);
    replan_cv_.wait(l, [&] { return replan_pending_ || stopping_; });
    if (stopping_) return;
    replan_pending_ = false;
    l.unlock();
    PlanRequest r;
    {
      std::lock_guard<std::mutex> sl(state_mutex_);
      if (!state_.have_last_request) continue;
      r = state_.last_request;
      r.budget = state_.last_request.budget - (ros::Time::now() - state_.last_call).toSec();
    }
    if (!(r.budget > 0)) {
      ROS_INFO("object_search_planner: budget spent; no replan");
      continue;
    }
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutOf(r)));
    const PlanOutcome out = plan(r, deadline);
    if (!out.success) ROS_WARN("object_search_planner: replan failed: %s", out.message.c_str());
  }
}

PlannerNode::PlanOutcome PlannerNode::plan(const PlanRequest& req, Clock::time_point deadline, const std::atomic<bool>* cancel) {
  PlanOutcome out;
  out.plan.status = "infeasible";
  auto fail = [&](const std::string& why) {
    out.success = false;
    out.message = why;
    ROS_WARN("object_search_planner: plan_search: %s", why.c_str());
    return out;
  };
  // Waiting for a solve in progress counts against this call's deadline.
  std::unique_lock<std::timed_mutex> serial(solve_mutex_, std::defer_lock);
  while (!serial.try_lock_until(std::min(deadline, Clock::now() + std::chrono::milliseconds(50)))) {
    if (Clock::now() >= deadline) return fail("another solve was still running when this call's planning_timeout ran out");
    if (cancel && cancel->load()) return fail("cancelled while waiting for another solve");
  }
  const auto seconds_left = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  const auto t_call = Clock::now();
  {
    std::lock_guard<std::mutex> l(progress_.mutex);
    progress_.latest = SolveProgress{"building the problem", 0.0, 0.0, std::nullopt};
    progress_.solving = true;
  }
  struct Done {
    Progress& p;
    ~Done() {
      std::lock_guard<std::mutex> l(p.mutex);
      p.solving = false;
    }
  } done{progress_};

  const std::string solver_name = req.solver.empty() ? solver_ : req.solver;
  std::unique_ptr<Solver> solver = makeSolver(solver_name);  // validated before
  State snap;
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    snap.world = state_.world;
    snap.map_error = state_.map_error;
    snap.candidates = state_.candidates;
    snap.dropped_candidates = state_.dropped_candidates;
    snap.dropped_reason = state_.dropped_reason;
    snap.finished_objects = state_.finished_objects;
    snap.failed_views = state_.failed_views;
  }
  std::string notes;  // said with every answer of this call
  if (!snap.map_error.empty()) notes += " [" + snap.map_error + "]";
  if (!snap.world) return fail("no map received yet on " + map_sub_.getTopic() + notes);
  if (!snap.dropped_candidates.empty())
    notes += " [" + std::to_string(snap.dropped_candidates.size()) + " candidate(s) dropped: " + snap.dropped_reason + "]";
  if (snap.candidates.empty())
    return fail((snap.dropped_candidates.empty() ? "no candidates received yet on " + cand_sub_.getTopic()
                                                 : "every candidate on " + cand_sub_.getTopic() + " was dropped") + notes);
  std::vector<Candidate> open;
  for (const auto& c : snap.candidates)
    if (!snap.finished_objects.count(c.id) && !req.exclude.count(c.id)) open.push_back(c);
  const World& world = *snap.world;
  Pose2D start;
  std::string error;
  if (!startPose(world, start, error)) return fail(error + notes);

  SearchProblem problem;
  ProblemBuildReport report;
  // Replans keep the first call's destination, so the robot still ends the mission at home.
  const Point2 home = req.home ? *req.home : Point2{start.x, start.y};
  out.home = home;
  try {
    // Half of what is left for building at the most (sampling and grid searches stop there,
    // keeping every object's best viewpoints first); the solver gets the rest.
    const auto build_deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kBuildShare * seconds_left()));
    problem = world.builder->build(start, open, home, report, nullptr, build_deadline);
  } catch (const std::exception& e) {
    return fail(std::string("cannot build the problem: ") + e.what() + notes);
  }
  // Viewpoints whose observation failed are used up.
  if (!snap.failed_views.empty())
    problem = withoutViewpoints(problem, [&](int obj, const Viewpoint& v) {
      for (const auto& [id, pose] : snap.failed_views)
        if (id == problem.objects[obj].id && std::hypot(pose.x - v.pose.x, pose.y - v.pose.y) < 0.05) return true;
      return false;
    });
  const double build_s = std::chrono::duration<double>(Clock::now() - t_call).count();
  std::string skipped;
  for (const auto& [id, why] : report.skipped) skipped += (skipped.empty() ? "" : "; ") + id + ": " + why;
  if (!skipped.empty()) ROS_WARN_THROTTLE(5, "candidates skipped: %s", skipped.c_str());
  if (!skipped.empty()) notes += " (skipped: " + skipped + ")";
  for (const auto& w : report.warnings) notes += " [" + w + "]";
  if (problem.numObjects() == 0) {
    return fail((open.empty() ? std::string("every candidate is already identified or rejected")
                              : "no candidate has a valid viewpoint") + notes);
  }
  problem.name = "plan_search";
  problem.budget = req.budget;

  SolveOptions so;
  so.budget = req.budget;
  so.min_reward = req.min_reward;
  so.cancel = cancel;
  so.inject_cbc_fault = inject_cbc_fault_;
  // What is left of the deadline, less a reserve for publishing the plan and its path.
  constexpr double kPublishReserve = 0.3;
  so.time_limit_s = std::max(0.05, seconds_left() - kPublishReserve);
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
    if (so.min_reward <= 0) progress_.latest.bound = knapsackRewardBound(problem, so.budget);  // until a solver says better
  }
  SolveResult result;
  try {
    result = solver->solve(problem, so);
  } catch (const std::exception& e) {
    return fail(std::string("solver ") + solver_name + ": " + e.what() + notes);
  }
  const ros::Time stamp = ros::Time::now();
  out.plan = toPlanMsg(problem, so, result);
  out.plan.header.frame_id = map_frame_;
  out.plan.header.stamp = stamp;
  out.success = result.status != SolveStatus::Infeasible;
  if (report.cut_by_deadline && result.status == SolveStatus::Optimal) {
    // Optimal for what was measured in time, not for every candidate: say so.
    result.status = SolveStatus::Feasible;
    result.message = "optimal for the candidates and viewpoints measured before the deadline, not proven optimal for all";
    out.plan.status = toString(result.status);
  }
  out.message = (result.status == SolveStatus::Optimal ? std::string("optimal") : result.message) + notes;
  if (!out.success) {
    // A what-if query without a plan (infeasible min_reward) leaves ~plan and the plan the
    // identifier follows as they were.
    out.message = "no plan: " + out.message + "; ~plan unchanged";
    ROS_WARN("object_search_planner: plan_search: %s", out.message.c_str());
    return out;
  }
  {
    std::lock_guard<std::mutex> l(state_mutex_);
    state_.last_plan = out.plan.viewpoints;
  }
  publish(world, problem, result, out.plan, out.home);
  if (!dump_dir_.empty()) dump(problem, so, result);
  std::string proof = "proven optimal";
  if (result.status != SolveStatus::Optimal) {
    proof = "not proven optimal: " + result.message;
    if (result.bound) proof += " (reward " + std::to_string(result.reward) + ", bound " + std::to_string(*result.bound) + ")";
  }
  const double call_s = std::chrono::duration<double>(Clock::now() - t_call).count();
  ROS_INFO("object_search_planner: plan: %zu of %zu objects, %.1f / %.1f s, %s, built in %.3f s (%zu of %zu candidates "
           "cached, %zu grid searches), solved in %.3f s, answered in %.3f s, %s",
           result.plan.steps.size(), problem.numObjects(), result.mission_time, so.budget, result.solver.c_str(), build_s,
           report.candidates_cached, open.size(), report.cells_searched, result.solve_time_s, call_s, proof.c_str());
  return out;
}

void PlannerNode::publish(const World& world, const SearchProblem& p, const SolveResult& r, const msgs::ViewpointPlan& plan,
                          const Point2& home) {
  plan_pub_.publish(plan);
  // The path through the grid, start -> viewpoints -> start.
  nav_msgs::Path path;
  path.header = plan.header;
  std::vector<Point2> stops{{p.start.x, p.start.y}};
  for (const auto& s : r.plan.steps) {
    const Pose2D& v = p.objects[s.object].viewpoints[s.viewpoint].pose;
    stops.push_back({v.x, v.y});
  }
  if (stops.size() > 1) stops.push_back(home);
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) {
    const auto leg = world.builder->planner().path(stops[i], stops[i + 1]);
    for (std::size_t k = i == 0 ? 0 : 1; k < leg.size(); ++k) {
      geometry_msgs::PoseStamped ps;
      ps.header = path.header;
      ps.pose = toPoseMsg({leg[k].x, leg[k].y, 0.0});
      path.poses.push_back(ps);
    }
  }
  path_pub_.publish(path);
  // Markers: every viewpoint coloured per object, chosen ones larger with their order.
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  int id = 0;
  std::map<std::pair<int, int>, int> order;
  for (std::size_t k = 0; k < r.plan.steps.size(); ++k) order[{r.plan.steps[k].object, r.plan.steps[k].viewpoint}] = static_cast<int>(k) + 1;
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

void PlannerNode::dump(const SearchProblem& p, const SolveOptions& so, const SolveResult& r) {
  try {
    std::filesystem::create_directories(dump_dir_);
    const auto stamp = std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                          std::chrono::system_clock::now().time_since_epoch()).count());
    writeProblemYamlFile(p, dump_dir_ + "/problem_" + stamp + ".yaml");
    std::ofstream(dump_dir_ + "/plan_" + stamp + ".json") << planToJson(p, so, r).dump(2) << "\n";
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE(10, "dump_dir: %s", e.what());
  }
}

}  // namespace osp
