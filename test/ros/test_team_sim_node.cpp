// rostests of the team's simulator side (issue 24), every wait on the wall clock:
//   TeamSim.*     the simulator with ~robots [robot_0, robot_1]: per-robot tf and camera topics,
//                 a goal to robot_1 moves robot_1 only, goals to both robots drive concurrently
//   TeamFusion.*  the fusion node merges two robots' candidate sets into one with stable ids
//   TeamLaunch.*  launch/team_robot.launch wiring: per-robot detectors feed the fused set,
//                 per-robot identifiers serve their namespaced identify
#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <map>
#include <memory>

#include "object_search_planner/sim/sim_robots.h"
#include "object_search_planner/sim/sim_world.h"
#include "ros_test_support.h"

namespace {

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
using CandidatesMsg = object_search_planner::CandidateObjectArray;

std::string g_world, g_package;
std::vector<std::string> g_robots;

struct Seen {
  int images = 0, depths = 0, infos = 0;
  std::string image_frame;
};

osp::Pose2D poseOf(tf2_ros::Buffer& tf, const std::string& frame) {
  const auto t = tf.lookupTransform("map", frame, ros::Time(0));
  return {t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
}

double moved(const osp::Pose2D& a, const osp::Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }

move_base_msgs::MoveBaseGoal goalAt(const osp::Pose2D& p) {
  move_base_msgs::MoveBaseGoal g;
  g.target_pose.header.frame_id = "map";
  g.target_pose.pose.position.x = p.x, g.target_pose.pose.position.y = p.y;
  g.target_pose.pose.orientation.z = std::sin(p.yaw / 2), g.target_pose.pose.orientation.w = std::cos(p.yaw / 2);
  return g;
}

// A free pose 0.8 m from both robots' starts: the next start spreadStarts would give a third.
osp::Pose2D freePose() {
  const osp::SimWorld w = osp::readSimWorld(g_world, g_package);
  const auto t = osp::traversableMask(w.grid, osp::TraversabilityOptions{});
  return osp::spreadStarts(w.grid, t, w.start, 3, 0.8)[2];
}

}  // namespace

TEST(TeamSim, EachRobotHasItsFramesAndCameraTopics) {
  ASSERT_EQ(g_robots.size(), 2u);
  ros::NodeHandle nh;
  std::map<std::string, osp_test::Shared<Seen>> seen;
  std::vector<ros::Subscriber> subs;
  for (const auto& id : g_robots) {
    auto* s = &seen[id];
    subs.push_back(nh.subscribe<sensor_msgs::Image>(
        "/" + id + "/camera/rgb/image_raw", 2, [s](const sensor_msgs::Image::ConstPtr& m) {
          s->update([&](Seen& v) { ++v.images, v.image_frame = m->header.frame_id; });
        }));
    subs.push_back(nh.subscribe<sensor_msgs::Image>(
        "/" + id + "/camera/depth/image_raw", 2,
        [s](const sensor_msgs::Image::ConstPtr&) { s->update([](Seen& v) { ++v.depths; }); }));
    subs.push_back(nh.subscribe<sensor_msgs::CameraInfo>(
        "/" + id + "/camera/rgb/camera_info", 2,
        [s](const sensor_msgs::CameraInfo::ConstPtr&) { s->update([](Seen& v) { ++v.infos; }); }));
  }
  for (const auto& id : g_robots) {
    ASSERT_TRUE(osp_test::waitFor(
        [&] {
          const Seen v = seen[id].get();
          return v.images >= 2 && v.depths >= 2 && v.infos >= 2;
        },
        60.0))
        << id << ": no camera frames";
    EXPECT_EQ(seen[id].get().image_frame, id + "/camera");
  }
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  for (const auto& id : g_robots)
    ASSERT_TRUE(osp_test::waitFor([&] { return tf.canTransform("map", id + "/camera", ros::Time(0)); }, 30.0))
        << "no tf map -> " << id << "/camera";
  // No robot of a team publishes the single robot's unprefixed frame.
  EXPECT_FALSE(tf.canTransform("map", "base_link", ros::Time(0)));
  EXPECT_GE(moved(poseOf(tf, "robot_0/base_link"), poseOf(tf, "robot_1/base_link")), 0.8 - 1e-6);
}

TEST(TeamSim, AGoalToOneRobotMovesItAloneAndTwoGoalsRunConcurrently) {
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  for (const auto& id : g_robots)
    ASSERT_TRUE(osp_test::waitFor([&] { return tf.canTransform("map", id + "/base_link", ros::Time(0)); }, 30.0));
  MoveBaseClient mb0("/robot_0/move_base", true), mb1("/robot_1/move_base", true);
  ASSERT_TRUE(mb0.waitForServer(ros::Duration(30.0)));
  ASSERT_TRUE(mb1.waitForServer(ros::Duration(30.0)));
  const osp::Pose2D start0 = poseOf(tf, "robot_0/base_link"), start1 = poseOf(tf, "robot_1/base_link");
  const osp::Pose2D free = freePose();

  // robot_1 alone to the free pose: it gets there, robot_0 does not budge.
  mb1.sendGoal(goalAt(free));
  ASSERT_TRUE(mb1.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(mb1.getState(), actionlib::SimpleClientGoalState::SUCCEEDED);
  ASSERT_TRUE(osp_test::waitFor([&] { return moved(poseOf(tf, "robot_1/base_link"), free) < 0.05; }, 10.0));
  EXPECT_LT(moved(poseOf(tf, "robot_0/base_link"), start0), 1e-6);
  EXPECT_NEAR(poseOf(tf, "robot_0/base_link").yaw, start0.yaw, 1e-6);

  // Both at once, robot_0 to where robot_1 started and robot_1 back to robot_0's start (they
  // pass through each other: robots do not collide). A server that ran one goal after the other
  // would never have both robots away from their starts with both goals active.
  const osp::Pose2D at0 = poseOf(tf, "robot_0/base_link"), at1 = poseOf(tf, "robot_1/base_link");
  mb0.sendGoal(goalAt(start1));
  mb1.sendGoal(goalAt(start0));
  const auto active = [](MoveBaseClient& c) {
    return c.getState() == actionlib::SimpleClientGoalState::ACTIVE ||
           c.getState() == actionlib::SimpleClientGoalState::PENDING;
  };
  bool both_moving = false;
  ASSERT_TRUE(osp_test::waitFor(
      [&] {
        if (!active(mb0) || !active(mb1)) return true;  // one finished: stop looking
        both_moving =
            moved(poseOf(tf, "robot_0/base_link"), at0) > 0.05 && moved(poseOf(tf, "robot_1/base_link"), at1) > 0.05;
        return both_moving;
      },
      60.0));
  EXPECT_TRUE(both_moving) << "the two robots did not drive at the same time";
  ASSERT_TRUE(mb0.waitForResult(ros::Duration(60.0)));
  ASSERT_TRUE(mb1.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(mb0.getState(), actionlib::SimpleClientGoalState::SUCCEEDED);
  EXPECT_EQ(mb1.getState(), actionlib::SimpleClientGoalState::SUCCEEDED);
  EXPECT_TRUE(osp_test::waitFor(
      [&] {
        return moved(poseOf(tf, "robot_0/base_link"), start1) < 0.05 &&
               moved(poseOf(tf, "robot_1/base_link"), start0) < 0.05;
      },
      10.0));
}

namespace {

object_search_planner::CandidateObject cand(const std::string& id, const std::string& label, double x, double y) {
  object_search_planner::CandidateObject c;
  c.id = id, c.label = label, c.position.x = x, c.position.y = y, c.position.z = 0.4, c.score = 0.5, c.reward = 1;
  return c;
}

}  // namespace

TEST(TeamFusion, MergesTwoRobotsCandidatesWithStableIds) {
  ros::NodeHandle nh;
  osp_test::Shared<CandidatesMsg::ConstPtr> last;
  ros::Subscriber sub =
      nh.subscribe<CandidatesMsg>("/candidates", 5, [&last](const CandidatesMsg::ConstPtr& m) { last.set(m); });
  ros::Publisher p0 = nh.advertise<CandidatesMsg>("/test_fusion/robot_0", 1, true),
                 p1 = nh.advertise<CandidatesMsg>("/test_fusion/robot_1", 1, true);
  ASSERT_TRUE(osp_test::waitFor([&] { return p0.getNumSubscribers() > 0 && p1.getNumSubscribers() > 0; }, 30.0));
  CandidatesMsg a, b;
  a.header.frame_id = b.header.frame_id = "map";
  a.candidates = {cand("red_cup_1", "red_cup", 1.0, 1.0)};
  p0.publish(a);
  ASSERT_TRUE(osp_test::waitFor([&] { return last.get() && last.get()->candidates.size() == 1; }, 30.0));
  // robot_1 names the same cup red_cup_1 too, and another one red_cup_2.
  b.candidates = {cand("red_cup_1", "red_cup", 1.2, 1.0), cand("red_cup_2", "red_cup", 4.0, 2.0)};
  p1.publish(b);
  ASSERT_TRUE(osp_test::waitFor([&] { return last.get()->candidates.size() == 2; }, 30.0));
  const auto m = last.get();
  EXPECT_EQ(m->header.frame_id, "map");
  EXPECT_EQ(m->candidates[0].id, "red_cup_1");
  EXPECT_NEAR(m->candidates[0].position.x, 1.1, 1e-6);
  EXPECT_EQ(m->candidates[1].id, "red_cup_2");
  EXPECT_NEAR(m->candidates[1].position.x, 4.0, 1e-6);
  // A set in another frame is dropped, not merged.
  CandidatesMsg odd = a;
  odd.header.frame_id = "robot_0/odom";
  odd.candidates = {cand("green_tin_1", "green_tin", 7.0, 7.0)};
  p0.publish(odd);
  a.candidates.push_back(cand("green_tin_1", "green_tin", 3.0, 3.0));
  p0.publish(a);
  ASSERT_TRUE(osp_test::waitFor([&] { return last.get()->candidates.size() == 3; }, 30.0));
  EXPECT_EQ(last.get()->candidates[2].id, "green_tin_1");
  EXPECT_NEAR(last.get()->candidates[2].position.x, 3.0, 1e-6);
}

TEST(TeamLaunch, PerRobotDetectorsFeedOneFusedSetAndIdentifiersServeTheirNamespace) {
  ros::NodeHandle nh;
  std::map<std::string, osp_test::Shared<int>> count;  // candidates in a robot's latest set, -1: none yet
  std::vector<ros::Subscriber> subs;
  for (const auto& id : g_robots) {
    auto* c = &count[id];
    c->set(-1);
    subs.push_back(nh.subscribe<CandidatesMsg>("/" + id + "/candidates", 5, [c](const CandidatesMsg::ConstPtr& m) {
      c->set(static_cast<int>(m->candidates.size()));
    }));
  }
  osp_test::Shared<CandidatesMsg::ConstPtr> fused;
  ros::Subscriber sub =
      nh.subscribe<CandidatesMsg>("/candidates", 5, [&fused](const CandidatesMsg::ConstPtr& m) { fused.set(m); });
  for (const auto& id : g_robots) {
    EXPECT_TRUE(osp_test::waitFor([&] { return count[id].get() >= 0; }, 60.0))
        << id << ": its detector publishes nothing";
    EXPECT_TRUE(ros::service::waitForService("/" + id + "/object_search_identifier/identify", ros::Duration(30.0)))
        << id;
  }
  ASSERT_TRUE(osp_test::waitFor([&] { return fused.get() != nullptr; }, 60.0)) << "no fused /candidates";
  EXPECT_EQ(fused.get()->header.frame_id, "map");
  // The fused set holds every robot's candidates (merged, never dropped): never fewer than any
  // one robot's own set once the fusion node has seen it.
  for (const auto& id : g_robots)
    EXPECT_TRUE(osp_test::waitFor(
        [&] { return fused.get() && static_cast<int>(fused.get()->candidates.size()) >= count[id].get(); }, 30.0))
        << id;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_team_sim");
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("world", g_world, "");
  pnh.param<std::string>("package", g_package, "");
  pnh.param("robots", g_robots, std::vector<std::string>{"robot_0", "robot_1"});
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
