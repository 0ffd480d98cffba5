// The team model (doc/DESIGN.md section 3a): a team of one is the one-robot problem, the team
// evaluation against evaluatePlan, and the team rules.
#include <gtest/gtest.h>

#include <random>

#include "object_search_planner/core/solvers/team_solver.h"
#include "object_search_planner/core/team.h"
#include "object_search_planner/io/top_format.h"
#include "test_support.h"

namespace osp {
namespace {

TEST(Team, TeamOfOneIsTheOneRobotProblem) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const SearchProblem p = test::randomProblem(rng);
    const TeamProblem team = teamOfOne(p, 10.0);
    validateTeamProblem(team);
    const SearchProblem back = team.robotProblem(0);
    ASSERT_EQ(back.numNodes(), p.numNodes());
    EXPECT_EQ(back.travelMatrix(), p.travelMatrix());
    // Any plan: the team's evaluation equals the one-robot one.
    Plan plan;
    for (std::size_t i = 0; i < p.numObjects(); i += 2) plan.steps.push_back({static_cast<int>(i), 0});
    const PlanEvaluation one = evaluatePlan(p, plan);
    const TeamPlanEvaluation ev = evaluateTeamPlan(team, TeamPlan{{plan}});
    ASSERT_TRUE(ev.valid) << ev.error;
    EXPECT_DOUBLE_EQ(ev.reward, one.reward);
    EXPECT_DOUBLE_EQ(ev.mission_time, one.mission_time);
    EXPECT_DOUBLE_EQ(ev.makespan, one.mission_time);
    EXPECT_EQ(ev.robots[0].arrival, one.arrival);
  }
}

TEST(Team, EvaluationSumsToursAndRefusesAnObjectTwice) {
  std::mt19937 rng(3);
  test::RandomSpec spec;
  spec.max_objects = 6;
  SearchProblem p;
  do p = test::randomProblem(rng, spec);
  while (p.numObjects() < 3);
  const TeamProblem team = identicalRobots(p, 2, 5.0);
  const TeamPlan plan{{Plan{{{0, 0}}}, Plan{{{1, 0}, {2, 0}}}}};
  const TeamPlanEvaluation ev = evaluateTeamPlan(team, plan);
  ASSERT_TRUE(ev.valid) << ev.error;
  const PlanEvaluation a = evaluatePlan(p, plan.tours[0]), b = evaluatePlan(p, plan.tours[1]);
  EXPECT_DOUBLE_EQ(ev.reward, a.reward + b.reward);
  EXPECT_DOUBLE_EQ(ev.mission_time, a.mission_time + b.mission_time);
  EXPECT_DOUBLE_EQ(ev.makespan, std::max(a.mission_time, b.mission_time));
  const TeamPlan twice{{Plan{{{0, 0}}}, Plan{{{0, 0}}}}};
  const TeamPlanEvaluation bad = evaluateTeamPlan(team, twice);
  EXPECT_FALSE(bad.valid);
  EXPECT_NE(bad.error.find("already visited by robot 'robot_0'"), std::string::npos) << bad.error;
  EXPECT_FALSE(evaluateTeamPlan(team, TeamPlan{{Plan{}}}).valid);  // one tour for two robots
}

TEST(Team, EuclideanProfilesGiveEachRobotItsStartHomeAndSpeed) {
  TeamProblem t;
  t.objects = {{"a", 1.0, {{{3, 4, 0}, 0.0, 1.0}}}, {"b", 2.0, {{{6, 8, 0}, 1.0, 0.5}}}};
  RobotSpec r0{"slow", 100, {0, 0, 0}, std::nullopt, 1.0, 0.0, "slow"};
  RobotSpec r1{"fast", 100, {0, 0, 0}, Pose2D{6, 0, 0}, 2.0, 0.0, "fast"};
  t.robots = {r0, r1};
  t.finalize();
  validateTeamProblem(t);
  ASSERT_EQ(t.profiles.size(), 2u);
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 1), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 0, 1), 2.5);
  EXPECT_DOUBLE_EQ(t.travel(1, 2, 0), 4.0);  // (6,8) to home (6,0) at 2 m/s
  EXPECT_DOUBLE_EQ(t.travel(0, 1, 2), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 0, 0), 3.0);
}

TEST(Team, BadTeamsAreRefusedNamingTheField) {
  std::mt19937 rng(1);
  const SearchProblem p = test::randomProblem(rng);
  TeamProblem t = identicalRobots(p, 2, 5.0);
  t.robots[1].id = "robot_0";
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots[1].id: duplicate robot id"}));
  t.robots[1].id = "";
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots[1].id: must be a non-empty string"}));
  t.robots[1].id = "b";
  t.robots[1].budget = -1;
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots[1].budget"}));
  t.robots.clear();
  t.robot_travel.clear();
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots: at least one robot"}));
  EXPECT_TRUE(test::throwsInputError([&] { identicalRobots(p, 0, 1.0); }, {"robots: must be at least 1"}));
}

TEST(TopFormat, ReadsPointsAsObjectsWithStartAndHome) {
  const TeamProblem t = parseTop("n 4\nm 2\ntmax 10.5\n0 0 0\n3 4 7\n1 1 0\n6 0 0\n", "t.txt");
  validateTeamProblem(t);
  ASSERT_EQ(t.numObjects(), 1u);  // the score-0 point adds nothing
  EXPECT_EQ(t.objects[0].reward, 7);
  ASSERT_EQ(t.numRobots(), 2u);
  EXPECT_EQ(t.robots[1].budget, 10.5);
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 1), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 1, 0), 5.0);  // (3,4) to the end (6,0)
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 0), 6.0);
}

TEST(TopFormat, MalformedFilesNameTheLineAndField) {
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm 2\ntmax 5\n0 0 0\n1 1 1\n", "a.txt"); },
                                     {"a.txt:5: n: the file has 2 points, n says 3"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 2\nm 2\ntmax 5\n0 0 0\n1 1 1\n2 2 0\n", "b.txt"); },
                                     {"b.txt:6: n: the file has more than n = 2 points"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm x\n", "c.txt"); }, {"c.txt:2: m: expected a number"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm 0\ntmax 5\n", "d.txt"); }, {"d.txt:2: m: expected an integer in [1"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm 1\ntmax 5\n0 0 0\n1 nan 1\n2 2 0\n", "e.txt"); },
                                     {"e.txt:5: point 2.y"}));
}

TEST(TopFormat, ReadsEveryBenchmarkFileAndItsBestKnownRow) {
  const std::string dir = test::sharedDir() + "/benchmarks/top";
  const auto best = readTopBestKnownCsv(dir + "/best_known.csv");
  ASSERT_EQ(best.size(), 60u);
  int proven = 0;
  for (const auto& [file, row] : best) {
    const TeamProblem t = readTop(dir + "/instances/" + file);
    validateTeamProblem(t);
    EXPECT_GE(t.numRobots(), 2u);
    EXPECT_LE(t.numObjects(), 98u);
    if (!row.proven) continue;
    ++proven;
    EXPECT_GE(*row.best, row.chao1996) << file;
  }
  EXPECT_EQ(proven, 46);
}

}  // namespace
}  // namespace osp
