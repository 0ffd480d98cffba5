// The team's simulator and perception pieces, ROS-free: start poses spread around the world's
// start, the kinematic drive, and merging several detectors' candidate sets into one.
#include <gtest/gtest.h>

#include <cmath>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/perception/candidate_fusion.h"
#include "object_search_planner/sim/sim_robots.h"
#include "object_search_planner/sim/sim_world.h"

using namespace osp;

namespace {

// width x height cells of 0.1 m, free inside a one-cell wall ring.
OccupancyGrid room(int width, int height) {
  OccupancyGrid g;
  g.width = width, g.height = height, g.resolution = 0.1;
  g.data.assign(static_cast<std::size_t>(width) * height, 0);
  for (int x = 0; x < width; ++x) g.data[x] = g.data[(height - 1) * width + x] = 100;
  for (int y = 0; y < height; ++y) g.data[y * width] = g.data[y * width + width - 1] = 100;
  return g;
}

std::vector<std::uint8_t> mask(const OccupancyGrid& g) { return traversableMask(g, TraversabilityOptions{}); }

bool traversableAt(const OccupancyGrid& g, const std::vector<std::uint8_t>& t, const Pose2D& p) {
  Cell c;
  return g.worldToCell(p.x, p.y, c) && t[static_cast<std::size_t>(c.y) * g.width + c.x];
}

FusedCandidate cand(const std::string& id, const std::string& label, double x, double y, double score = 0.5) {
  FusedCandidate c;
  c.id = id, c.label = label, c.position = {x, y, 0.5}, c.score = score;
  return c;
}

}  // namespace

TEST(SpreadStarts, FirstIsTheStartOthersApartTraversableAndDeterministic) {
  const OccupancyGrid g = room(60, 40);
  const auto t = mask(g);
  const Pose2D start{3.0, 2.0, 0.7};
  const auto s = spreadStarts(g, t, start, 5, 0.8);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_DOUBLE_EQ(s[0].x, 3.0);
  EXPECT_DOUBLE_EQ(s[0].y, 2.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(traversableAt(g, t, s[i])) << i;
    EXPECT_DOUBLE_EQ(s[i].yaw, 0.7) << i;
    EXPECT_LT(std::hypot(s[i].x - 3.0, s[i].y - 2.0), 2.5) << i;  // near the start, not anywhere
    for (std::size_t k = 0; k < i; ++k) EXPECT_GE(std::hypot(s[i].x - s[k].x, s[i].y - s[k].y), 0.8) << i << k;
  }
  const auto again = spreadStarts(g, t, start, 5, 0.8);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(again[i].x, s[i].x);
    EXPECT_EQ(again[i].y, s[i].y);
  }
}

TEST(SpreadStarts, OnlyReachableCellsAndClearErrors) {
  OccupancyGrid g = room(60, 40);
  for (int y = 0; y < 40; ++y) g.data[y * 60 + 20] = 100;  // a wall: x >= 2.1 m is unreachable from x < 2
  const auto t = mask(g);
  const Pose2D start{1.0, 2.0, 0.0};
  const auto s = spreadStarts(g, t, start, 3, 0.5);
  for (const auto& p : s) EXPECT_LT(p.x, 2.0);
  // The left part is 1.5 x 3.5 m of free centres: it cannot hold 40 robots 0.5 m apart.
  EXPECT_THROW(spreadStarts(g, t, start, 40, 0.5), InputError);
  EXPECT_THROW(spreadStarts(g, t, {-5, 0, 0}, 2, 0.5), InputError);
  EXPECT_THROW(spreadStarts(g, t, start, 0, 0.5), InputError);
  EXPECT_THROW(spreadStarts(g, t, start, 2, std::nan("")), InputError);
  EXPECT_EQ(spreadStarts(g, t, start, 1, 0.5).size(), 1u);
}

TEST(SpreadStarts, FitsFiveRobotsInTheOfficeWorld) {
  const std::string package = std::string(OSP_CONFIG_DIR) + "/..";
  const SimWorld w = readSimWorld(std::string(OSP_CONFIG_DIR) + "/worlds/office.yaml", package);
  const auto t = traversableMask(w.grid, TraversabilityOptions{});
  const auto s = spreadStarts(w.grid, t, w.start, 5, 0.8);
  ASSERT_EQ(s.size(), 5u);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_TRUE(traversableAt(w.grid, t, s[i])) << i;
}

TEST(KinematicDrive, DrivesTheWaypointsThenTurnsToTheGoalYaw) {
  KinematicDrive d({0, 0, 0}, 0.5, 1.5);
  EXPECT_FALSE(d.moving());
  d.advance(1.0);  // no drive: stays
  EXPECT_EQ(d.pose().x, 0.0);
  d.drive({{1.0, 0.0}}, M_PI / 2);
  d.advance(1.0);
  EXPECT_NEAR(d.pose().x, 0.5, 1e-9);
  EXPECT_TRUE(d.moving());
  EXPECT_FALSE(d.arrived());
  d.advance(1.0 + (M_PI / 2) / 1.5 + 1e-6);  // the rest of the way and the turn
  EXPECT_NEAR(d.pose().x, 1.0, 1e-9);
  EXPECT_NEAR(d.pose().yaw, M_PI / 2, 1e-6);
  EXPECT_TRUE(d.arrived());
  EXPECT_FALSE(d.moving());
  d.drive({{1.0, 2.0}}, 0.0);
  d.advance(0.5);
  d.stop();
  const Pose2D p = d.pose();
  d.advance(1.0);
  EXPECT_EQ(d.pose().y, p.y);
  EXPECT_FALSE(d.arrived());
}

TEST(CandidateMerger, TwoDetectorsSeeingOneObjectGiveOneCandidate) {
  CandidateMerger m(0.4);
  m.update("/robot_0/candidates", {cand("red_cup_1", "red_cup", 1.0, 1.0), cand("red_cup_2", "red_cup", 5.0, 1.0)});
  // robot_1 calls the cup at 5 m its red_cup_1, and sees a tin the other did not.
  m.update("/robot_1/candidates", {cand("red_cup_1", "red_cup", 5.2, 1.0), cand("green_tin_1", "green_tin", 1.0, 1.0)});
  const auto out = m.merged();
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].id, "red_cup_1");
  EXPECT_EQ(out[1].id, "red_cup_2");
  EXPECT_NEAR(out[1].position.x, 5.1, 1e-12);  // both robots' positions, equal weights
  EXPECT_EQ(out[1].hits, 2);
  EXPECT_EQ(out[2].id, "green_tin_1");
  EXPECT_EQ(m.idOf("/robot_1/candidates", "red_cup_1"), "red_cup_2");
  EXPECT_EQ(m.idOf("/robot_0/candidates", "red_cup_1"), "red_cup_1");
  EXPECT_EQ(m.idOf("/robot_2/candidates", "red_cup_1"), "");
}

TEST(CandidateMerger, IdsStayStableAsDetectionsMoveAndArrive) {
  CandidateMerger m(0.4);
  m.update("a", {cand("mug_1", "mug", 1.0, 1.0)});
  m.update("b", {cand("mug_1", "mug", 3.0, 1.0)});
  ASSERT_EQ(m.merged().size(), 2u);
  // Both drift towards each other: the ids stay, nothing merges afterwards.
  m.update("a", {cand("mug_1", "mug", 1.3, 1.0), cand("mug_2", "mug", 8.0, 8.0)});
  m.update("b", {cand("mug_1", "mug", 2.7, 1.0)});
  const auto out = m.merged();
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].id, "mug_1");
  EXPECT_NEAR(out[0].position.x, 1.3, 1e-12);
  EXPECT_EQ(out[1].id, "mug_2");
  EXPECT_NEAR(out[1].position.x, 2.7, 1e-12);
  EXPECT_EQ(out[2].id, "mug_3");
  // A source's own two candidates never share a merged one, however close.
  m.update("c", {cand("mug_1", "mug", 8.0, 8.1), cand("mug_2", "mug", 8.1, 8.0)});
  EXPECT_EQ(m.idOf("c", "mug_1"), "mug_3");
  EXPECT_EQ(m.idOf("c", "mug_2"), "mug_4");
}

TEST(CandidateMerger, ARestartedDetectorReusingAnIdFarAwayFoundsANewCandidate) {
  CandidateMerger m(0.4);
  m.update("a", {cand("mug_1", "mug", 1.0, 1.0)});
  m.update("a", {cand("mug_1", "mug", 6.0, 1.0)});  // restarted: mug_1 is now another object
  const auto out = m.merged();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].position.x, 1.0, 1e-12);  // the old one keeps its last position
  EXPECT_EQ(out[1].id, "mug_2");
  EXPECT_NEAR(out[1].position.x, 6.0, 1e-12);
  EXPECT_EQ(m.idOf("a", "mug_1"), "mug_2");
}

TEST(CandidateMerger, ScoresAreHitWeightedAndRewardIsTheMaximum) {
  CandidateMerger m(0.4);
  FusedCandidate a = cand("x_1", "x", 1.0, 1.0, 0.2), b = cand("x_1", "x", 1.3, 1.0, 0.8);
  a.hits = 3, b.hits = 1, b.reward = 4.0;
  m.update("a", {a});
  m.update("b", {b});
  const auto out = m.merged();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].score, (3 * 0.2 + 0.8) / 4, 1e-12);
  EXPECT_NEAR(out[0].position.x, (3 * 1.0 + 1.3) / 4, 1e-12);
  EXPECT_EQ(out[0].hits, 4);
  EXPECT_EQ(out[0].reward, 4.0);
}
