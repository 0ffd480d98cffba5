// rostest: drives object_search_planner_node through its topics and service (planner.test and
// planner_bag.test) and checks the plan against an offline evaluation of the dumped problem.
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <object_search_planner/ObservationResult.h>
#include <actionlib/client/simple_action_client.h>
#include <object_search_planner/PlanSearch.h>
#include <object_search_planner/PlanSearchAction.h>
#include <rosgraph_msgs/Log.h>
#include <std_srvs/Trigger.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <future>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/io/problem_yaml.h"
#include "ros_test_support.h"

namespace fs = std::filesystem;
using object_search_planner::PlanSearch;
using osp_test::waitFor;

namespace {

std::string g_dump_dir;
std::string g_planner = "/object_search_planner";

PlanSearch::Response call(const std::string& node, const PlanSearch::Request& request) {
  ros::NodeHandle nh;
  ros::ServiceClient c = nh.serviceClient<PlanSearch>(node + "/plan_search");
  EXPECT_TRUE(c.waitForExistence(ros::Duration(30.0))) << node;
  PlanSearch srv;
  srv.request = request;
  EXPECT_TRUE(c.call(srv)) << node;
  return srv.response;
}

PlanSearch::Response call(const std::string& node, double budget, const std::string& solver = "",
                          double min_reward = 0) {
  PlanSearch::Request req;
  req.time_budget = budget;
  req.solver = solver;
  req.min_reward = min_reward;
  return call(node, req);
}

// The nodes start in any order: wait until a planner has its map (and candidates when asked).
void waitUntilReady(const std::string& node, bool need_candidates) {
  const bool ready = waitFor(
      [&] {
        const PlanSearch::Response r = call(node, 1.0);
        const bool no_map = r.message.find("no map") != std::string::npos;
        const bool no_cands = r.message.find("no candidates") != std::string::npos;
        return !no_map && (!need_candidates || !no_cands);
      },
      60.0);
  if (!ready) ADD_FAILURE() << node << " never received its map/candidates";
}

// The newest problem dump and its plan.
std::string newestDump(const std::string& prefix) {
  std::string best;
  for (const auto& e : fs::directory_iterator(g_dump_dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && (best.empty() || name > fs::path(best).filename().string()))
      best = e.path().string();
  }
  return best;
}

osp::Plan planFromMsg(const osp::SearchProblem& p, const object_search_planner::ViewpointPlan& msg) {
  osp::Plan plan;
  for (const auto& v : msg.viewpoints) {
    int obj = -1, vp = -1;
    for (std::size_t i = 0; i < p.numObjects(); ++i)
      if (p.objects[i].id == v.object_id) obj = static_cast<int>(i);
    EXPECT_GE(obj, 0) << v.object_id;
    if (obj < 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < p.objects[obj].viewpoints.size(); ++k) {
      const auto& pose = p.objects[obj].viewpoints[k].pose;
      const double d = std::hypot(pose.x - v.pose.position.x, pose.y - v.pose.position.y);
      if (d < best) best = d, vp = static_cast<int>(k);
    }
    EXPECT_LT(best, 1e-6) << "plan viewpoint not in the dumped problem";
    plan.steps.push_back({obj, vp});
  }
  return plan;
}

template <typename M>
boost::shared_ptr<const M> waitForMessage(const std::string& topic, double timeout = 10.0) {
  return ros::topic::waitForMessage<M>(topic, ros::Duration(timeout));
}

}  // namespace

TEST(PlannerNode, PlansWithinTheBudgetAndMatchesTheOfflineOptimum) {
  const PlanSearch::Response r = call(g_planner, 120.0);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.plan.status, "optimal");
  EXPECT_LE(r.plan.mission_time, 120.0 + 1e-9);
  EXPECT_GT(r.plan.objects, 0u);
  EXPECT_EQ(r.plan.objects, r.plan.viewpoints.size());
  EXPECT_EQ(r.plan.header.frame_id, "map");
  const std::string dump = newestDump("problem_");
  ASSERT_FALSE(dump.empty()) << "no problem dumped in " << g_dump_dir;
  const osp::SearchProblem p = osp::readProblemYaml(dump);
  const osp::PlanEvaluation ev = osp::evaluatePlan(p, planFromMsg(p, r.plan));
  ASSERT_TRUE(ev.valid) << ev.error;
  EXPECT_NEAR(ev.mission_time, r.plan.mission_time, 1e-6);
  EXPECT_NEAR(ev.reward, r.plan.expected_reward, 1e-6);
  osp::SolveOptions o;
  o.budget = 120.0;
  const osp::SolveResult dp = osp::DpSolver().solve(p, o);
  EXPECT_EQ(dp.plan.steps.size(), r.plan.objects);
  EXPECT_NEAR(dp.reward, r.plan.expected_reward, 1e-6);
  EXPECT_NEAR(dp.mission_time, r.plan.mission_time, 1e-6);
  // The latched outputs.
  const auto plan = waitForMessage<object_search_planner::ViewpointPlan>(g_planner + "/plan");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->viewpoints.size(), r.plan.viewpoints.size());
  const auto path = waitForMessage<nav_msgs::Path>(g_planner + "/plan_path");
  ASSERT_TRUE(path);
  EXPECT_GT(path->poses.size(), r.plan.viewpoints.size() + 2);  // through the grid, not straight lines
  double length = 0;
  for (std::size_t i = 1; i < path->poses.size(); ++i)
    length += std::hypot(path->poses[i].pose.position.x - path->poses[i - 1].pose.position.x,
                         path->poses[i].pose.position.y - path->poses[i - 1].pose.position.y);
  double travel = r.plan.mission_time;
  for (const auto& v : r.plan.viewpoints) travel -= v.observe_time;
  // Less the turns of config/planner.yaml's model (angular_speed 1.5 rad/s): face the next
  // stop, drive, turn to the viewpoint's yaw; into home only the first turn.
  auto wrap = [](double a) { return std::abs(std::remainder(a, 2 * M_PI)); };
  std::vector<osp::Pose2D> stops{p.start};
  for (const auto& v : r.plan.viewpoints) {
    const auto& q = v.pose.orientation;
    stops.push_back({v.pose.position.x, v.pose.position.y,
                     std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))});
  }
  stops.push_back({p.start.x, p.start.y, 0.0});
  double turns = 0;
  for (std::size_t k = 0; k + 1 < stops.size(); ++k) {
    const double bearing = std::atan2(stops[k + 1].y - stops[k].y, stops[k + 1].x - stops[k].x);
    turns += wrap(stops[k].yaw - bearing) + (k + 2 < stops.size() ? wrap(bearing - stops[k + 1].yaw) : 0.0);
  }
  travel -= turns / 1.5;
  EXPECT_NEAR(length / 0.5, travel, 0.1 * travel + 1.0);  // speed 0.5 m/s; path = grid cells
  const auto markers = waitForMessage<visualization_msgs::MarkerArray>(g_planner + "/markers");
  ASSERT_TRUE(markers);
  int chosen = 0;
  for (const auto& m : markers->markers) chosen += m.ns == "chosen_viewpoints";
  EXPECT_EQ(chosen, static_cast<int>(r.plan.viewpoints.size()));
}

// ~online_policy replan-multi: a route that may look at an object again, within the budget, worth
// at least the one-look optimum of the same call (the exact DP's plan of the normal planner).
TEST(PlannerNode, ReplanMultiLooksAgainWithinTheBudget) {
  waitUntilReady("/planner_multi", true);
  for (double budget : {40.0, 120.0}) {
    const PlanSearch::Response one = call(g_planner, budget, "dp");
    const PlanSearch::Response multi = call("/planner_multi", budget, "dp");
    ASSERT_TRUE(one.success) << one.message;
    ASSERT_TRUE(multi.success) << multi.message;
    EXPECT_EQ(multi.plan.solver, "replan-multi/dp");
    EXPECT_EQ(multi.plan.status, "feasible");
    EXPECT_LE(multi.plan.mission_time, budget * (1 + 1e-9));
    EXPECT_GE(multi.plan.expected_reward, one.plan.expected_reward - 1e-6) << multi.message;
    for (const auto& v : multi.plan.viewpoints) EXPECT_FALSE(v.viewpoint_id.empty());
    double t = 0;
    for (const auto& v : multi.plan.viewpoints) {
      EXPECT_GE(v.arrival_time, t - 1e-9);
      t = v.departure_time;
    }
  }
}

TEST(PlannerNode, BadRequestsFailWithAMessageAndTheNodeStaysAlive) {
  for (double b : {0.0, -5.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const PlanSearch::Response r = call(g_planner, b);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("time_budget"), std::string::npos) << r.message;
  }
  const PlanSearch::Response s = call(g_planner, 60.0, "magic");
  EXPECT_FALSE(s.success);
  EXPECT_NE(s.message.find("unknown solver"), std::string::npos) << s.message;
  const PlanSearch::Response m = call(g_planner, 60.0, "", -1.0);
  EXPECT_FALSE(m.success);
  EXPECT_NE(m.message.find("min_reward"), std::string::npos);
  const PlanSearch::Response tiny = call(g_planner, 0.5);  // too small for any viewpoint: empty plan
  EXPECT_TRUE(tiny.success) << tiny.message;
  EXPECT_EQ(tiny.plan.objects, 0u);
  const PlanSearch::Response ok = call(g_planner, 60.0, "heuristic");
  EXPECT_TRUE(ok.success) << ok.message;
  EXPECT_EQ(ok.plan.solver, "heuristic");
}

TEST(PlannerNode, HomeAndExcludedObjects) {
  PlanSearch::Request req;
  req.time_budget = 120.0;
  const PlanSearch::Response base = call(g_planner, req);
  ASSERT_TRUE(base.success) << base.message;
  ASSERT_FALSE(base.plan.viewpoints.empty());
  // A bad home is a clear error naming it.
  req.return_home = true;
  for (double x : {std::numeric_limits<double>::quiet_NaN(), 999.0}) {
    req.home.x = x;
    req.home.y = 0.0;
    const PlanSearch::Response r = call(g_planner, req);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("home"), std::string::npos) << r.message;
  }
  // Home at the first planned viewpoint: the tour ends there, within the budget.
  req.home = base.plan.viewpoints.front().pose.position;
  const PlanSearch::Response elsewhere = call(g_planner, req);
  ASSERT_TRUE(elsewhere.success) << elsewhere.message;
  EXPECT_LE(elsewhere.plan.mission_time, req.time_budget + 1e-6);
  // An excluded object is not planned.
  req.return_home = false;
  const std::string excluded = base.plan.viewpoints.front().object_id;
  req.exclude_objects = {excluded};
  const PlanSearch::Response without = call(g_planner, req);
  ASSERT_TRUE(without.success) << without.message;
  for (const auto& v : without.plan.viewpoints) EXPECT_NE(v.object_id, excluded);
}

TEST(PlannerNode, NoMapNoCandidatesOutsideAndUnknownFrames) {
  const PlanSearch::Response nomap = call("/planner_nomap", 60.0);
  EXPECT_FALSE(nomap.success);
  EXPECT_NE(nomap.message.find("no map"), std::string::npos) << nomap.message;
  waitUntilReady("/planner_isolated", false);
  const PlanSearch::Response nocand = call("/planner_isolated", 60.0);
  EXPECT_FALSE(nocand.success);
  EXPECT_NE(nocand.message.find("no candidates"), std::string::npos) << nocand.message;
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<object_search_planner::CandidateObjectArray>("/test_candidates", 1, true);
  object_search_planner::CandidateObjectArray outside;
  outside.header.frame_id = "map";
  object_search_planner::CandidateObject c;
  c.id = "far_away";
  c.position.x = 500;
  c.position.y = 500;
  outside.candidates.push_back(c);
  pub.publish(outside);
  PlanSearch::Response out;
  waitFor(
      [&] {
        out = call("/planner_isolated", 60.0);
        return out.message.find("no candidates") == std::string::npos;  // until the message is in
      },
      30.0);
  EXPECT_FALSE(out.success);
  EXPECT_NE(out.message.find("outside the map"), std::string::npos) << out.message;
  outside.header.frame_id = "no_such_frame";
  pub.publish(outside);
  PlanSearch::Response frame;
  waitFor(
      [&] {
        frame = call("/planner_isolated", 60.0);
        return frame.message.find("outside the map") == std::string::npos;  // until the new frame is in
      },
      30.0);
  EXPECT_FALSE(frame.success);
  EXPECT_NE(frame.message.find("dropped"), std::string::npos) << frame.message;
  EXPECT_NE(frame.message.find("no_such_frame"), std::string::npos) << frame.message;
  // Still alive: a valid candidate set plans.
  object_search_planner::CandidateObjectArray good;
  good.header.frame_id = "map";
  c.id = "mug";
  c.position.x = 0.62;
  c.position.y = 2.03;
  c.position.z = 0.75;
  c.score = 0.8;
  good.candidates.push_back(c);
  pub.publish(good);
  PlanSearch::Response fine;
  waitFor(
      [&] {
        fine = call("/planner_isolated", 60.0);
        return fine.message.find("dropped") == std::string::npos;  // until the good set is in
      },
      30.0);
  EXPECT_TRUE(fine.success) << fine.message;
  EXPECT_EQ(fine.plan.objects, 1u);
}

// issue 25: repeated ids failed every call ("duplicate object id"); NaN, -5 and inf rewards
// silently became 1 and 1e30 swallowed the others. They are dropped with a note, counted.
TEST(PlannerNode, RepeatedIdsAndBadRewardsAreDroppedWithANote) {
  waitUntilReady("/planner_isolated", false);
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<object_search_planner::CandidateObjectArray>("/test_candidates", 1, true);
  object_search_planner::CandidateObjectArray msg;
  msg.header.frame_id = "map";
  auto add = [&](const std::string& id, float reward) {
    object_search_planner::CandidateObject c;
    c.id = id;
    c.position.x = 0.62;
    c.position.y = 2.03;
    c.position.z = 0.75;
    c.score = 0.8;
    c.reward = reward;
    msg.candidates.push_back(c);
  };
  add("mug", 0);  // 0 means 1
  add("mug", 2);
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), -5.0f, std::numeric_limits<float>::infinity(), 1e30f})
    add("bad_" + std::to_string(msg.candidates.size()), bad);
  pub.publish(msg);
  PlanSearch::Response r;
  waitFor(
      [&] {
        r = call("/planner_isolated", 60.0);
        return r.message.find("repeated") != std::string::npos;
      },
      30.0);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.plan.objects, 1u);
  EXPECT_NE(r.message.find("5 candidate(s) dropped"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("1 (mug) repeated an earlier id"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("4 (bad_2=nan, bad_3=-5"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("reward outside [0.001, 1000]"), std::string::npos) << r.message;
  // 2000 candidates, all off the map: the answer names a few and counts the rest.
  msg.candidates.clear();
  for (int k = 0; k < 2000; ++k) {
    add("far_" + std::to_string(k), 1);
    msg.candidates.back().position.x = 500 + k;
  }
  pub.publish(msg);
  waitFor(
      [&] {
        r = call("/planner_isolated", 60.0);
        return r.message.find("far_") != std::string::npos;
      },
      30.0);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("and 1995 more (2000 skipped)"), std::string::npos) << r.message.substr(0, 500);
  EXPECT_LT(r.message.size(), 1000u) << r.message.substr(0, 500);
  // The mug alone again, as the tests after this one expect.
  msg.candidates.clear();
  add("mug", 0);
  pub.publish(msg);
  waitFor(
      [&] {
        r = call("/planner_isolated", 60.0);
        return r.success;
      },
      30.0);
  EXPECT_TRUE(r.success) << r.message;
}

// issue 25: 1e10 s overflowed the clock: an empty plan, "time limit reached", published on ~plan.
TEST(PlannerNode, AHugeTimeoutIsRefused) {
  PlanSearch::Request req;
  req.time_budget = 60.0;
  req.planning_timeout = 1e10;
  const PlanSearch::Response r = call(g_planner, req);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("planning_timeout must be at most 1e6 s"), std::string::npos) << r.message;
  EXPECT_EQ(r.plan.status, "not solved");
}

// issue 25: eight concurrent calls waited in the spinner's queue and answered after 5.6-6.1 s of
// a 3 s planning_timeout. Each answers within its timeout (+1 s, the README's promise) of its
// sending: one solves, the others say at once that they cannot start in time.
TEST(PlannerNode, ConcurrentCallsAnswerWithinTheirTimeout) {
  constexpr int kCalls = 8;
  constexpr double kTimeout = 3.0;
  std::vector<std::future<std::pair<double, PlanSearch::Response>>> calls;
  for (int k = 0; k < kCalls; ++k)
    calls.push_back(std::async(std::launch::async, [] {
      PlanSearch::Request req;
      req.time_budget = 40.0;  // not every object fits: the heuristic searches until its limit
      req.solver = "heuristic";
      req.planning_timeout = kTimeout;
      const ros::WallTime t0 = ros::WallTime::now();
      const PlanSearch::Response r = call(g_planner, req);
      return std::make_pair((ros::WallTime::now() - t0).toSec(), r);
    }));
  int planned = 0;
  for (auto& f : calls) {
    const auto [seconds, r] = f.get();
    EXPECT_LE(seconds, kTimeout + 1.0) << r.message;
    planned += r.success;
    if (!r.success) {
      EXPECT_NE(r.message.find("another solve"), std::string::npos) << r.message;
    }
  }
  EXPECT_GE(planned, 1);
}

TEST(PlannerNode, AnIdentifiedObjectLeavesAndTheReplanUsesTheRemainingBudget) {
  const PlanSearch::Response r = call(g_planner, 150.0);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_FALSE(r.plan.viewpoints.empty());
  const std::string first = r.plan.viewpoints.front().object_id;
  ros::NodeHandle nh;
  osp_test::Shared<boost::shared_ptr<const object_search_planner::ViewpointPlan>> replan;  // set by the spinner
  ros::Subscriber sub = nh.subscribe<object_search_planner::ViewpointPlan>(
      g_planner + "/plan", 5, [&](const object_search_planner::ViewpointPlan::ConstPtr& m) {
        if (m->time_budget < 150.0) replan.set(m);
      });
  ros::Publisher pub = nh.advertise<object_search_planner::ObservationResult>("/observation_results", 1);
  waitFor([&] { return pub.getNumSubscribers() > 0; }, 30.0);
  object_search_planner::ObservationResult res;
  res.object_id = first;
  res.result = object_search_planner::ObservationResult::IDENTIFIED;
  // Two planners listen on /observation_results (this one and planner_nomap): a subscriber count
  // above 0 does not say this one is connected yet, so the result is sent again until the
  // replan comes (IDENTIFIED twice is the same as once).
  ros::WallTime next_send;
  waitFor(
      [&] {
        if (ros::WallTime::now() >= next_send)
          pub.publish(res), next_send = ros::WallTime::now() + ros::WallDuration(0.5);
        return static_cast<bool>(replan.get());
      },
      30.0);
  const auto replanned = replan.get();
  ASSERT_TRUE(replanned) << "no replanned plan published";
  EXPECT_LT(replanned->time_budget, 150.0);
  EXPECT_GT(replanned->time_budget, 100.0);
  EXPECT_LE(replanned->mission_time, replanned->time_budget + 1e-9);
  for (const auto& v : replanned->viewpoints) EXPECT_NE(v.object_id, first);
}

// The node, fed from the bag, answers the plan of the offline pipeline on the files the bag was
// recorded from (same map, candidates, parameters).
TEST(PlannerNode, MatchesTheOfflinePipeline) {
  ros::NodeHandle pnh("~");
  std::string map_yaml, cands_file, config;
  if (!pnh.getParam("map_yaml", map_yaml) || !pnh.getParam("candidates_file", cands_file) ||
      !pnh.getParam("config", config))
    GTEST_SKIP() << "no map_yaml/candidates_file/config parameters";
  const PlanSearch::Response r = call(g_planner, 120.0);
  ASSERT_TRUE(r.success) << r.message;
  const osp::OccupancyGrid grid = osp::readMapServerYaml(map_yaml);
  const osp::ProblemBuildOptions opts = osp::readBuildOptions(config);
  const osp::CandidatesFile cands = osp::readCandidatesFile(cands_file);
  const osp::OctomapWorld world = osp::OctomapWorld::fromGrid(grid, opts.obstacle_height, opts.octomap_resolution);
  osp::ProblemBuildReport report;
  const osp::SearchProblem p = osp::buildSearchProblem(grid, world, cands.start, cands.candidates, opts, report);
  osp::SolveOptions o;
  o.budget = 120.0;
  const osp::SolveResult offline = osp::DpSolver().solve(p, o);
  // Same value, and the node's plan is a plan of the offline problem with that value (the order
  // may differ between equally fast tours, e.g. a tour and its reverse on a symmetric grid).
  ASSERT_EQ(offline.plan.steps.size(), r.plan.viewpoints.size());
  EXPECT_NEAR(offline.reward, r.plan.expected_reward, 1e-6);
  const osp::PlanEvaluation ev = osp::evaluatePlan(p, planFromMsg(p, r.plan));
  ASSERT_TRUE(ev.valid) << ev.error;
  // The map message carries its resolution as float32 (0.05 -> 0.0500000007): every length the
  // node measures is 1.5e-8 longer, relatively, than the file's (1.2e-6 s on this 86 s tour).
  const double float32_map = 1e-7 * r.plan.mission_time + 1e-9;
  EXPECT_NEAR(ev.mission_time, r.plan.mission_time, float32_map);
  EXPECT_NEAR(offline.mission_time, r.plan.mission_time, float32_map);
}

using SearchClient = actionlib::SimpleActionClient<object_search_planner::PlanSearchAction>;

namespace {

// Sends g_planner a goal that solves for seconds (budget 40 s: not every object fits, so the
// heuristic searches to its limit) and waits until its feedback has an incumbent: the solver runs.
bool startLongHeuristicGoal(SearchClient& client, double planning_timeout) {
  if (!client.waitForServer(ros::Duration(30.0))) return false;
  object_search_planner::PlanSearchGoal goal;
  goal.time_budget = 40.0;
  goal.solver = "heuristic";
  goal.planning_timeout = planning_timeout;
  auto progress = std::make_shared<std::atomic<bool>>(false);
  client.sendGoal(goal, SearchClient::SimpleDoneCallback(), SearchClient::SimpleActiveCallback(),
                  [progress](const object_search_planner::PlanSearchFeedbackConstPtr& fb) {
                    if (fb->incumbent_reward > 0) *progress = true;
                  });
  return waitFor([&] { return progress->load(); }, 30.0);
}

}  // namespace

// A fault inside CBC (this planner's children abort, ~inject_cbc_fault) never takes the node
// down: compact-milp answers with the heuristic's plan and says what failed; the node goes on.
TEST(PlannerNode, ACrashingSolverLeavesTheNodeAlive) {
  waitUntilReady("/planner_faulty", true);
  for (const char* solver : {"compact-milp", "dmdp-milp", "compact-milp"}) {
    const PlanSearch::Response r = call("/planner_faulty", 60.0, solver);
    EXPECT_NE(r.message.find("CBC failed"), std::string::npos) << solver << ": " << r.message;
    if (std::string(solver) == "compact-milp") {
      EXPECT_TRUE(r.success) << r.message;
      EXPECT_EQ(r.plan.status, "feasible");
      EXPECT_GT(r.plan.objects, 0u);
    }
  }
  const PlanSearch::Response dp = call("/planner_faulty", 60.0, "dp");
  EXPECT_TRUE(dp.success) << dp.message;
  EXPECT_EQ(dp.plan.status, "optimal");
}

// A call whose deadline cuts the build short answers with what was measured and never calls
// that plan optimal.
TEST(PlannerNode, ACallCutShortByItsDeadlineIsNotCalledOptimal) {
  PlanSearch::Request req;
  req.time_budget = 120.0;
  req.solver = "dp";
  req.planning_timeout = 1e-9;  // over before the build starts: the start and one viewpoint only
  const PlanSearch::Response r = call(g_planner, req);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.plan.status, "feasible") << r.message;
  EXPECT_NE(r.message.find("deadline"), std::string::npos) << r.message;
  EXPECT_LE(r.plan.mission_time, req.time_budget + 1e-9);
}

TEST(PlannerNode, TheDiagnosticLpIsRefused) {
  const PlanSearch::Response r = call(g_planner, 60.0, "dmdp-lp");
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("diagnostic"), std::string::npos) << r.message;
}

// An infeasible what-if query answers success: false and leaves the latched ~plan as it was.
TEST(PlannerNode, AFailedWhatIfQueryKeepsThePublishedPlan) {
  const PlanSearch::Response base = call("/planner_isolated", 60.0);
  ASSERT_TRUE(base.success) << base.message;
  const PlanSearch::Response whatif = call("/planner_isolated", 60.0, "dp", 1e6);
  EXPECT_FALSE(whatif.success);
  EXPECT_NE(whatif.message.find("unchanged"), std::string::npos) << whatif.message;
  const auto latched = waitForMessage<object_search_planner::ViewpointPlan>("/planner_isolated/plan");
  ASSERT_TRUE(latched);
  EXPECT_EQ(latched->header.stamp, base.plan.header.stamp);
  EXPECT_EQ(latched->viewpoints.size(), base.plan.viewpoints.size());
}

// ~reset forgets what was identified, for a new mission.
TEST(PlannerNode, ResetForgetsIdentifiedObjects) {
  const PlanSearch::Response base = call("/planner_isolated", 60.0);
  ASSERT_TRUE(base.success) << base.message;
  ASSERT_FALSE(base.plan.viewpoints.empty());
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<object_search_planner::ObservationResult>("/isolated_results", 10);
  waitFor([&] { return pub.getNumSubscribers() > 0; }, 30.0);
  object_search_planner::ObservationResult res;
  // An id that is no candidate is ignored (a warning): not one of the objects ~reset forgets.
  // Sent first on the same connection, so it is handled before the known one.
  res.object_id = "no_such_candidate";
  res.result = object_search_planner::ObservationResult::IDENTIFIED;
  pub.publish(res);
  res.object_id = base.plan.viewpoints.front().object_id;
  pub.publish(res);
  PlanSearch::Response after;
  waitFor(
      [&] {
        after = call("/planner_isolated", 60.0);
        return !after.success;
      },
      30.0);
  EXPECT_FALSE(after.success);
  EXPECT_NE(after.message.find("already identified"), std::string::npos) << after.message;
  ros::ServiceClient reset = nh.serviceClient<std_srvs::Trigger>("/planner_isolated/reset");
  ASSERT_TRUE(reset.waitForExistence(ros::Duration(10.0)));
  std_srvs::Trigger t;
  ASSERT_TRUE(reset.call(t));
  EXPECT_TRUE(t.response.success);
  EXPECT_NE(t.response.message.find("forgot 1 identified/rejected objects"), std::string::npos) << t.response.message;
  const PlanSearch::Response again = call("/planner_isolated", 60.0);
  EXPECT_TRUE(again.success) << again.message;
  EXPECT_EQ(again.plan.objects, base.plan.objects);
}

// With solver adaptive the node keeps the policy: a result the policy foresaw gets the next plan
// at once, on ~plan and from the next call, without a solve; a result it did not foresee makes
// the next call solve again.
TEST(PlannerNode, AnAdaptivePolicyAnswersForeseenOutcomesWithoutASolve) {
  const std::string node = "/planner_adaptive";
  ros::NodeHandle nh;
  ros::Publisher cands = nh.advertise<object_search_planner::CandidateObjectArray>("/adaptive_candidates", 1, true);
  object_search_planner::CandidateObjectArray set;
  set.header.frame_id = "map";
  const double where[3][3] = {{0.62, 2.03, 0.75}, {-2.02, -2.97, 0.4}, {0.88, -3.88, 0.9}};
  for (int i = 0; i < 3; ++i) {
    object_search_planner::CandidateObject c;
    c.id = "thing_" + std::to_string(i);
    c.position.x = where[i][0];
    c.position.y = where[i][1];
    c.position.z = where[i][2];
    c.score = 0.6;
    set.candidates.push_back(c);
  }
  cands.publish(set);
  waitUntilReady(node, true);
  const PlanSearch::Response first = call(node, 120.0);
  ASSERT_TRUE(first.success) << first.message;
  ASSERT_EQ(first.plan.status, "optimal") << first.message;
  ASSERT_FALSE(first.plan.viewpoints.empty());
  EXPECT_EQ(first.plan.solver, "adaptive");

  osp_test::Shared<boost::shared_ptr<const object_search_planner::ViewpointPlan>> next;  // set by the spinner
  ros::Subscriber sub = nh.subscribe<object_search_planner::ViewpointPlan>(
      node + "/plan", 5, [&](const object_search_planner::ViewpointPlan::ConstPtr& m) { next.set(m); });
  ros::Publisher results = nh.advertise<object_search_planner::ObservationResult>("/adaptive_results", 10);
  // Only planner_adaptive listens here, so one subscriber means it is connected; the result is
  // sent once (a repeated "missed" would be a second look).
  ASSERT_TRUE(waitFor([&] { return results.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }, 30.0));
  // The latched first plan arrives before the result is sent (else it could pass for the policy's next plan).
  ASSERT_TRUE(waitFor(
      [&] {
        const auto m = next.get();
        return m && m->header.stamp == first.plan.header.stamp;
      },
      30.0))
      << "the latched first plan never arrived";
  next.set(nullptr);
  object_search_planner::ObservationResult missed;
  missed.object_id = first.plan.viewpoints.front().object_id;
  missed.result = object_search_planner::ObservationResult::FAILED;
  results.publish(missed);
  ASSERT_TRUE(waitFor([&] { return static_cast<bool>(next.get()); }, 30.0)) << "no plan from the policy on ~plan";
  const auto published = next.get();
  EXPECT_EQ(published->solver, "adaptive");
  // A second look at the missed object, if any, is from another viewpoint.
  for (const auto& v : published->viewpoints)
    if (v.object_id == missed.object_id) {
      const auto& was = first.plan.viewpoints.front().pose.position;
      EXPECT_GT(std::hypot(v.pose.position.x - was.x, v.pose.position.y - was.y), 1e-6);
    }
  const PlanSearch::Response served = call(node, 110.0);
  ASSERT_TRUE(served.success) << served.message;
  EXPECT_NE(served.message.find("from the adaptive policy"), std::string::npos) << served.message;
  ASSERT_EQ(served.plan.viewpoints.size(), published->viewpoints.size());
  for (std::size_t k = 0; k < served.plan.viewpoints.size(); ++k)
    EXPECT_EQ(served.plan.viewpoints[k].object_id, published->viewpoints[k].object_id);
  EXPECT_LE(served.plan.mission_time, 110.0);

  // A result for an object the policy was not looking at: the next call solves again.
  std::string other;
  for (const auto& c : set.candidates)
    if (served.plan.viewpoints.empty() || c.id != served.plan.viewpoints.front().object_id) other = c.id;
  object_search_planner::ObservationResult surprise;
  surprise.object_id = other;
  surprise.result = object_search_planner::ObservationResult::IDENTIFIED;
  next.set(nullptr);
  results.publish(surprise);
  PlanSearch::Response resolved;
  ASSERT_TRUE(waitFor(
      [&] {
        resolved = call(node, 100.0);
        return resolved.success && resolved.message.find("from the adaptive policy") == std::string::npos;
      },
      30.0))
      << resolved.message;
  for (const auto& v : resolved.plan.viewpoints) EXPECT_NE(v.object_id, other);

  // More viewpoints than the exact solver takes (21 objects x 3): the robot still gets a plan,
  // auto's one-look plan, and the answer says why.
  object_search_planner::CandidateObjectArray many = set;
  many.candidates.clear();
  for (int i = 0; i < 21; ++i) {
    object_search_planner::CandidateObject c = set.candidates[i % 3];
    c.id = "many_" + std::to_string(i);
    c.position.x += 0.05 * (i / 3);
    many.candidates.push_back(c);
  }
  cands.publish(many);
  PlanSearch::Response big;
  ASSERT_TRUE(waitFor(
      [&] {
        big = call(node, 120.0);
        return big.message.find("refused") != std::string::npos;  // once the 21 candidates are in
      },
      30.0))
      << big.message;
  EXPECT_TRUE(big.success) << big.message;
  EXPECT_NE(big.message.find("auto's one-look plan instead"), std::string::npos) << big.message;
  EXPECT_EQ(big.plan.status, "feasible");
  EXPECT_FALSE(big.plan.viewpoints.empty());
}

// A map that cannot be used shows in the next answer instead of being dropped silently.
TEST(PlannerNode, ARejectedMapIsReported) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<nav_msgs::OccupancyGrid>("/no_map_here", 1, true);
  nav_msgs::OccupancyGrid bad;
  bad.header.frame_id = "map";
  bad.info.width = 10;
  bad.info.height = 10;
  bad.info.resolution = 0.05f;
  bad.data.assign(7, 0);  // not width x height
  pub.publish(bad);
  PlanSearch::Response r;
  waitFor(
      [&] {
        r = call("/planner_nomap", 60.0);
        return r.message.find("rejected") != std::string::npos;
      },
      30.0);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("rejected"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("/no_map_here"), std::string::npos) << r.message;
  // A valid map whose OcTree and masks would exceed max_memory_mb (1024): 4000 x 4000 cells with
  // a wall every 10th column, ~1340 MiB by mapMemoryBytes. Refused before it is built, saying so.
  nav_msgs::OccupancyGrid huge;
  huge.header.frame_id = "map";
  huge.info.width = huge.info.height = 4000;
  huge.info.resolution = 0.05f;
  huge.info.origin.orientation.w = 1.0;
  huge.data.assign(4000u * 4000u, 0);
  for (std::size_t y = 0; y < 4000; ++y)
    for (std::size_t x = 0; x < 4000; x += 10) huge.data[y * 4000 + x] = 100;
  pub.publish(huge);
  waitFor(
      [&] {
        r = call("/planner_nomap", 60.0);
        return r.message.find("max_memory_mb") != std::string::npos;
      },
      30.0);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("4000 x 4000 cells"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("above max_memory_mb = 1024"), std::string::npos) << r.message;
}

// The action: feedback while the heuristic runs to its time limit, a result with the plan, and an
// invalid service request answered while the goal is still running (validated before waiting).
TEST(PlannerNode, ActionFeedbackAndValidationDuringASolve) {
  SearchClient client(g_planner + "/search", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0)));
  std::atomic<int> feedback{0};
  object_search_planner::PlanSearchGoal goal;
  goal.time_budget = 40.0;  // not every object fits: the heuristic searches until its limit
  goal.solver = "heuristic";
  goal.planning_timeout = 4.0;
  client.sendGoal(goal, SearchClient::SimpleDoneCallback(), SearchClient::SimpleActiveCallback(),
                  [&](const object_search_planner::PlanSearchFeedbackConstPtr& fb) {
                    ++feedback;
                    EXPECT_GE(fb->elapsed, 0.0);
                  });
  waitFor([&] { return client.getState() == actionlib::SimpleClientGoalState::ACTIVE; }, 10.0);
  const PlanSearch::Response bad = call(g_planner, 0.0);
  EXPECT_FALSE(bad.success);
  EXPECT_NE(bad.message.find("time_budget"), std::string::npos) << bad.message;
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::ACTIVE) << "the invalid request waited for the solve";
  ASSERT_TRUE(client.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->success) << result->message;
  EXPECT_GT(result->plan.objects, 0u);
  EXPECT_LE(result->plan.mission_time, goal.time_budget + 1e-9);
  EXPECT_GE(feedback.load(), 2) << "feedback at least once a second during a 4 s solve";
}

// Cancel returns the best plan found so far, long before the planning timeout.
TEST(PlannerNode, CancelReturnsTheBestPlanSoFar) {
  SearchClient client(g_planner + "/search", true);
  ASSERT_TRUE(startLongHeuristicGoal(client, 120.0)) << "no feedback with an incumbent";
  client.cancelGoal();
  // 120 s of planning_timeout against a generous 20 s: the answer came from the cancel.
  ASSERT_TRUE(client.waitForResult(ros::Duration(20.0)));
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::PREEMPTED);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->success) << result->message;
  EXPECT_GT(result->plan.objects, 0u);
  // issue 25: it said "time limit reached".
  EXPECT_EQ(result->message.rfind("cancelled", 0), 0u) << result->message;
  EXPECT_EQ(result->message.find("time limit"), std::string::npos) << result->message;
}

// issue 25 section 5: a ~reset during a solve was undone when that solve returned (it remembered
// its request), and after a reset an observation neither replanned nor said why. The solve's
// caller still gets its plan (published on ~plan), but the node stays reset: an observation
// after it does not replan, and the log says why.
TEST(PlannerNode, AResetDuringASolveStaysReset) {
  ros::NodeHandle nh;
  // The planner's log lines, from /rosout (every node publishes there; rostest runs no rosout
  // aggregator).
  osp_test::Shared<std::vector<std::string>> logs;
  ros::Subscriber rosout =
      nh.subscribe<rosgraph_msgs::Log>("/rosout", 1000, [&](const rosgraph_msgs::Log::ConstPtr& m) {
        if (m->name == g_planner) logs.update([&](std::vector<std::string>& l) { l.push_back(m->msg); });
      });
  osp_test::Shared<std::vector<ros::Time>> plans;  // stamps of the plans on ~plan
  ros::Subscriber plan_sub = nh.subscribe<object_search_planner::ViewpointPlan>(
      g_planner + "/plan", 10, [&](const object_search_planner::ViewpointPlan::ConstPtr& m) {
        plans.update([&](std::vector<ros::Time>& p) { p.push_back(m->header.stamp); });
      });
  ASSERT_TRUE(waitFor([&] { return plan_sub.getNumPublishers() > 0; }, 30.0));
  // Connected to the planner's log: a refused request logs a warning; asked until one arrives.
  ros::WallTime next_bad;
  ASSERT_TRUE(waitFor(
      [&] {
        if (ros::WallTime::now() >= next_bad)
          call(g_planner, 0.0), next_bad = ros::WallTime::now() + ros::WallDuration(0.5);
        return !logs.get().empty();
      },
      30.0))
      << "no log line of " << g_planner << " on /rosout";
  // A call the node remembers: observations after it replan (AnIdentifiedObjectLeaves...).
  const PlanSearch::Response before = call(g_planner, 150.0);
  ASSERT_TRUE(before.success) << before.message;

  // A solve that runs for seconds, past its snapshot of the state.
  SearchClient client(g_planner + "/search", true);
  ASSERT_TRUE(startLongHeuristicGoal(client, 6.0)) << "no feedback with an incumbent";
  ros::ServiceClient reset = nh.serviceClient<std_srvs::Trigger>(g_planner + "/reset");
  ASSERT_TRUE(reset.waitForExistence(ros::Duration(10.0)));
  std_srvs::Trigger t;
  ASSERT_TRUE(reset.call(t));
  EXPECT_TRUE(t.response.success);
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::ACTIVE) << "the solve ended before the reset";
  ASSERT_TRUE(client.waitForResult(ros::Duration(30.0)));
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  ASSERT_TRUE(result->success) << result->message;
  ASSERT_FALSE(result->plan.viewpoints.empty());
  // The solve's own plan reaches ~plan; only what comes after it counts below.
  ASSERT_TRUE(waitFor(
      [&] {
        const auto p = plans.get();
        return std::find(p.begin(), p.end(), result->plan.header.stamp) != p.end();
      },
      30.0))
      << "the solve's plan never reached ~plan";
  plans.set({});
  logs.set({});

  // An observation now: no replan (the solve before the reset is forgotten), and the log says why.
  ros::Publisher pub = nh.advertise<object_search_planner::ObservationResult>("/observation_results", 1);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }, 30.0));
  object_search_planner::ObservationResult res;
  res.object_id = result->plan.viewpoints.front().object_id;
  res.result = object_search_planner::ObservationResult::IDENTIFIED;
  const std::string why = "no replan, no plan_search call since the start or the last ~reset";
  // Two planners listen on /observation_results: sent again until this one has it (IDENTIFIED
  // twice is the same as once).
  ros::WallTime next_send;
  const bool said = waitFor(
      [&] {
        if (ros::WallTime::now() >= next_send)
          pub.publish(res), next_send = ros::WallTime::now() + ros::WallDuration(0.5);
        const auto l = logs.get();
        return std::any_of(l.begin(), l.end(), [&](const std::string& m) { return m.find(why) != std::string::npos; });
      },
      30.0);
  EXPECT_TRUE(said) << "no log line saying why the observation did not replan";
  osp_test::expectNothingFor(1.0);  // a replan would publish a plan
  EXPECT_TRUE(plans.get().empty()) << "an observation after the reset replanned";
  // The next call is a new mission: it plans, and observations replan again after it.
  const PlanSearch::Response after = call(g_planner, 150.0);
  EXPECT_TRUE(after.success) << after.message;
  ASSERT_TRUE(reset.call(t));  // leave the node as the tests after this one expect
}

// Several threads for a while: maps (good and broken), candidates (map frame and unknown frames),
// observations, service calls and action goals. The node must stay up and every answer must be
// consistent: a success within the budget, or a failure that says why.
TEST(PlannerStress, ConcurrentInputsAndCalls) {
  ros::NodeHandle pnh("~");
  double seconds = 20.0;
  pnh.param("stress_seconds", seconds, seconds);
  ros::NodeHandle nh;
  const auto good_map = waitForMessage<nav_msgs::OccupancyGrid>("/map", 30.0);
  ASSERT_TRUE(good_map);
  const auto cands = waitForMessage<object_search_planner::CandidateObjectArray>("/candidates", 30.0);
  ASSERT_TRUE(cands);
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("/stress/map", 1, true);
  ros::Publisher cand_pub = nh.advertise<object_search_planner::CandidateObjectArray>("/stress/candidates", 1, true);
  ros::Publisher obs_pub = nh.advertise<object_search_planner::ObservationResult>("/stress/observation_results", 10);
  map_pub.publish(*good_map);
  cand_pub.publish(*cands);
  waitUntilReady("/planner_stress", true);
  const auto until = ros::WallTime::now() + ros::WallDuration(seconds);
  std::atomic<int> answers{0}, successes{0}, bad{0};
  std::vector<std::string> problems;
  std::mutex problems_mutex;
  auto note = [&](const std::string& what) {
    std::lock_guard<std::mutex> l(problems_mutex);
    if (problems.size() < 20) problems.push_back(what);
    ++bad;
  };
  std::vector<std::thread> threads;
  threads.emplace_back([&] {  // maps: good, then broken, then good again
    for (int k = 0; ros::WallTime::now() < until; ++k) {
      nav_msgs::OccupancyGrid m = *good_map;
      if (k % 3 == 1) m.data.resize(m.data.size() / 2);
      if (k % 3 == 2) m.info.resolution = 0.0f;
      map_pub.publish(m);
      ros::WallDuration(0.7).sleep();
    }
    map_pub.publish(*good_map);
  });
  threads.emplace_back([&] {  // candidates, sometimes in a frame nobody publishes
    std::mt19937 rng(7);
    for (int k = 0; ros::WallTime::now() < until; ++k) {
      object_search_planner::CandidateObjectArray c = *cands;
      if (k % 4 == 3) c.header.frame_id = "no_such_frame";
      std::shuffle(c.candidates.begin(), c.candidates.end(), rng);
      c.candidates.resize(1 + rng() % c.candidates.size());
      cand_pub.publish(c);
      ros::WallDuration(0.3).sleep();
    }
    cand_pub.publish(*cands);
  });
  threads.emplace_back([&] {  // observations of random candidates
    std::mt19937 rng(11);
    while (ros::WallTime::now() < until) {
      object_search_planner::ObservationResult o;
      o.object_id = cands->candidates[rng() % cands->candidates.size()].id;
      o.result = static_cast<std::uint8_t>(rng() % 4);  // 3 is not a known result
      obs_pub.publish(o);
      ros::WallDuration(0.2).sleep();
    }
  });
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {  // service calls: good and bad requests, every solver
      const std::vector<std::string> solvers = {"", "heuristic", "dp", "compact-milp", "auto", "dmdp-lp", "nope"};
      std::mt19937 rng(100 + t);
      // Persistent connections: a fresh connection per call asks the (Python) master each time,
      // and under this load its lookups fail now and then, which says nothing about the node.
      ros::ServiceClient c = nh.serviceClient<PlanSearch>("/planner_stress/plan_search", true);
      while (ros::WallTime::now() < until) {
        PlanSearch srv;
        srv.request.time_budget = rng() % 5 == 0 ? -1.0 : 20.0 + rng() % 100;
        srv.request.solver = solvers[rng() % solvers.size()];
        srv.request.planning_timeout = 0.5 + (rng() % 10) * 0.1;
        if (!c.call(srv)) {
          // The node must still be there: reconnect and call again once.
          c = nh.serviceClient<PlanSearch>("/planner_stress/plan_search", true);
          if (!c.waitForExistence(ros::Duration(5.0)) || !c.call(srv)) {
            note("plan_search is gone or does not answer");
            continue;
          }
        }
        ++answers;
        const auto& r = srv.response;
        if (r.success) {
          ++successes;
          if (r.plan.mission_time > srv.request.time_budget + 1e-6) note("plan over budget: " + r.message);
          if (r.plan.status == "infeasible") note("success with an infeasible plan: " + r.message);
        } else if (r.message.empty()) {
          note("a failure without a message");
        }
      }
    });
  for (auto& t : threads) t.join();
  for (const auto& p : problems) ADD_FAILURE() << p;
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(answers.load(), 10);
  EXPECT_GT(successes.load(), 0);
  // Alive and consistent afterwards.
  map_pub.publish(*good_map);
  cand_pub.publish(*cands);
  // Until the good map and candidates are in (and observations still queued are forgotten).
  ros::ServiceClient reset = nh.serviceClient<std_srvs::Trigger>("/planner_stress/reset");
  PlanSearch::Response fine;
  waitFor(
      [&] {
        std_srvs::Trigger t;
        EXPECT_TRUE(reset.call(t));
        fine = call("/planner_stress", 60.0, "dp");
        return fine.success;
      },
      30.0);
  EXPECT_TRUE(fine.success) << fine.message;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_node");
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("dump_dir", g_dump_dir, "/tmp/object_search_planner_rostest");
  std::string only;
  pnh.param<std::string>("only", only, "");
  if (!only.empty()) ::testing::GTEST_FLAG(filter) = only;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  if (only.rfind("PlannerStress", 0) != 0) waitUntilReady(g_planner, true);
  return RUN_ALL_TESTS();
}
