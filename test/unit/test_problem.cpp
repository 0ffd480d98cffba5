#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/problem.h"
#include "test_support.h"

using namespace osp;

namespace {

// Start + object a (2 viewpoints) + object b (1 viewpoint); asymmetric matrix.
SearchProblem handMade() {
  SearchProblem p;
  p.start = {0, 0, 0};
  p.objects = {{"a", 2.0, {{{1, 0, 0}, 1.0, 0.5}, {{0, 1, 0}, 0.0, 1.0}}}, {"b", 1.0, {{{2, 2, 0}, 3.0, 0.8}}}};
  p.travelMatrix() = {
      0, 1, 2, 5,  //
      4, 0, 9, 2,  //
      2, 9, 0, 1,  //
      7, 3, 6, 0,
  };
  p.finalize();
  return p;
}

}  // namespace

TEST(Problem, NodeIndexing) {
  const SearchProblem p = handMade();
  EXPECT_EQ(p.numNodes(), 4u);
  EXPECT_EQ(p.numViewpoints(), 3u);
  EXPECT_EQ(p.node(0, 1), 2);
  EXPECT_EQ(p.node(1, 0), 3);
  EXPECT_EQ(p.objectOf(0), -1);
  EXPECT_EQ(p.objectOf(2), 0);
  EXPECT_EQ(p.viewpointIndexOf(2), 1);
  EXPECT_DOUBLE_EQ(p.nodeReward(1), 1.0);
  EXPECT_DOUBLE_EQ(p.nodeReward(3), 0.8);
  EXPECT_FALSE(p.isSymmetric());
  EXPECT_DOUBLE_EQ(p.maxReward(), 2.0 + 0.8);
}

TEST(Problem, EvaluateFollowsTheDefinition) {
  const SearchProblem p = handMade();
  // start -> a.vp0 (1) observe 1 -> b.vp0 (2) observe 3 -> start (7): T = 1+1+2+3+7 = 14
  const PlanEvaluation ev = evaluatePlan(p, Plan{{{0, 0}, {1, 0}}});
  ASSERT_TRUE(ev.valid) << ev.error;
  EXPECT_DOUBLE_EQ(ev.mission_time, 14.0);
  EXPECT_DOUBLE_EQ(ev.reward, 2.0 * 0.5 + 1.0 * 0.8);
  EXPECT_EQ(ev.arrival, (std::vector<double>{1.0, 4.0}));
  EXPECT_EQ(ev.departure, (std::vector<double>{2.0, 7.0}));
  // The reverse order uses the other direction of each arc: 5 + 3 + 3 + 1 + 4 = 16.
  EXPECT_DOUBLE_EQ(evaluatePlan(p, Plan{{{1, 0}, {0, 0}}}).mission_time, 16.0);
}

TEST(Problem, EmptyPlanTakesNoTime) {
  const PlanEvaluation ev = evaluatePlan(handMade(), Plan{});
  EXPECT_TRUE(ev.valid);
  EXPECT_EQ(ev.mission_time, 0.0);
  EXPECT_EQ(ev.reward, 0.0);
}

TEST(Problem, InvalidPlansAreRejected) {
  const SearchProblem p = handMade();
  PlanEvaluation twice = evaluatePlan(p, Plan{{{0, 0}, {0, 1}}});
  EXPECT_FALSE(twice.valid);
  EXPECT_NE(twice.error.find("visited twice"), std::string::npos);
  EXPECT_FALSE(evaluatePlan(p, Plan{{{2, 0}}}).valid);
  EXPECT_FALSE(evaluatePlan(p, Plan{{{1, 1}}}).valid);
  EXPECT_FALSE(evaluatePlan(p, Plan{{{-1, 0}}}).valid);
}

TEST(Problem, EuclideanMatrixFromSpeed) {
  SearchProblem p;
  p.start = {0, 0, 0};
  p.objects = {{"a", 1.0, {{{3, 4, 0}, 0.0, 1.0}}}};
  p.finalize(0.5);
  EXPECT_DOUBLE_EQ(p.travel(0, 1), 10.0);
  EXPECT_DOUBLE_EQ(p.travel(1, 0), 10.0);
  EXPECT_TRUE(p.isSymmetric());
  SearchProblem q = p;
  q.travelMatrix().clear();
  EXPECT_THROW(q.finalize(0.0), InputError);
}

TEST(Problem, ToleranceSemantics) {
  EXPECT_TRUE(fitsBudget(10.0, 10.0));
  EXPECT_TRUE(fitsBudget(10.0 + 1e-12, 10.0));
  EXPECT_FALSE(fitsBudget(10.001, 10.0));
  EXPECT_TRUE(rewardReaches(3.0 - 1e-13, 3.0));
  EXPECT_FALSE(rewardReaches(2.9, 3.0));
  EXPECT_TRUE(lexBetter(2.0, 100.0, 1.0, 1.0));
  EXPECT_TRUE(lexBetter(1.0, 1.0, 1.0, 2.0));
  EXPECT_FALSE(lexBetter(1.0, 2.0, 1.0, 2.0));
  EXPECT_FALSE(lexBetter(1.0, 1.0, 2.0, 0.0));
}

namespace {
void expectInvalid(SearchProblem p, const std::string& field) {
  EXPECT_TRUE(osp::test::throwsInputError([&] { validateProblem(p); }, {field}));
}
}  // namespace

TEST(Problem, ValidationNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(validateProblem(handMade()));
  SearchProblem p = handMade();
  p.objects[1].id = "a";
  expectInvalid(p, "duplicate object id");
  p = handMade();
  p.objects[0].reward = 0.0;
  expectInvalid(p, "objects[0].reward");
  p = handMade();
  p.objects[0].viewpoints[1].p_success = 1.5;
  expectInvalid(p, "objects[0].viewpoints[1].p_success");
  p = handMade();
  p.objects[1].viewpoints[0].observe_time = -1;
  expectInvalid(p, "objects[1].viewpoints[0].observe_time");
  p = handMade();
  p.objects[1].viewpoints[0].pose.x = nan;
  expectInvalid(p, "objects[1].viewpoints[0].x");
  p = handMade();
  p.setTravel(2, 1, std::numeric_limits<double>::infinity());
  expectInvalid(p, "travel_time[2][1]");
  p = handMade();
  p.setTravel(0, 3, -0.5);
  expectInvalid(p, "travel_time[0][3]");
  p = handMade();
  p.travelMatrix().pop_back();
  expectInvalid(p, "4x4");
  p = handMade();
  p.budget = -3;
  expectInvalid(p, "budget");
  p = handMade();
  p.start.y = nan;
  expectInvalid(p, "start.y");
}
