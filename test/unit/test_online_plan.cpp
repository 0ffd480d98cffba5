// The node's replan-multi plan (session/online_plan.h) against independent checks on random
// problems: within the budget, times that add up, the expected reward recomputed here from the
// looks, never below the one-look optimum (the DP), and no second look when looks never miss.
#include "object_search_planner/session/online_plan.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "object_search_planner/core/solvers/dp.h"
#include "test_support.h"

namespace osp {
namespace {

OnlinePolicyOptions options(double budget) {
  OnlinePolicyOptions o;
  o.budget = budget;
  o.solver = "dp";
  o.time_limit_s = test::kGuardSeconds;  // never reached: the rounds are exact
  return o;
}

// Expected reward of looking from `route` in order, looks at an identified object skipped:
// sum over objects of r (1 - prod over its looks of (1 - p)).
double expectedReward(const SearchProblem& p, const std::vector<int>& route) {
  std::map<int, double> miss;
  for (int node : route) {
    const int obj = p.objectOf(node);
    if (!miss.count(obj)) miss[obj] = 1.0;
    miss[obj] *= 1.0 - p.viewpointAt(node).p_success;
  }
  double r = 0.0;
  for (const auto& [obj, m] : miss) r += p.objects[obj].reward * (1.0 - m);
  return r;
}

TEST(OnlinePlan, MultiLookRoutesFitTheBudgetAndNeverFallBelowTheOneLookOptimum) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> share(0.05, 0.8);
  int second_looks = 0;
  for (int trial = 0; trial < test::trialsFor(60, 15); ++trial) {
    const SearchProblem p = test::randomProblem(rng, {5, 3});
    const double budget = share(rng) * test::generousBudget(p);
    const OnlineRoute r = multiLookRoute(p, options(budget));
    EXPECT_TRUE(fitsBudget(r.mission_time, budget)) << trial;
    ASSERT_EQ(r.arrival.size(), r.nodes.size());
    int at = 0;
    double t = 0.0;
    std::map<int, int> looks;
    for (std::size_t k = 0; k < r.nodes.size(); ++k) {
      t += p.travel(at, r.nodes[k]);
      EXPECT_NEAR(r.arrival[k], t, 1e-9);
      t += p.observeTime(r.nodes[k]);
      EXPECT_NEAR(r.departure[k], t, 1e-9);
      at = r.nodes[k];
      if (++looks[p.objectOf(at)] > 1) ++second_looks;
    }
    if (!r.nodes.empty()) {
      EXPECT_NEAR(r.mission_time, t + p.travel(at, 0), 1e-9);
    }
    EXPECT_NEAR(r.value, expectedReward(p, r.nodes), 1e-9);
    SolveOptions so;
    so.budget = budget;
    const SolveResult one_look = DpSolver().solve(p, so);
    EXPECT_GE(r.value, one_look.reward - 1e-9 * (1 + one_look.reward)) << "trial " << trial;
  }
  EXPECT_GT(second_looks, 0) << "some route looks at an object again (else the test shows nothing)";
}

TEST(OnlinePlan, LooksThatNeverMissAreNotRepeated) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < test::trialsFor(30, 8); ++trial) {
    const SearchProblem p = test::randomProblem(rng, {5, 3, true});
    const OnlineRoute r = multiLookRoute(p, options(0.5 * test::generousBudget(p)));
    std::map<int, int> looks;
    for (int node : r.nodes) EXPECT_EQ(++looks[p.objectOf(node)], 1) << "trial " << trial;
  }
}

}  // namespace
}  // namespace osp
