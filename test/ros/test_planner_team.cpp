// rostest (planner_team.test): the planner's team calls on a recorded bag (/map, /tf_static,
// /candidates). robot_0 is the bag's base_link, robot_1 a start pose in the request, robot_2 a
// transform this test broadcasts (and stops, to make it silent). Checks: one plan per robot within
// its budget, no object twice, a result from one robot replans the other which keeps its goal, a
// FAILED look matched by view id, a robot lost mid-mission, bad calls named, and a stress run of
// results and calls from several threads.
#include <gtest/gtest.h>
#include <geometry_msgs/TransformStamped.h>
#include <object_search_planner/ObservationResult.h>
#include <object_search_planner/PlanSearch.h>
#include <object_search_planner/PlanTeam.h>
#include <object_search_planner/RobotLost.h>
#include <object_search_planner/TeamPlan.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <thread>

#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/mapping/viewpoint_generator.h"
#include "ros_test_support.h"

namespace msgs = object_search_planner;
using osp_test::waitFor;

namespace {

const std::string kPlanner = "/object_search_planner";
std::string g_map_yaml, g_candidates_file, g_config;
std::atomic<bool> g_broadcast_robot_2{true};

// robot_1's start: the viewpoint farthest from the bag's start (a traversable pose), so that both
// robots have objects to look at.
geometry_msgs::Pose farStart() {
  const osp::OccupancyGrid grid = osp::readMapServerYaml(g_map_yaml);
  const osp::ProblemBuildOptions options = osp::readBuildOptions(g_config);
  const osp::CandidatesFile c = osp::readCandidatesFile(g_candidates_file);
  const auto world = std::make_shared<osp::OctomapWorld>(
      osp::OctomapWorld::fromGrid(grid, options.obstacle_height, options.octomap_resolution));
  osp::ProblemBuildReport report;
  const osp::SearchProblem p = osp::buildSearchProblem(grid, *world, c.start, c.candidates, options, report);
  osp::Pose2D best = c.start;
  double far = -1;
  for (const osp::SearchObject& o : p.objects)
    for (const osp::Viewpoint& v : o.viewpoints) {
      const double d = std::hypot(v.pose.x - c.start.x, v.pose.y - c.start.y);
      if (d > far) far = d, best = v.pose;
    }
  geometry_msgs::Pose pose;
  pose.position.x = best.x;
  pose.position.y = best.y;
  pose.orientation.z = std::sin(best.yaw / 2);
  pose.orientation.w = std::cos(best.yaw / 2);
  return pose;
}

msgs::RobotRequest robot(const std::string& id, double budget) {
  msgs::RobotRequest r;
  r.id = id;
  r.time_budget = budget;
  return r;
}

msgs::PlanTeam::Request twoRobots(double b0, double b1) {
  msgs::PlanTeam::Request req;
  req.robots.push_back(robot("robot_0", b0));
  req.robots.back().base_frame = "base_link";  // the bag's robot
  req.robots.push_back(robot("robot_1", b1));
  req.robots.back().use_start = true;
  req.robots.back().start = farStart();
  req.solver = "heuristic";
  return req;
}

msgs::PlanTeam::Response callTeam(const msgs::PlanTeam::Request& req) {
  ros::NodeHandle nh;
  ros::ServiceClient c = nh.serviceClient<msgs::PlanTeam>(kPlanner + "/plan_team");
  EXPECT_TRUE(c.waitForExistence(ros::Duration(30.0)));
  msgs::PlanTeam srv;
  srv.request = req;
  EXPECT_TRUE(c.call(srv));
  return srv.response;
}

void reset() {
  std_srvs::Trigger t;
  EXPECT_TRUE(ros::service::call(kPlanner + "/reset", t));
}

// The latest ~team_plan, and every one received.
class TeamPlans {
 public:
  TeamPlans() : sub_(ros::NodeHandle().subscribe(kPlanner + "/team_plan", 10, &TeamPlans::on, this)) {}
  msgs::TeamPlan latest() const { return latest_.get(); }
  /// The next plan with more replans than `replans`.
  bool waitForReplan(unsigned replans, double seconds) {
    return waitFor([&] { return latest().replans > replans; }, seconds);
  }

 private:
  void on(const msgs::TeamPlan::ConstPtr& m) { latest_.set(*m); }
  osp_test::Shared<msgs::TeamPlan> latest_;
  ros::Subscriber sub_;
};

const msgs::ViewpointPlan& planOf(const msgs::TeamPlan& t, const std::string& id) {
  for (std::size_t k = 0; k < t.robot_ids.size(); ++k)
    if (t.robot_ids[k] == id) return t.plans.at(k);
  throw std::runtime_error("no plan for " + id);
}

void expectSound(const msgs::TeamPlan& t) {
  ASSERT_EQ(t.robot_ids.size(), t.plans.size());
  std::set<std::string> seen;
  for (std::size_t k = 0; k < t.plans.size(); ++k) {
    for (const msgs::Viewpoint& v : t.plans[k].viewpoints) {
      EXPECT_TRUE(seen.insert(v.object_id).second) << v.object_id << " planned twice";
      EXPECT_FALSE(v.viewpoint_id.empty());
    }
    if (!t.plans[k].viewpoints.empty()) {
      EXPECT_LE(t.plans[k].mission_time, t.plans[k].time_budget * (1 + 1e-9)) << t.robot_ids[k];
    }
  }
}

void publishResult(ros::Publisher& pub, const std::string& robot_id, const msgs::Viewpoint& v, std::uint8_t result) {
  msgs::ObservationResult r;
  r.header.stamp = ros::Time::now();
  r.robot_id = robot_id;
  r.object_id = v.object_id;
  r.viewpoint_id = v.viewpoint_id;
  r.result = result;
  pub.publish(r);
}

ros::Publisher resultsPublisher() {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<msgs::ObservationResult>("/observation_results", 10);
  waitFor([&] { return pub.getNumSubscribers() > 0; }, 10.0);
  return pub;
}

}  // namespace

TEST(PlannerTeam, TwoRobotsOnARecordedBagEachWithinItsBudget) {
  reset();
  TeamPlans plans;
  const msgs::PlanTeam::Response r = callTeam(twoRobots(60.0, 300.0));
  ASSERT_TRUE(r.success) << r.message;
  expectSound(r.plan);
  ASSERT_EQ(r.plan.robot_ids, (std::vector<std::string>{"robot_0", "robot_1"}));
  EXPECT_LE(planOf(r.plan, "robot_0").mission_time, 60.0 + 1e-6);
  EXPECT_NEAR(planOf(r.plan, "robot_0").time_budget, 60.0, 2.0) << "its budget left at the plan's origin";
  EXPECT_GT(r.plan.objects, 0u);
  EXPECT_EQ(r.plan.header.frame_id, "map");
  // The latched outputs: the team plan, one plan and path per robot, markers per robot.
  ASSERT_TRUE(waitFor([&] { return plans.latest().header.stamp == r.plan.header.stamp; }, 10.0));
  for (const std::string id : {"robot_0", "robot_1"}) {
    const auto p = ros::topic::waitForMessage<msgs::ViewpointPlan>(kPlanner + "/" + id + "/plan", ros::Duration(10));
    ASSERT_TRUE(p) << id;
    EXPECT_EQ(p->viewpoints.size(), planOf(r.plan, id).viewpoints.size()) << id;
    EXPECT_EQ(p->header.stamp, r.plan.header.stamp);
  }
  const auto markers =
      ros::topic::waitForMessage<visualization_msgs::MarkerArray>(kPlanner + "/markers", ros::Duration(10));
  ASSERT_TRUE(markers);
  std::size_t arrows = 0;
  for (const auto& m : markers->markers) arrows += m.ns == "robot_0/viewpoints" || m.ns == "robot_1/viewpoints";
  EXPECT_EQ(arrows, r.plan.objects);
}

TEST(PlannerTeam, AResultFromOneRobotReplansTheOtherWhichKeepsItsGoalAndAFailedViewIsMatchedById) {
  reset();
  TeamPlans plans;
  ros::Publisher results = resultsPublisher();
  const msgs::PlanTeam::Response r = callTeam(twoRobots(300.0, 300.0));
  ASSERT_TRUE(r.success) << r.message;
  const msgs::ViewpointPlan p0 = planOf(r.plan, "robot_0"), p1 = planOf(r.plan, "robot_1");
  ASSERT_FALSE(p0.viewpoints.empty());
  ASSERT_FALSE(p1.viewpoints.empty());
  ASSERT_TRUE(waitFor([&] { return plans.latest().header.stamp == r.plan.header.stamp; }, 10.0));
  // robot_0 identifies its first object: the team is replanned, robot_1 keeps the goal it drives to.
  publishResult(results, "robot_0", p0.viewpoints.front(), msgs::ObservationResult::IDENTIFIED);
  ASSERT_TRUE(plans.waitForReplan(r.plan.replans, 30.0)) << "no team replan after robot_0's result";
  const msgs::TeamPlan again = plans.latest();
  expectSound(again);
  for (const auto& p : again.plans)
    for (const auto& v : p.viewpoints) EXPECT_NE(v.object_id, p0.viewpoints.front().object_id);
  const msgs::ViewpointPlan& q1 = planOf(again, "robot_1");
  ASSERT_FALSE(q1.viewpoints.empty());
  EXPECT_EQ(q1.viewpoints.front().viewpoint_id, p1.viewpoints.front().viewpoint_id) << "robot_1 keeps its goal";
  EXPECT_LT(q1.time_budget, 300.0) << "its budget left";
  // robot_1's look FAILED: that view (by id) is never planned again.
  const msgs::Viewpoint failed = q1.viewpoints.front();
  publishResult(results, "robot_1", failed, msgs::ObservationResult::FAILED);
  ASSERT_TRUE(plans.waitForReplan(again.replans, 30.0));
  const msgs::TeamPlan third = plans.latest();
  expectSound(third);
  for (const auto& p : third.plans)
    for (const auto& v : p.viewpoints) EXPECT_NE(v.viewpoint_id, failed.viewpoint_id);
}

TEST(PlannerTeam, ARobotLostMidMissionGivesItsObjectsToTheOthers) {
  reset();
  TeamPlans plans;
  const msgs::PlanTeam::Response r = callTeam(twoRobots(1000.0, 1000.0));
  ASSERT_TRUE(r.success) << r.message;
  std::set<std::string> had;
  for (const auto& v : planOf(r.plan, "robot_1").viewpoints) had.insert(v.object_id);
  ASSERT_FALSE(had.empty());
  msgs::RobotLost lost;
  lost.request.robot_id = "robot_1";
  lost.request.reason = "test: battery";
  ASSERT_TRUE(ros::service::call(kPlanner + "/robot_lost", lost));
  EXPECT_TRUE(lost.response.success) << lost.response.message;
  for (const std::string& id : had) EXPECT_NE(lost.response.message.find(id), std::string::npos) << id;
  ASSERT_TRUE(plans.waitForReplan(r.plan.replans, 30.0));
  const msgs::TeamPlan again = plans.latest();
  expectSound(again);
  EXPECT_EQ(again.lost_robots, std::vector<std::string>{"robot_1"});
  EXPECT_TRUE(planOf(again, "robot_1").viewpoints.empty());
  EXPECT_NE(again.message.find("given back"), std::string::npos) << again.message;
  std::set<std::string> r0;
  for (const auto& v : planOf(again, "robot_0").viewpoints) r0.insert(v.object_id);
  for (const std::string& id : had) EXPECT_TRUE(r0.count(id)) << id << " went to robot_0 (1000 s is ample)";
  // Unknown robots and a second loss are answered, not crashes.
  lost.request.robot_id = "robot_9";
  ASSERT_TRUE(ros::service::call(kPlanner + "/robot_lost", lost));
  EXPECT_FALSE(lost.response.success);
  EXPECT_NE(lost.response.message.find("robot_9"), std::string::npos);
  lost.request.robot_id = "robot_1";
  ASSERT_TRUE(ros::service::call(kPlanner + "/robot_lost", lost));
  EXPECT_NE(lost.response.message.find("already"), std::string::npos) << lost.response.message;
}

TEST(PlannerTeam, ARobotWithoutAPoseForRobotTimeoutIsLost) {
  reset();
  TeamPlans plans;
  msgs::PlanTeam::Request req = twoRobots(300.0, 300.0);
  req.robots.push_back(robot("robot_2", 300.0));  // its tf comes from this test's broadcaster
  g_broadcast_robot_2 = true;
  ASSERT_TRUE(waitFor(
      [&] {
        const auto r = callTeam(req);
        return r.success;
      },
      20.0));
  ASSERT_TRUE(plans.latest().lost_robots.empty());
  g_broadcast_robot_2 = false;  // robot_timeout is 2 s in planner_team.test
  ASSERT_TRUE(waitFor(
      [&] {
        const auto l = plans.latest().lost_robots;
        return std::find(l.begin(), l.end(), "robot_2") != l.end();
      },
      30.0))
      << plans.latest().message;
  EXPECT_TRUE(planOf(plans.latest(), "robot_2").viewpoints.empty());
  g_broadcast_robot_2 = true;
}

TEST(PlannerTeam, BadTeamCallsNameTheField) {
  msgs::PlanTeam::Request req;
  auto expectRefused = [](const msgs::PlanTeam::Request& q, const std::string& needle) {
    const msgs::PlanTeam::Response r = callTeam(q);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find(needle), std::string::npos) << r.message;
    EXPECT_EQ(r.plan.status, "not solved");
  };
  expectRefused(req, "robots");
  req = twoRobots(100, 100);
  req.robots[1].id = "robot_0";
  expectRefused(req, "robots[1]");
  for (const std::string bad : {"has space", "~r1", "r1/", "/r1", "1r"}) {
    req = twoRobots(100, 100);
    req.robots[0].id = bad;
    expectRefused(req, "robots[0].id");
  }
  for (double b : {-1.0, 0.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    req = twoRobots(100, b);
    expectRefused(req, "robots[1].time_budget");
  }
  req = twoRobots(100, 100);
  req.robots[0].base_frame = "no_such_frame";
  expectRefused(req, "no_such_frame");
  req = twoRobots(100, 100);
  req.solver = "dp";
  expectRefused(req, "one robot only");
  req = twoRobots(100, 100);
  req.planning_timeout = -1;
  expectRefused(req, "planning_timeout");
  // A call refused while building (a start outside the map) leaves the mission in progress.
  ASSERT_TRUE(callTeam(twoRobots(100, 100)).success);
  req = twoRobots(100, 100);
  req.robots[1].id = "robot_9";
  req.robots[1].start.position.x = 1e6;  // outside the map
  const msgs::PlanTeam::Response outside = callTeam(req);
  EXPECT_FALSE(outside.success);
  EXPECT_NE(outside.message.find("robots[1]"), std::string::npos) << outside.message;
  msgs::RobotLost lost;
  lost.request.robot_id = "robot_1";
  lost.request.done = true;
  ASSERT_TRUE(ros::service::call(kPlanner + "/robot_lost", lost));
  EXPECT_TRUE(lost.response.success) << "the mission of robot_0 and robot_1 goes on: " << lost.response.message;
}

// Results of three robots, team calls and one-robot calls from several threads at once: no call
// hangs, and the last team plan is sound.
TEST(PlannerTeam, StressResultsAndCallsFromSeveralThreads) {
  reset();
  TeamPlans plans;
  ros::Publisher results = resultsPublisher();
  msgs::PlanTeam::Request req = twoRobots(200.0, 200.0);
  req.robots.push_back(robot("robot_2", 200.0));
  req.planning_timeout = 3.0;
  ASSERT_TRUE(callTeam(req).success);
  std::atomic<bool> stop{false};
  // Generous for a loaded machine: a call that takes this long is stuck, whatever the machine.
  constexpr double kHangS = 3.0 + 30.0;
  std::atomic<int> late{0}, calls{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng(static_cast<unsigned>(t + 1));
      const std::string id = "robot_" + std::to_string(t);
      while (!stop) {
        const msgs::TeamPlan now = plans.latest();
        for (std::size_t k = 0; k < now.robot_ids.size(); ++k)
          if (now.robot_ids[k] == id && !now.plans[k].viewpoints.empty())
            publishResult(results, id, now.plans[k].viewpoints.front(),
                          static_cast<std::uint8_t>(rng() % 3));  // IDENTIFIED, REJECTED or FAILED
        ros::WallDuration(0.05 + 0.01 * static_cast<double>(rng() % 20)).sleep();
      }
    });
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      while (!stop) {
        const ros::WallTime t0 = ros::WallTime::now();
        if (t == 0) {
          callTeam(req);
          if (calls % 10 == 9) reset();  // the objects come back: the results keep replanning
        } else {
          msgs::PlanSearch s;
          s.request.time_budget = 100;
          s.request.planning_timeout = 3.0;
          ros::service::call(kPlanner + "/plan_search", s);
        }
        ++calls;
        // A hang, not a measurement: the deadline's timing is bench/README.md's (node-team).
        if ((ros::WallTime::now() - t0).toSec() > kHangS) ++late;
        ros::WallDuration(0.1).sleep();  // a client calls again soon, not in a tight loop
      }
    });
  osp_test::expectNothingFor(15.0);
  stop = true;
  for (auto& th : threads) th.join();
  EXPECT_GT(calls.load(), 2);
  EXPECT_EQ(late.load(), 0) << "calls answered after " << kHangS << " s (planning_timeout 3 s): a hang";
  const msgs::PlanTeam::Response last = callTeam(req);
  EXPECT_TRUE(last.success) << last.message;
  expectSound(last.plan);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_team");
  ros::NodeHandle pnh("~");
  pnh.getParam("map_yaml", g_map_yaml);
  pnh.getParam("candidates_file", g_candidates_file);
  pnh.getParam("config", g_config);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  // robot_2's pose, next to the bag's robot, while g_broadcast_robot_2.
  tf2_ros::TransformBroadcaster tf;
  std::thread broadcaster([&] {
    const osp::CandidatesFile c = osp::readCandidatesFile(g_candidates_file);
    while (ros::ok()) {
      if (g_broadcast_robot_2) {
        geometry_msgs::TransformStamped t;
        t.header.stamp = ros::Time::now();
        t.header.frame_id = "map";
        t.child_frame_id = "robot_2/base_link";
        t.transform.translation.x = c.start.x + 0.3;
        t.transform.translation.y = c.start.y;
        t.transform.rotation.w = 1.0;
        tf.sendTransform(t);
      }
      ros::WallDuration(0.1).sleep();
    }
  });
  // Wait for the planner's map and candidates (a one-robot call stops saying "no map").
  waitFor(
      [] {
        msgs::PlanSearch s;
        s.request.time_budget = 1.0;
        return ros::service::call(kPlanner + "/plan_search", s) &&
               s.response.message.find("no map") == std::string::npos &&
               s.response.message.find("no candidates") == std::string::npos;
      },
      60.0);
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  broadcaster.join();
  return rc;
}
