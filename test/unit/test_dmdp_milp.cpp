#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "object_search_planner/core/dmdp.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/iterative.h"
#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/dmdp_milp.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "test_support.h"

using namespace osp;
using namespace osp::test;

namespace {

SearchProblem uniformProblem(int objects, int viewpoints, unsigned seed) {
  std::mt19937 rng(seed);
  SearchProblem p;
  p.start = {0, 0, 0};
  std::uniform_real_distribution<double> u(0, 10);
  for (int i = 0; i < objects; ++i) {
    SearchObject o{"o" + std::to_string(i), 1.0, {}};
    for (int j = 0; j < viewpoints; ++j) o.viewpoints.push_back({{u(rng), u(rng), 0}, 1.0, 1.0});
    p.objects.push_back(o);
  }
  p.finalize(1.0);
  return p;
}

// A robot-like mission (core/random_problem.h) with weighted rewards: r in {1, 2, 3} and every
// p_success redrawn in (0, 1], so the reward levels are thousands of distinct sums.
SearchProblem weightedMission(int objects, int viewpoints, unsigned seed) {
  RandomMissionSpec spec;
  spec.objects = objects;
  spec.viewpoints_per_object = viewpoints;
  spec.unit_rewards = false;
  spec.seed = seed;
  SearchProblem p = makeRandomMission(spec);
  std::mt19937 rng(seed * 7919u + 13u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& o : p.objects)
    for (auto& v : o.viewpoints) v.p_success = 1.0 - u(rng);  // (0, 1]
  p.finalize(spec.speed);
  return p;
}

std::size_t levelsAtOrAbove(const std::vector<double>& levels, double reward) {
  std::size_t n = 0;
  for (double l : levels) n += l >= reward - toleranceFor(reward);
  return n;
}

// The largest R_min of an iteration whose plan fitted the budget: the result must reach it.
double bestIterationLevel(const SolveResult& r, double budget) {
  double best = 0.0;
  for (const IterationRecord& it : r.iterations)
    if (it.status != SolveStatus::Infeasible && fitsBudget(it.mission_time, budget))
      best = std::max(best, it.min_reward);
  return best;
}

}  // namespace

TEST(Dmdp, ReachableGraphIsAcyclicAndCountedExactly) {
  for (int n = 1; n <= 5; ++n)
    for (int m = 1; m <= 3; ++m) {
      const SearchProblem p = uniformProblem(n, m, n * 10 + m);
      const Dmdp d(p, 1'000'000);
      const auto [states, pairs] = Dmdp::countReachable(p);
      EXPECT_DOUBLE_EQ(states, static_cast<double>(d.states().size())) << n << "x" << m;
      EXPECT_DOUBLE_EQ(pairs, static_cast<double>(d.actions().size())) << n << "x" << m;
      for (const DmdpAction& a : d.actions()) {
        EXPECT_GT(a.to, a.from);  // topological order: acyclic
        if (a.viewpoint == 0)
          EXPECT_EQ(a.to, d.finalState());
        else
          EXPECT_DOUBLE_EQ(a.reward, p.nodeReward(a.viewpoint));
      }
      EXPECT_EQ(d.states()[d.finalState()].num_actions, 0);
    }
}

TEST(Dmdp, RefusesGraphsAboveTheSizeLimit) {
  const SearchProblem p = uniformProblem(12, 5, 1);
  try {
    Dmdp d(p, 10'000);
    FAIL() << "expected ProblemTooLarge";
  } catch (const ProblemTooLarge& e) {
    EXPECT_NE(std::string(e.what()).find("max_states"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("states"), std::string::npos);
  }
  EXPECT_THROW(solveWith("dmdp-milp", uniformProblem(30, 4, 2), 10.0), ProblemTooLarge);
}

// Within max_states but not within max_memory_mb: refused before anything is allocated, naming
// max_memory_mb; the default limit builds the same graph.
TEST(Dmdp, RefusesGraphsAboveTheMemoryLimit) {
  const SearchProblem p = uniformProblem(8, 3, 3);
  const auto [states, pairs] = Dmdp::countReachable(p);
  ASSERT_LT(states, 100'000.0);
  ASSERT_GT(Dmdp::bytesOf(states, pairs), 1024.0 * 1024.0);
  try {
    Dmdp d(p, 1'000'000, 1);
    FAIL() << "expected ProblemTooLarge";
  } catch (const ProblemTooLarge& e) {
    EXPECT_NE(std::string(e.what()).find("max_memory_mb = 1"), std::string::npos) << e.what();
  }
  const Dmdp d(p, 1'000'000);
  EXPECT_DOUBLE_EQ(static_cast<double>(d.states().size()), states);
  SolveOptions o;
  o.budget = 20.0;
  o.max_memory_mb = 1;
  for (const char* name : {"dmdp-milp", "dmdp-lp"}) {
    try {
      makeSolver(name)->solve(p, o);
      ADD_FAILURE() << name << " built a graph beyond max_memory_mb";
    } catch (const ProblemTooLarge& e) {
      EXPECT_NE(std::string(e.what()).find("max_memory_mb = 1"), std::string::npos) << name << ": " << e.what();
    }
  }
}

TEST(DmdpMilp, TheoremOnePathPropertyIsChecked) {
  const SearchProblem p = uniformProblem(3, 2, 4);
  const DmdpMilp milp(p, 100'000);
  const std::vector<int> nodes{3, 1, 6};
  std::vector<double> x = milp.occupationOf(nodes);
  EXPECT_EQ(milp.pathOf(x), nodes);
  // A second action out of s0, a fractional measure, an off-path measure: each is caught.
  std::vector<double> two = x;
  const auto& s0 = milp.dmdp().states()[0];
  for (int a = s0.first_action; a < s0.first_action + s0.num_actions; ++a) two[a] = 1.0;
  EXPECT_THROW(milp.pathOf(two), SolverError);
  std::vector<double> frac = x;
  for (double& v : frac)
    if (v == 1.0) {
      v = 0.5;
      break;
    }
  EXPECT_THROW(milp.pathOf(frac), SolverError);
  std::vector<double> off = x;
  off.back() = 1.0;  // the stop action of the last state created, not on this path
  EXPECT_THROW(milp.pathOf(off), SolverError);
}

TEST(DmdpMilpProperty, EveryStrategyEqualsTheDp) {
  std::mt19937 rng(424242);
  int compared = 0;
  const int trials = trialsFor(120, 20);
  for (int trial = 0; trial < trials; ++trial) {
    RandomSpec spec;
    spec.max_objects = trial % 10 == 0 ? 5 : 4;
    spec.max_viewpoints = 3;
    spec.unit_rewards = trial % 2 == 0;
    const SearchProblem p = randomProblem(rng, spec);
    const double full = generousBudget(p);
    std::uniform_real_distribution<double> frac(0.05, 0.5);
    std::vector<double> budgets{0.0, full, frac(rng) * full};
    const SolveResult at = solveWith("dp", p, frac(rng) * full);
    if (at.mission_time > 0) budgets.push_back(at.mission_time);  // T = B exactly
    for (double b : budgets) {
      const SolveResult dp = solveWith("dp", p, b);
      for (const std::string& strategy : iterativeStrategies()) {
        const SolveResult m = solveWith("dmdp-milp", p, b, 0.0, kGuardSeconds, true, strategy);
        ASSERT_EQ(m.status, SolveStatus::Optimal) << "trial " << trial << " " << strategy;
        EXPECT_TRUE(near(m.reward, dp.reward))
            << "trial " << trial << " " << strategy << " budget " << b << ": " << m.reward << " vs dp " << dp.reward;
        EXPECT_TRUE(near(m.mission_time, dp.mission_time)) << "trial " << trial << " " << strategy << " budget " << b
                                                           << ": " << m.mission_time << " vs dp " << dp.mission_time;
        EXPECT_FALSE(m.iterations.empty() && !m.plan.steps.empty());
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, trials * 1400 / 120);
}

TEST(DmdpMilpProperty, MinRewardQueryEqualsTheDp) {
  std::mt19937 rng(99);
  int with_plan = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomSpec spec;
    spec.max_objects = 4;
    const SearchProblem p = randomProblem(rng, spec);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double budget = u(rng) * generousBudget(p) * 0.5;
    const double min_reward = (0.1 + u(rng)) * p.maxReward();
    const SolveResult dp = solveWith("dp", p, budget, min_reward);
    const SolveResult m = solveWith("dmdp-milp", p, budget, min_reward);
    ASSERT_EQ(m.status, dp.status) << "trial " << trial;
    ASSERT_EQ(m.iterations.size(), 1u);
    if (dp.status == SolveStatus::Optimal) {
      EXPECT_TRUE(near(m.mission_time, dp.mission_time)) << "trial " << trial;
      ++with_plan;
    }
  }
  std::printf("min-reward queries with a plan: %d of 60\n", with_plan);
  EXPECT_GE(with_plan, 10);  // the times were compared, not only "infeasible" twice
  EXPECT_LE(with_plan, 55);
}

TEST(DmdpMilp, MinRewardAboveTheTotalIsInfeasible) {
  const SearchProblem p = uniformProblem(3, 2, 8);
  const SolveResult r = solveWith("dmdp-milp", p, 1000.0, 3.5);
  EXPECT_EQ(r.status, SolveStatus::Infeasible);
  EXPECT_TRUE(r.plan.steps.empty());
  EXPECT_FALSE(r.message.empty());
}

// Each of Alg. 1's CBC children is held to max_memory_mb (they had 1 GiB whatever it was).
TEST(DmdpMilp, EveryCbcChildIsHeldToMaxMemoryMb) {
  if (kUnderSanitizer) GTEST_SKIP() << "AddressSanitizer's shadow memory: RLIMIT_DATA cannot bound the child";
  const SearchProblem p = uniformProblem(3, 2, 8);
  SolveOptions o;
  o.budget = 1000.0;
  o.max_memory_mb = 1;
  const SolveResult tight = makeSolver("dmdp-milp")->solve(p, o);
  EXPECT_NE(tight.status, SolveStatus::Optimal);
  EXPECT_NE(tight.message.find("max_memory_mb"), std::string::npos) << tight.message;
  o.max_memory_mb = kDefaultMaxMemoryMb;
  EXPECT_EQ(makeSolver("dmdp-milp")->solve(p, o).status, SolveStatus::Optimal);
}

TEST(DmdpMilp, UnknownStrategyIsAnInputError) {
  const SearchProblem p = uniformProblem(2, 1, 3);
  EXPECT_THROW(solveWith("dmdp-milp", p, 10.0, 0.0, 60.0, true, "sideways"), InputError);
}

TEST(DmdpMilp, RewardLevelsAreDistinctSums) {
  SearchProblem p;
  p.start = {0, 0, 0};
  p.objects = {{"a", 1.0, {{{1, 0, 0}, 0, 1.0}, {{2, 0, 0}, 0, 0.5}}}, {"b", 2.0, {{{3, 0, 0}, 0, 0.25}}}};
  p.finalize(1.0);
  // {0, 0.5, 1} + {0, 0.5} -> {0, 0.5, 1, 1.5}
  EXPECT_EQ(achievableRewardLevels(p), (std::vector<double>{0.0, 0.5, 1.0, 1.5}));
  EXPECT_THROW(achievableRewardLevels(p, 2), ProblemTooLarge);
}

// Adding Eq. 4 to LP.2 makes the optimal policy stochastic, which is why MILP.7 needs binaries:
// object a (reward 1, round trip 2 s) or b (reward 2, round trip 3 s) with R_min = 1.5. The
// best deterministic plan visits b (3 s); the LP goes to b with probability 0.75 and stops at
// once otherwise (expected reward 1.5, expected time 2.25 s).
TEST(DmdpLp, RelaxationOfEq4IsAStochasticPolicy) {
  SearchProblem p;
  p.start = {0, 0, 0};
  p.objects = {{"a", 1.0, {{{1, 0, 0}, 0, 1.0}}}, {"b", 2.0, {{{1.5, 0, 0}, 0, 1.0}}}};
  p.travelMatrix() = {0, 1, 1.5, 1, 0, 9, 1.5, 9, 0};
  p.finalize();
  DmdpMilp milp(p, 1000);
  milp.setMinReward(1.5);
  const DmdpMilp::Relaxation rel = milp.solveRelaxation();
  ASSERT_TRUE(rel.feasible);
  EXPECT_NEAR(rel.objective, 2.25, 1e-7);
  EXPECT_GE(rel.fractional_states, 1);
  const auto& s0 = milp.dmdp().states()[0];
  int fractional = 0;
  for (int a = s0.first_action; a < s0.first_action + s0.num_actions; ++a)
    fractional += rel.x[a] > 1e-6 && rel.x[a] < 1 - 1e-6;
  EXPECT_EQ(fractional, 2);  // go to b, stop
  const DmdpMilp::Solution exact = milp.solve(10.0, nullptr, false);
  ASSERT_EQ(exact.status, MilpStatus::Optimal);
  EXPECT_NEAR(exact.objective, 3.0, 1e-9);
  const SolveResult dp = solveWith("dp", p, 100.0, 1.5);
  EXPECT_NEAR(dp.mission_time, 3.0, 1e-9);
  const SolveResult lp = solveWith("dmdp-lp", p, 100.0, 1.5);
  EXPECT_EQ(lp.stats.at("fractional_states"), rel.fractional_states);
  EXPECT_NEAR(lp.stats.at("lp_mission_time"), 2.25, 1e-7);
}

TEST(DmdpMilp, WarmStartFromTheDpPlanIsAccepted) {
  const SearchProblem p = uniformProblem(4, 3, 5);
  const SolveResult dp = solveWith("dp", p, 25.0);
  DmdpMilp milp(p, 100'000);
  milp.setMinReward(dp.reward);
  const std::vector<int> start = nodesOfPlan(p, dp.plan);
  const DmdpMilp::Solution s = milp.solve(10.0, &start, false);
  ASSERT_EQ(s.status, MilpStatus::Optimal);
  EXPECT_NEAR(evaluatePlan(p, s.plan).mission_time, dp.mission_time, 1e-7);
}

// Alg. 1 on weighted rewards: every strategy equals the DP, and descending needs a few MILPs
// (about 2 log2 of the levels above the optimum), not one per level: the old downward walk
// solved one MILP per level from the top (190+ on a 6 x 4 mission before its time limit).
TEST(DmdpMilpProperty, WeightedRewardsEveryStrategyEqualsTheDpAndDescendingSkipsLevels) {
  int walked_far = 0;  // cases where the log bound is below one MILP per level >= the optimum
  const unsigned seeds = static_cast<unsigned>(trialsFor(3, 1));
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const int shapes[3][2] = {{5, 3}, {4, 4}, {5, 4}};
    const SearchProblem p = weightedMission(shapes[seed - 1][0], shapes[seed - 1][1], seed);
    const std::vector<double> levels = achievableRewardLevels(p);
    ASSERT_GT(levels.size(), 200u) << "seed " << seed;
    const double full = solveWith("dp", p, 1e6).mission_time;
    for (double frac : {0.35, 0.7}) {
      const double budget = frac * full;
      const SolveResult dp = solveWith("dp", p, budget);
      ASSERT_EQ(dp.status, SolveStatus::Optimal);
      const std::size_t above = levelsAtOrAbove(levels, dp.reward);
      for (const std::string& strategy : iterativeStrategies()) {
        const SolveResult m = solveWith("dmdp-milp", p, budget, 0.0, kGuardSeconds, true, strategy);
        const std::string what = "seed " + std::to_string(seed) + " budget " + std::to_string(budget) + " " + strategy;
        ASSERT_EQ(m.status, SolveStatus::Optimal) << what;
        EXPECT_TRUE(near(m.reward, dp.reward)) << what << ": " << m.reward << " vs dp " << dp.reward;
        EXPECT_TRUE(near(m.mission_time, dp.mission_time))
            << what << ": " << m.mission_time << " vs dp " << dp.mission_time;
        if (strategy != "descending") continue;
        const std::size_t milps = m.iterations.size();
        const std::size_t log_bound = 2 * static_cast<std::size_t>(std::ceil(std::log2(above + 1.0))) + 2;
        EXPECT_LE(milps, above + 2) << what << ": " << above << " levels >= the optimum";
        EXPECT_LE(milps, log_bound) << what << ": " << above << " levels >= the optimum";
        walked_far += above > log_bound;
      }
    }
  }
  EXPECT_GE(walked_far, seeds == 3 ? 5 : 1);  // the instances do exercise the skipping
}

// Stopped early by a work limit (k MILPs), every strategy returns a valid plan within the
// budget that reaches every level an iteration fitted, at least the greedy plan, and never less
// than with fewer MILPs (the run with k MILPs is a prefix of the run with k + 1).
TEST(DmdpMilpProperty, StoppedEarlyKeepsTheBestPlanOfAnyIteration) {
  const SearchProblem p = weightedMission(5, 3, 11);
  const double full = solveWith("dp", p, 1e6).mission_time;
  const double budget = 0.5 * full;
  const SolveResult dp = solveWith("dp", p, budget);
  const double greedy = tourReward(p, greedyInsertion(p, budget));
  for (const std::string& strategy : iterativeStrategies()) {
    double previous = 0.0;
    bool reached_optimum = false;
    const std::vector<std::size_t> ks = kUnderSanitizer
                                            ? std::vector<std::size_t>{1, 4, 16, 40}
                                            : std::vector<std::size_t>{1, 2, 3, 4, 6, 8, 11, 16, 22, 30, 40};
    for (std::size_t k : ks) {
      if (reached_optimum) break;
      SolveOptions o;
      o.budget = budget;
      o.strategy = strategy;
      o.time_limit_s = kGuardSeconds;
      IterativeLimits limits;
      limits.max_milps = k;
      SolveResult r = solveIterativeMilp(p, o, limits);
      finishResult(p, o, r);  // throws on a plan over the budget
      const std::string what = strategy + " k=" + std::to_string(k);
      EXPECT_LE(r.iterations.size(), k) << what;
      for (const IterationRecord& it : r.iterations) EXPECT_TRUE(it.solved) << what;  // no clock stops them
      EXPECT_TRUE(fitsBudget(r.mission_time, budget)) << what;
      EXPECT_TRUE(rewardReaches(r.reward, bestIterationLevel(r, budget))) << what;
      EXPECT_TRUE(rewardReaches(r.reward, greedy)) << what << ": " << r.reward << " < greedy " << greedy;
      EXPECT_TRUE(rewardReaches(r.reward, previous)) << what << ": " << r.reward << " < " << previous;
      EXPECT_LE(r.reward, dp.reward + toleranceFor(dp.reward)) << what;
      if (r.status == SolveStatus::Optimal) {
        EXPECT_TRUE(near(r.reward, dp.reward)) << what;
        reached_optimum = true;
      }
      previous = r.reward;
    }
    EXPECT_TRUE(reached_optimum) << strategy;
  }
  // A wall-clock limit too short for any real search: still a valid plan, at least the greedy one.
  for (const std::string& strategy : iterativeStrategies()) {
    SolveOptions o;
    o.budget = budget;
    o.strategy = strategy;
    o.time_limit_s = 1e-3;
    const SolveResult r = DmdpMilpSolver().solve(p, o);
    EXPECT_TRUE(fitsBudget(r.mission_time, budget)) << strategy;
    EXPECT_TRUE(rewardReaches(r.reward, bestIterationLevel(r, budget))) << strategy;
    EXPECT_TRUE(rewardReaches(r.reward, greedy)) << strategy << ": " << r.reward << " < greedy " << greedy;
  }
}
