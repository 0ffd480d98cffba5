// objectRewardBound (bounds.h): every variant at least the optimum (brute force / dp), on
// asymmetric non-metric random problems and on robot-like missions; exact where the object-level
// model is the problem itself.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/bounds.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "test_support.h"

using namespace osp;
using namespace osp::test;

namespace {

// Variants 0-5: the three models, each as an LP (even) and by branch-and-cut (odd).
constexpr int kVariants = 6;
ObjectBoundSettings settingsOf(int variant) {
  ObjectBoundSettings s;
  s.model = static_cast<ObjectBoundModel>(variant / 2);
  s.branch_and_cut = variant % 2 == 1;
  return s;
}

}  // namespace

TEST(ObjectBound, AtLeastTheBruteForceOptimum) {
  std::mt19937 rng(90210);
  int branched = 0, below_lp = 0;
  for (int trial = 0; trial < 80; ++trial) {
    RandomSpec spec;
    spec.max_objects = 5;
    spec.max_viewpoints = 3;
    spec.unit_rewards = trial % 3 == 0;
    spec.symmetric = trial % 4 == 0;
    const SearchProblem p = randomProblem(rng, spec);
    std::uniform_real_distribution<double> frac(0.0, 0.6);
    const double b = frac(rng) * generousBudget(p);
    const BruteForceResult best = bruteForce(p, b);
    const double lp = lpRewardBound(p, b, 30.0)->value;
    for (int variant = 0; variant < kVariants; ++variant) {
      ObjectBoundSettings s = settingsOf(variant);
      if (trial % 2 == 0 && best.found) s.start = planFromNodes(p, best.nodes);  // the optimum as the start
      const std::optional<LpBound> r = objectRewardBound(p, b, 30.0, s);
      ASSERT_TRUE(r.has_value()) << "trial " << trial << " variant " << variant;
      EXPECT_GE(r->value, best.reward - 1e-9) << "trial " << trial << " variant " << variant << " budget " << b;
      if (s.model == ObjectBoundModel::Objects && !s.branch_and_cut) {
        EXPECT_LE(r->value, lp + 1e-6) << "trial " << trial;  // y <= out(start) rows
      }
      branched += r->branched;
      below_lp += r->value < lp - 1e-6;
    }
  }
  EXPECT_GE(branched, 100);  // CBC ran (and finished) on most: tiny models
  EXPECT_GE(below_lp, 5);    // and the stronger variants are stronger somewhere (7 when written)
}

// One viewpoint per object: the object-level model is the problem, so its MILP optimum is the
// optimum (the bound's slack is 1e-7 relative).
TEST(ObjectBound, BranchAndCutIsExactWithOneViewpointPerObject) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 40; ++trial) {
    RandomSpec spec;
    spec.max_objects = 6;
    spec.max_viewpoints = 1;
    const SearchProblem p = randomProblem(rng, spec);
    std::uniform_real_distribution<double> frac(0.05, 0.6);
    const double b = frac(rng) * generousBudget(p);
    const BruteForceResult best = bruteForce(p, b);
    for (int variant : {1, 3, 5}) {
      const std::optional<LpBound> r = objectRewardBound(p, b, 30.0, settingsOf(variant));
      ASSERT_TRUE(r.has_value());
      ASSERT_TRUE(r->proven) << "trial " << trial;
      EXPECT_NEAR(r->value, best.reward, 1e-5 * (1 + best.reward)) << "trial " << trial << " variant " << variant;
    }
  }
}

// Robot-like missions (viewpoints around each object, asymmetric grid travel), against dp; CBC
// stopped after 1 s (its bound is valid wherever it stops).
TEST(ObjectBound, AtLeastTheDpOptimumOnMissions) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const SearchProblem p = gridMission(8 + seed, 2 + seed % 3, 300 + seed);
    const double b = gridMissionBudget(p);
    const SolveResult dp = solveWith("dp", p, b);
    ASSERT_EQ(dp.status, SolveStatus::Optimal);
    for (int variant = 0; variant < kVariants; ++variant) {
      ObjectBoundSettings s = settingsOf(variant);
      s.start = dp.plan;
      const std::optional<LpBound> r = objectRewardBound(p, b, 1.0, s);
      ASSERT_TRUE(r.has_value());
      EXPECT_GE(r->value, dp.reward - 1e-9) << "seed " << seed << " variant " << variant;
    }
  }
}

// The size class of bench_missions' 20-object rows (dp proves them in seconds): the strongest
// variant, stopped wherever its 2 s find it, is still at least the optimum.
TEST(ObjectBound, AtLeastTheDpOptimumOn20ObjectMissions) {
  const SearchProblem p = gridMission(20, 4, 2004);
  const double b = gridMissionBudget(p);
  const SolveResult dp = solveWith("dp", p, b);
  ASSERT_EQ(dp.status, SolveStatus::Optimal);
  ObjectBoundSettings s;
  s.start = dp.plan;
  const std::optional<LpBound> r = objectRewardBound(p, b, 2.0, s);
  ASSERT_TRUE(r.has_value());
  EXPECT_GE(r->value, dp.reward - 1e-9);
  EXPECT_LE(r->value, lpRewardBound(p, b, 20.0)->value + 1e-6);
}
