// rostests of the whole mission (simulated time; every wait here is on the wall clock). Each
// .test file picks its case with --gtest_filter:
//   BagDriven...     the recorded camera bag into detector + planner: candidates near the world's
//                    true objects, a plan within the budget whose viewpoints see them
//   WholeMission...  the whole simulated mission, with the planner killed and respawned after the
//                    first observation: every target identified, no decoy identified
//   ATightBudget...  a budget for two or three viewpoints: executed <= budget
//   TinyBudget...    a budget too small for any viewpoint: an empty plan, the robot stays home
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <object_search_planner/ObservationResult.h>
#include <object_search_planner/PlanSearch.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "object_search_planner/sim/scene_renderer.h"
#include "ros_test_support.h"

namespace {

namespace msgs = ::object_search_planner;
using osp_test::waitFor;

std::string g_world, g_package, g_bag;
double g_budget = 0, g_timeout = 180, g_sensor_height = 0.3;

nlohmann::json waitForReport() {
  ros::NodeHandle nh;
  std::mutex m;
  std::string report;
  auto cb = boost::function<void(const std_msgs::String::ConstPtr&)>([&](const std_msgs::String::ConstPtr& s) {
    std::lock_guard<std::mutex> l(m);
    report = s->data;
  });
  ros::Subscriber sub = nh.subscribe<std_msgs::String>("/object_search_executor/report", 1, cb);
  const bool got = waitFor(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return !report.empty();
      },
      g_timeout);
  if (!got) return {};
  std::lock_guard<std::mutex> l(m);
  return nlohmann::json::parse(report);
}

const osp::SimObject* nearest(const osp::SimWorld& w, const std::string& label, double x, double y, double& d) {
  const osp::SimObject* best = nullptr;
  d = 1e9;
  for (const auto& o : w.objects)
    if (o.label == label && std::hypot(o.position.x - x, o.position.y - y) < d)
      d = std::hypot(o.position.x - x, o.position.y - y), best = &o;
  return best;
}

TEST(Mission, BagDrivenCandidatesAndPlan) {
  const osp::SimWorld world = osp::readSimWorld(g_world, g_package);
  ros::NodeHandle nh;
  std::mutex m;
  msgs::CandidateObjectArray last;
  auto cb = boost::function<void(const msgs::CandidateObjectArray::ConstPtr&)>(
      [&](const msgs::CandidateObjectArray::ConstPtr& c) {
        std::lock_guard<std::mutex> l(m);
        last = *c;
      });
  ros::Subscriber sub = nh.subscribe<msgs::CandidateObjectArray>("/candidates", 1, cb);
  // By the bag's last camera frame the look-around has shown every object in view: wait until
  // the detector has answered a frame of the bag's last 1.5 s (the detector stamps candidates
  // with their frame's stamp; the synchroniser may drop a final frame or two).
  ros::Time last_frame;
  {
    rosbag::Bag bag(g_bag);
    for (const rosbag::MessageInstance& mi : rosbag::View(bag, rosbag::TopicQuery("/camera/rgb/image_raw")))
      if (const auto img = mi.instantiate<sensor_msgs::Image>()) last_frame = std::max(last_frame, img->header.stamp);
  }
  ASSERT_FALSE(last_frame.isZero()) << g_bag << " has no /camera/rgb/image_raw";
  const bool bag_done = waitFor(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return !last.header.stamp.isZero() && last.header.stamp >= last_frame - ros::Duration(1.5);
      },
      90.0);
  msgs::CandidateObjectArray cands;
  {
    std::lock_guard<std::mutex> l(m);
    cands = last;
  }
  // Not an assertion of its own: a detector that skipped the last frames is judged by what it found.
  if (!bag_done)
    ADD_FAILURE() << "no candidates from the bag's last frames within 90 s (last at " << cands.header.stamp << ")";
  ASSERT_GE(cands.candidates.size(), 4u) << "too few candidates from the bag";
  std::map<std::string, const osp::SimObject*> truth_of;
  for (const auto& c : cands.candidates) {
    double d = 0;
    const osp::SimObject* o = nearest(world, c.label, c.position.x, c.position.y, d);
    ASSERT_NE(o, nullptr) << c.id;
    EXPECT_LT(d, 0.5) << c.id << " is " << d << " m from the nearest true " << c.label;
    truth_of[c.id] = o;
  }
  ASSERT_TRUE(ros::service::waitForService("/object_search_planner/plan_search", ros::Duration(30)));
  msgs::PlanSearch srv;
  srv.request.time_budget = g_budget;
  ASSERT_TRUE(ros::service::call("/object_search_planner/plan_search", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const auto& plan = srv.response.plan;
  ASSERT_FALSE(plan.viewpoints.empty());
  EXPECT_LE(plan.mission_time, g_budget + 1e-6);
  // The simulator's own geometry is the truth: from the viewpoint's eye, some ray to the true
  // object (its axis, either side of it, its top) must reach it before any wall or other object.
  const osp::SceneRenderer scene(world);
  for (const auto& v : plan.viewpoints) {
    ASSERT_TRUE(truth_of.count(v.object_id)) << v.object_id << " is not a candidate";
    const osp::SimObject& o = *truth_of[v.object_id];
    const osp::Point3 eye{v.pose.position.x, v.pose.position.y, g_sensor_height}, c = o.centre();
    const double bx = c.x - eye.x, by = c.y - eye.y, b = std::hypot(bx, by), side = 0.4 * o.size.x;
    bool seen = false;
    for (const osp::Point3& t :
         {c, osp::Point3{c.x - by / b * side, c.y + bx / b * side, c.z},
          osp::Point3{c.x + by / b * side, c.y - bx / b * side, c.z}, osp::Point3{c.x, c.y, c.z + 0.4 * o.size.z}}) {
      const auto hit = scene.cast(eye, {t.x - eye.x, t.y - eye.y, t.z - eye.z}, 1.01);
      seen = seen || (hit && hit->object >= 0 && world.objects[hit->object].id == o.id);
    }
    EXPECT_TRUE(seen) << v.object_id << ": its viewpoint does not see the true " << o.id;
    EXPECT_LT(b, 2.0);
  }
}

TEST(Mission, WholeMissionSurvivesAPlannerRestart) {
  const osp::SimWorld world = osp::readSimWorld(g_world, g_package);
  ros::NodeHandle nh;
  std::mutex m;
  int observations = 0;
  auto cb =
      boost::function<void(const msgs::ObservationResult::ConstPtr&)>([&](const msgs::ObservationResult::ConstPtr&) {
        std::lock_guard<std::mutex> l(m);
        ++observations;
      });
  ros::Subscriber sub = nh.subscribe<msgs::ObservationResult>("/observation_results", 10, cb);
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return observations > 0;
      },
      g_timeout))
      << "no observation";
  ASSERT_EQ(std::system("rosnode kill /object_search_planner >/dev/null 2>&1"), 0);
  ASSERT_TRUE(waitFor([] { return !ros::service::exists("/object_search_planner/plan_search", false); }, 10.0));
  EXPECT_TRUE(waitFor([] { return ros::service::exists("/object_search_planner/plan_search", false); }, 30.0))
      << "the planner did not come back";
  const nlohmann::json r = waitForReport();
  ASSERT_FALSE(r.is_null()) << "no mission report";
  EXPECT_TRUE(r["returned_home"].get<bool>());
  // Every target is reachable within this budget: each must be identified, no decoy may be.
  for (const auto& t : r["truth"]) {
    if (t["role"] == "target")
      EXPECT_EQ(t["result"], "identified") << t.dump();
    else
      EXPECT_NE(t["result"], "identified") << t.dump();
  }
  // The plans keep the budget (the final turn on the spot at home may run a little over).
  EXPECT_LE(r["time_used"].get<double>(), g_budget + 5.0);
  for (const auto& p : r["plans"]) EXPECT_LE(p["mission_time"].get<double>(), p["budget_left"].get<double>() + 1e-6);
  // Planned vs executed: one leg per observation (plus unreached viewpoints) and a drive home per
  // round; the legs and their replanning account for time_used.
  ASSERT_GE(r["legs"].size(), r["observations"].size() + 1);
  EXPECT_TRUE(r["legs"].back()["home"].get<bool>());
  double executed = 0;
  for (const auto& l : r["legs"]) {
    EXPECT_GE(l["executed"]["drive"].get<double>(), 0) << l.dump();
    EXPECT_GE(l["replan"].get<double>(), 0) << l.dump();
    if (!l["home"].get<bool>()) {
      EXPECT_GT(l["planned"]["drive"].get<double>(), 0) << l.dump();
    }
    executed += l["replan"].get<double>() + l["executed"]["total"].get<double>();
  }
  EXPECT_NEAR(executed, r["time_used"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(r["timing"]["executed"].get<double>(), r["time_used"].get<double>());
  EXPECT_EQ(r["timing"]["within_budget"].get<bool>(), r["time_used"].get<double>() <= g_budget);
}

// The budget is hard: the executed mission time (from the first plan request to home, the
// final turn included) never exceeds it, and no plan asked for more than was left.
TEST(Mission, ATightBudgetIsKept) {
  const nlohmann::json r = waitForReport();
  ASSERT_FALSE(r.is_null()) << "no mission report";
  EXPECT_TRUE(r["returned_home"].get<bool>());
  EXPECT_LE(r["time_used"].get<double>(), g_budget) << r["timing"].dump();
  EXPECT_TRUE(r["timing"]["within_budget"].get<bool>());
  for (const auto& p : r["plans"]) EXPECT_LE(p["mission_time"].get<double>(), p["budget_left"].get<double>() + 1e-6);
  EXPECT_FALSE(r["observations"].empty()) << "the budget fits at least one viewpoint";
}

TEST(Mission, TinyBudgetKeepsTheRobotHome) {
  const nlohmann::json r = waitForReport();
  ASSERT_FALSE(r.is_null()) << "no mission report";
  ASSERT_FALSE(r["plans"].empty());
  EXPECT_EQ(r["plans"][0]["viewpoints"], 0) << r["plans"][0].dump();
  EXPECT_TRUE(r["observations"].empty());
  EXPECT_LT(r["distance"].get<double>(), 0.05);
  EXPECT_TRUE(r["returned_home"].get<bool>());
}

// Three robots in one world (demo.launch robots:=3): every robot's report arrives, each kept its
// own budget and came home, no object was identified by two robots, and the team looked.
TEST(Mission, ATeamOfThreeKeepsEveryBudget) {
  ros::NodeHandle nh;
  const std::vector<std::string> ids{"robot_0", "robot_1", "robot_2"};
  std::mutex m;
  std::map<std::string, std::string> reports;
  std::vector<ros::Subscriber> subs;
  for (const std::string& id : ids)
    subs.push_back(nh.subscribe<std_msgs::String>(
        "/" + id + "/object_search_executor/report", 1,
        boost::function<void(const std_msgs::String::ConstPtr&)>([&, id](const std_msgs::String::ConstPtr& s) {
          std::lock_guard<std::mutex> l(m);
          reports[id] = s->data;
        })));
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return reports.size() == ids.size();
      },
      g_timeout))
      << "not every robot reported";
  std::map<std::string, std::string> identified_by;
  std::size_t looks = 0;
  for (const std::string& id : ids) {
    const nlohmann::json r = nlohmann::json::parse(reports[id]);
    EXPECT_TRUE(r["returned_home"].get<bool>()) << id;
    EXPECT_LE(r["time_used"].get<double>(), g_budget) << id << ": " << r["timing"].dump();
    for (const auto& p : r["plans"])
      EXPECT_LE(p["mission_time"].get<double>(), p["budget_left"].get<double>() + 1e-6) << id;
    for (const auto& o : r["observations"]) {
      ++looks;
      if (o["result"] != "identified") continue;
      const std::string object = o["object_id"].get<std::string>();
      EXPECT_FALSE(identified_by.count(object))
          << object << " identified by " << identified_by[object] << " and " << id;
      identified_by[object] = id;
    }
  }
  EXPECT_GT(looks, 0u) << "the team looked at something";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_mission");
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("world", g_world, "");
  pnh.param<std::string>("package", g_package, "");
  pnh.param<std::string>("bag", g_bag, "");
  pnh.param("budget", g_budget, 120.0);
  pnh.param("timeout", g_timeout, 180.0);
  pnh.param("sensor_height", g_sensor_height, 0.3);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
