// The motion-model seam and the team build (doc/DESIGN.md section 3a): a team of one built from
// a map is exactly the one-robot problem; each motion profile has its own times; bad robots are
// named.
#include <gtest/gtest.h>

#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/mapping/motion_model.h"
#include "object_search_planner/mapping/occupancy_grid.h"
#include "object_search_planner/mapping/viewpoint_generator.h"
#include "office_fixture.h"
#include "test_support.h"

namespace osp {
namespace {

RobotSpec robotAt(const std::string& id, const Pose2D& start, const ProblemBuildOptions& o) {
  RobotSpec r;
  r.id = id;
  r.budget = 100;
  r.start = start;
  r.speed = o.speed;
  r.angular_speed = o.angular_speed;
  return r;
}

TEST(MotionModel, TurnThenDriveTimesAndBadSpeeds) {
  const TurnThenDriveModel m(0.5, 2.0, 0.2);
  EXPECT_DOUBLE_EQ(m.legTime(3.0, 1.0), 6.5);
  EXPECT_DOUBLE_EQ(TurnThenDriveModel(1.0, 0.0, 0.0).legTime(2.0, 3.0), 2.0);  // turns free
  EXPECT_TRUE(test::throwsInputError([] { TurnThenDriveModel(0.0, 1.0, 0.1); }, {"speed"}));
  EXPECT_TRUE(test::throwsInputError([] { TurnThenDriveModel(1.0, -1.0, 0.1); }, {"angular_speed"}));
}

TEST(TeamBuild, ATeamOfOneIsTheOneRobotBuildWithAndWithoutHome) {
  const Office f;
  const ProblemBuilder builder(f.grid, f.world, f.options);
  for (const std::optional<Point2> home :
       {std::optional<Point2>{}, std::optional<Point2>{Point2{f.candidates.start.x + 0.3, f.candidates.start.y}}}) {
    ProblemBuildReport one_report, team_report;
    const SearchProblem one = builder.build(f.candidates.start, f.candidates.candidates, home, one_report);
    RobotSpec r = robotAt("r0", f.candidates.start, f.options);
    if (home) r.home = Pose2D{home->x, home->y, 0.0};
    const TeamProblem team = builder.buildTeam({r}, f.candidates.candidates, {}, team_report);
    ASSERT_EQ(team.numObjects(), one.numObjects());
    ASSERT_EQ(team.numNodes(), one.numNodes());
    EXPECT_EQ(team.robotProblem(0).travelMatrix(), one.travelMatrix()) << "bit for bit";
    for (std::size_t i = 0; i < one.numObjects(); ++i) EXPECT_EQ(team.objects[i].id, one.objects[i].id);
  }
}

TEST(TeamBuild, EachProfileHasItsOwnTimesAndRobotsOfOneProfileShareThem) {
  const Office f;
  const ProblemBuilder builder(f.grid, f.world, f.options);
  const Pose2D s = f.candidates.start;
  RobotSpec a = robotAt("a", s, f.options), b = robotAt("b", s, f.options), c = robotAt("c", s, f.options);
  c.speed = 2 * a.speed;
  c.angular_speed = 2 * a.angular_speed;
  ProblemBuildReport report;
  const TeamProblem team = builder.buildTeam({a, b, c}, f.candidates.candidates, {}, report);
  ASSERT_EQ(team.profiles.size(), 2u);
  EXPECT_EQ(team.robot_travel[0].profile, team.robot_travel[1].profile);
  const std::size_t n = team.numNodes();
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t w = 0; w < n; ++w) {
      EXPECT_EQ(team.travel(0, u, w), team.travel(1, u, w));
      EXPECT_NEAR(team.travel(2, u, w), team.travel(0, u, w) / 2, 1e-9 * (1 + team.travel(0, u, w)));
    }
  // A named model replaces turn-then-drive for its profile.
  RobotSpec d = robotAt("d", s, f.options);
  d.motion_profile = "slow_base";
  const auto slow = std::make_shared<TurnThenDriveModel>(f.options.speed / 4, f.options.angular_speed / 4, 0.1);
  const TeamProblem with_model = builder.buildTeam({a, d}, f.candidates.candidates, {{"slow_base", slow}}, report);
  EXPECT_NEAR(with_model.travel(1, 0, 1), 4 * with_model.travel(0, 0, 1), 1e-9 * (1 + with_model.travel(1, 0, 1)));
}

TEST(TeamBuild, BadRobotsAreNamed) {
  const Office f;
  const ProblemBuilder builder(f.grid, f.world, f.options);
  ProblemBuildReport report;
  RobotSpec a = robotAt("a", f.candidates.start, f.options), b = a;
  b.id = "b";
  b.start = {1e6, 0, 0};
  EXPECT_TRUE(test::throwsInputError(
      [&] {
        builder.buildTeam({a, b}, f.candidates.candidates, {}, report);
      },
      {"robots[1].start", "outside the map"}));
  b.start = f.candidates.start;
  b.speed = -1;
  EXPECT_TRUE(test::throwsInputError(
      [&] {
        builder.buildTeam({a, b}, f.candidates.candidates, {}, report);
      },
      {"robots[1].speed"}));
  b.speed = 1;
  b.motion_profile = "wide";
  const auto wide = std::make_shared<TurnThenDriveModel>(1.0, 1.0, 1.5);
  EXPECT_TRUE(test::throwsInputError(
      [&] {
        builder.buildTeam({a, b}, f.candidates.candidates, {{"wide", wide}}, report);
      },
      {"robots[1]: footprint radius", "robot_radius"}));
  EXPECT_TRUE(test::throwsInputError([&] { builder.buildTeam({}, f.candidates.candidates, {}, report); },
                                     {"robots: at least one"}));
}

}  // namespace
}  // namespace osp
