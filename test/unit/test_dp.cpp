#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <cstdio>
#include <random>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/io/sop_format.h"
#include "test_support.h"

using namespace osp;
using namespace osp::test;

namespace {

// Returns whether a plan exists (the brute force found one), so callers can count those cases;
// `optimal_steps` gets the optimum's number of viewpoints.
bool expectSameAsBruteForce(const SearchProblem& p, double budget, double min_reward, const std::string& what,
                            std::size_t* optimal_steps = nullptr) {
  const BruteForceResult bf = bruteForce(p, budget, min_reward);
  if (optimal_steps) *optimal_steps = bf.found ? bf.nodes.size() : 0;
  const SolveResult dp = solveWith("dp", p, budget, min_reward);
  if (!bf.found) {
    EXPECT_EQ(dp.status, SolveStatus::Infeasible) << what;
    EXPECT_TRUE(dp.plan.steps.empty()) << what;
    return false;
  }
  EXPECT_EQ(dp.status, SolveStatus::Optimal) << what;
  if (dp.status != SolveStatus::Optimal) return true;
  EXPECT_TRUE(near(dp.reward, bf.reward)) << what << " dp " << dp.reward << " bf " << bf.reward;
  EXPECT_TRUE(near(dp.mission_time, bf.time)) << what << " dp " << dp.mission_time << " bf " << bf.time;
  const PlanEvaluation ev = evaluatePlan(p, dp.plan);
  EXPECT_TRUE(ev.valid);
  EXPECT_TRUE(fitsBudget(ev.mission_time, budget)) << what;
  if (min_reward > 0) {
    EXPECT_TRUE(rewardReaches(ev.reward, min_reward)) << what;
  }
  return true;
}

}  // namespace

TEST(DpProperty, EqualsBruteForceOnRandomTinyInstances) {
  std::mt19937 rng(20261212);
  int instances = 0, ordered = 0;  // ordered: optima of 3+ viewpoints, where the order matters
  for (int trial = 0; trial < 300; ++trial) {
    RandomSpec spec;
    spec.unit_rewards = trial % 3 == 0;
    spec.symmetric = trial % 5 == 0;
    spec.max_objects = trial % 4 == 0 ? 6 : 5;
    const SearchProblem p = randomProblem(rng, spec);
    const double full = generousBudget(p);
    std::uniform_real_distribution<double> frac(0.0, 0.6);
    for (double budget : {0.0, frac(rng) * full, frac(rng) * full, full}) {
      std::size_t steps = 0;
      expectSameAsBruteForce(p, budget, 0.0, "trial " + std::to_string(trial) + " budget " + std::to_string(budget),
                             &steps);
      ordered += steps >= 3;
      ++instances;
    }
    // The budget exactly equal to an optimal mission time is feasible (T = B).
    const BruteForceResult at = bruteForce(p, frac(rng) * full);
    if (at.found && at.time > 0) {
      const SolveResult dp = solveWith("dp", p, at.time);
      EXPECT_TRUE(near(dp.reward, at.reward))
          << "trial " << trial << " budget = optimal time " << at.time << " dp " << dp.reward << "/" << dp.mission_time
          << " bf " << at.reward << " " << toString(dp.status);
      EXPECT_TRUE(near(dp.mission_time, at.time)) << "trial " << trial << " budget = optimal time";
      ++instances;
    }
  }
  // The comparisons are not vacuous: most optima visit several objects, in an order that matters.
  EXPECT_GE(ordered, 500) << "of " << instances;
}

TEST(DpProperty, MinRewardQueryEqualsBruteForce) {
  std::mt19937 rng(7);
  int feasible = 0;
  for (int trial = 0; trial < 200; ++trial) {
    RandomSpec spec;
    spec.unit_rewards = trial % 2 == 0;
    spec.max_objects = 5;
    const SearchProblem p = randomProblem(rng, spec);
    const double full = generousBudget(p);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double budget = trial % 4 == 0 ? full : u(rng) * 0.5 * full;
    const double min_reward = (0.05 + u(rng)) * p.maxReward();  // sometimes above the total: infeasible
    feasible += expectSameAsBruteForce(p, budget, min_reward, "trial " + std::to_string(trial));
  }
  RecordProperty("feasible_min_reward_queries", feasible);
  std::printf("min-reward queries with a plan: %d of 200\n", feasible);
  EXPECT_GE(feasible, 40);  // both kinds of answer are compared, not only "infeasible"
  EXPECT_LE(feasible, 180);
}

namespace {

// The random matrix with every arc replaced: integer costs in [lo, hi] (scale 1) or those times
// a non-integer scale; no zero arcs, so the DP's walk bound over (node, remaining time) is built.
SearchProblem withPositiveArcs(const SearchProblem& base, std::mt19937& rng, int lo, int hi, double scale) {
  SearchProblem p = base;
  std::uniform_int_distribution<int> cost(lo, hi);
  auto& m = p.travelMatrix();
  const std::size_t n = p.numNodes();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) m[a * n + b] = a == b ? 0.0 : cost(rng) * scale;
  for (auto& o : p.objects)
    for (auto& v : o.viewpoints) v.observe_time = std::round(v.observe_time) * scale;
  p.finalize();
  return p;
}

// Small problems never build the walk bound by default; these tests build it first.
const DpSettings kWalkBoundFirst{std::size_t{0}};

}  // namespace

// Exactness of the completion bounds: the DP, seeded with a plan one step short of the optimum (so
// the bounds prune against a strong incumbent), still finds the optimum of the brute force, on
// asymmetric non-metric matrices with integer arcs (one time step per unit), non-integer arcs and
// large integer arcs (both on a coarser grid of time steps).

TEST(DpProperty, CompletionBoundsNeverCutOffTheOptimum) {
  std::mt19937 rng(20261216);
  int seeded = 0, compared = 0;
  for (int trial = 0; trial < 240; ++trial) {
    RandomSpec spec;
    spec.unit_rewards = trial % 2 == 0;
    spec.symmetric = trial % 3 == 0;
    spec.max_objects = 6;
    const SearchProblem base = randomProblem(rng, spec);
    const int kind = trial % 3;
    const SearchProblem p = kind == 0   ? withPositiveArcs(base, rng, 1, 12, 1.0)
                            : kind == 1 ? withPositiveArcs(base, rng, 1, 12, 0.737)
                                        : withPositiveArcs(base, rng, 4000, 30000, 1.0);
    double full = 0.0;
    for (double t : p.travelMatrix()) full += t;
    std::uniform_real_distribution<double> frac(0.05, 0.5);
    for (double budget : {frac(rng) * full / p.numNodes(), frac(rng) * full / std::sqrt(double(p.numNodes())), full}) {
      const std::string what =
          "trial " + std::to_string(trial) + " kind " + std::to_string(kind) + " budget " + std::to_string(budget);
      const BruteForceResult bf = bruteForce(p, budget);
      ASSERT_TRUE(bf.found) << what;  // the empty plan
      SolveOptions o;
      o.budget = budget;
      o.initial_plan = oneStepShort(p, bf, budget);
      seeded += o.initial_plan.has_value();
      const SolveResult dp = DpSolver(kWalkBoundFirst).solve(p, o);
      ASSERT_EQ(dp.status, SolveStatus::Optimal) << what;
      EXPECT_TRUE(near(dp.reward, bf.reward)) << what << " dp " << dp.reward << " bf " << bf.reward;
      EXPECT_TRUE(near(dp.mission_time, bf.time)) << what << " dp " << dp.mission_time << " bf " << bf.time;
      EXPECT_EQ(dp.stats.at("walk_bound"), 1.0) << what;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 720);
  EXPECT_GE(seeded, 150);
}

// A few arcs far longer than the budget (1e13 against budgets of ~10-100): their step counts exceed
// any int. They must count as arcs that never fit, not wrap around and hide a node's other arcs
// from the walk bound (UBSan caught the cast; in Release the bound would then be too low).
TEST(DpProperty, HugeArcsNeverHideTheOthersFromTheWalkBound) {
  std::mt19937 rng(1216);
  int compared = 0, seeded = 0;
  for (int trial = 0; trial < 80; ++trial) {
    RandomSpec spec;
    spec.max_objects = 6;
    SearchProblem p = withPositiveArcs(randomProblem(rng, spec), rng, 1, 12, 0.737);
    double full = 0.0;
    for (double t : p.travelMatrix()) full += t;
    const std::size_t n = p.numNodes();
    std::uniform_int_distribution<std::size_t> node(0, n - 1);
    for (int k = 0; k < 3; ++k) {
      const std::size_t u = node(rng), w = node(rng);
      if (u != w) p.travelMatrix()[u * n + w] = 1e13;
    }
    for (double budget : {0.3 * full / std::sqrt(double(n)), full}) {
      const std::string what = "trial " + std::to_string(trial) + " budget " + std::to_string(budget);
      const BruteForceResult bf = bruteForce(p, budget);
      SolveOptions o;
      o.budget = budget;
      o.initial_plan = oneStepShort(p, bf, budget);
      seeded += o.initial_plan.has_value();
      const SolveResult dp = DpSolver(kWalkBoundFirst).solve(p, o);
      ASSERT_EQ(dp.status, SolveStatus::Optimal) << what;
      EXPECT_TRUE(near(dp.reward, bf.reward)) << what << " dp " << dp.reward << " bf " << bf.reward;
      EXPECT_EQ(dp.stats.at("walk_bound"), 1.0) << what;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 160);
  EXPECT_GE(seeded, 40);
}

TEST(Dp, BudgetZeroGivesTheEmptyPlan) {
  std::mt19937 rng(3);
  const SearchProblem p = randomProblem(rng);
  const SolveResult r = solveWith("dp", p, 0.0);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  // Only zero-time tours fit; a random instance may have one, so compare with brute force.
  EXPECT_TRUE(near(r.reward, bruteForce(p, 0.0).reward));
  EXPECT_EQ(r.mission_time, 0.0);
}

TEST(Dp, NonMetricShortcutThroughAViewpointIsUsed) {
  // Going 0 -> 1 -> 0 directly costs 100 back, but 1 -> 2 -> 0 costs 1 + 1: the DP must not use
  // t(v, start) as a lower bound on the way home.
  SearchProblem p;
  p.start = {0, 0, 0};
  p.objects = {{"a", 1.0, {{{1, 0, 0}, 0.0, 1.0}}}, {"b", 1.0, {{{2, 0, 0}, 0.0, 1.0}}}};
  p.travelMatrix() = {0, 1, 50, 100, 0, 1, 1, 50, 0};
  p.finalize();
  const SolveResult r = solveWith("dp", p, 3.0);
  EXPECT_EQ(r.plan.steps.size(), 2u);
  EXPECT_DOUBLE_EQ(r.mission_time, 3.0);
  const auto h = returnTimeLowerBounds(p);
  EXPECT_DOUBLE_EQ(h[1], 2.0);
  EXPECT_DOUBLE_EQ(h[2], 1.0);
}

TEST(Dp, RefusesOversizedStateSpaces) {
  SearchProblem big;
  big.start = {0, 0, 0};
  for (int i = 0; i < 70; ++i) big.objects.push_back({"o" + std::to_string(i), 1.0, {{{1.0 * i, 0, 0}, 0.0, 1.0}}});
  big.finalize(1.0);
  SolveOptions o;
  o.budget = 10;
  EXPECT_THROW(DpSolver().solve(big, o), ProblemTooLarge);

  std::mt19937 rng(11);
  RandomSpec spec;
  spec.max_objects = 6;
  SearchProblem p = randomProblem(rng, spec);
  while (p.numObjects() < 5) p = randomProblem(rng, spec);
  o.budget = generousBudget(p);
  o.max_states = 10;
  try {
    DpSolver().solve(p, o);
    FAIL() << "expected ProblemTooLarge";
  } catch (const ProblemTooLarge& e) {
    EXPECT_NE(std::string(e.what()).find("max_states"), std::string::npos);
  }
}

// The DP's storage is what fits in max_memory_mb, whatever the machine has free.
TEST(Dp, StorageStaysWithinTheMemoryLimit) {
  for (std::size_t mb : {1, 64, 1024, 20480}) {
    const DpMemorySplit m = dpMemorySplit(mb);
    const std::uint64_t bytes = static_cast<std::uint64_t>(mb) << 20;
    EXPECT_EQ(m.storage_bytes + m.walk_bound_entries * 20, bytes) << mb;
    EXPECT_LE(m.walk_bound_entries * 20, bytes / 10) << mb;
  }
  std::mt19937 rng(12);
  const SearchProblem p = randomProblem(rng);
  SolveOptions o;
  o.budget = generousBudget(p);
  EXPECT_EQ(o.max_memory_mb, kDefaultMaxMemoryMb);
  const SolveResult r = DpSolver().solve(p, o);
  EXPECT_EQ(r.stats.at("memory_limit_mb"), static_cast<double>(kDefaultMaxMemoryMb));
  EXPECT_GT(r.stats.at("memory_mb"), 0.0);
  EXPECT_LT(r.stats.at("memory_mb"), 1.0);  // a small problem allocates little (the first block is small)
}

TEST(Dp, RejectsBadOptions) {
  std::mt19937 rng(5);
  const SearchProblem p = randomProblem(rng);
  SolveOptions o;
  o.budget = -1;
  EXPECT_THROW(DpSolver().solve(p, o), InputError);
  o.budget = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DpSolver().solve(p, o), InputError);
  o.budget = 5;
  o.min_reward = std::numeric_limits<double>::infinity();
  EXPECT_THROW(DpSolver().solve(p, o), InputError);
  o.min_reward = 0;
  o.max_memory_mb = 0;
  try {
    DpSolver().solve(p, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_memory_mb"), std::string::npos) << e.what();
  }
}

TEST(Dp, MinRewardAboveTheTotalIsInfeasible) {
  std::mt19937 rng(9);
  const SearchProblem p = randomProblem(rng);
  const SolveResult r = solveWith("dp", p, generousBudget(p), p.maxReward() + 1.0);
  EXPECT_EQ(r.status, SolveStatus::Infeasible);
  EXPECT_TRUE(r.plan.steps.empty());
  EXPECT_FALSE(r.message.empty());
}

// The DP reaches the published best known (proven optimal) rewards on the small SOP files.
TEST(DpSop, ReachesBestKnownOnSmallFiles) {
  const std::string dir = sharedDir() + "/benchmarks/sop";
  if (!std::filesystem::exists(dir + "/best_known.csv")) GTEST_SKIP() << "no " << dir << " (../shared absent)";
  const std::map<std::string, BestKnown> best = readBestKnownCsv(dir + "/best_known.csv");
  for (const std::string name : {"11berlin52", "11eil51", "14st70", "16eil76"})
    for (const std::string profit : {"p1", "p2"}) {
      const std::string file = name + "_T40_" + profit + ".sop";
      const SearchProblem p = readSop(dir + "/instances/" + file);
      SolveOptions o;
      o.budget = *p.budget;
      o.time_limit_s = 120;
      const SolveResult r = DpSolver().solve(p, o);
      EXPECT_EQ(r.status, SolveStatus::Optimal) << file;
      ASSERT_TRUE(best.count(file)) << file;
      EXPECT_DOUBLE_EQ(r.reward, best.at(file).reward) << file;
      EXPECT_LE(r.mission_time, o.budget) << file;
    }
}

// max_memory_mb binds: the search stops at the labels that fit, says so, and answers at least a
// quick heuristic pass's plan (here: at least greedy insertion's), never ProblemTooLarge.
TEST(Dp, MemoryLimitStopsWithTheBestPlanKnown) {
  const SearchProblem p = gridMission(20, 4, benchMissionSeed(20, 4));
  SolveOptions o;
  o.budget = gridMissionBudget(p);
  o.max_memory_mb = 1;
  o.time_limit_s = 600;  // the memory stops it, not the clock
  const SolveResult r = DpSolver().solve(p, o);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_EQ(r.stats.at("memory_limit_hit"), 1.0);
  EXPECT_LE(r.stats.at("memory_mb"), 1.0);  // labels, states and table within the 1 MiB
  EXPECT_GT(r.stats.at("labels"), 1000.0);  // and it used most of it
  EXPECT_NE(r.message.find("max_memory_mb"), std::string::npos) << r.message;
  EXPECT_EQ(r.stats.at("fallback_heuristic"), 1.0);
  const PlanEvaluation greedy = evaluatePlan(p, planFromNodes(p, greedyInsertion(p, o.budget)));
  EXPECT_GE(r.reward, greedy.reward - 1e-9);
  EXPECT_GT(r.reward, 0.0);
  ASSERT_TRUE(r.bound);
  EXPECT_GE(*r.bound, r.reward);
  // auto goes on past the DP's memory limit and keeps a plan.
  o.time_limit_s = 2;
  const SolveResult a = makeSolver("auto")->solve(p, o);
  EXPECT_NE(a.status, SolveStatus::Infeasible);
  EXPECT_GE(a.reward, greedy.reward - 1e-9);
  EXPECT_NE(a.auto_choice.find("memory limit"), std::string::npos) << a.auto_choice;
}
