// adaptive-milp against the independent references of stochastic_reference.h (exhaustive Bellman
// recursion, literal enumeration of every policy) and the deterministic brute force.
#include <gtest/gtest.h>

#include <atomic>
#include <limits>
#include <random>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/stochastic/adaptive_milp.h"
#include "stochastic_reference.h"
#include "test_support.h"

namespace osp {
namespace {

constexpr double kInfBudget = std::numeric_limits<double>::infinity();

// CBC's feasibility tolerances (1e-7 on rows) bound how far the MILP's values may be from exact.
bool close(double a, double b) { return std::abs(a - b) <= 1e-6 * (1.0 + std::abs(a) + std::abs(b)); }

SolveResult solveAdaptive(const SearchProblem& p, double budget, int max_looks, bool expected = false,
                          double min_reward = 0.0) {
  SolveOptions o;
  o.budget = budget;
  o.max_looks = max_looks;
  o.expected_time_constraint = expected;
  o.min_reward = min_reward;
  o.time_limit_s = 600.0;  // never the limit on these sizes: the result must be proven
  return AdaptiveMilpSolver().solve(p, o);
}

// Budgets: nothing, exactly the deterministic optimum's mission time at a generous budget (T = B
// must fit), half of it, and more than any branch can use.
std::vector<double> budgetsFor(const SearchProblem& p) {
  const double exact = test::bruteForce(p, test::generousBudget(p)).time;
  return {0.0, 0.5 * exact, exact, test::generousBudget(p)};
}

SearchProblem tinyProblem(unsigned seed, int objects = 3, int viewpoints = 2) {
  std::mt19937 rng(seed);
  test::RandomSpec spec;
  spec.max_objects = objects;
  spec.max_viewpoints = viewpoints;
  return test::randomProblem(rng, spec);
}

TEST(AdaptiveMilp, EveryBranchOptimumEqualsTheBellmanRecursion) {
  int nontrivial = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const SearchProblem p = tinyProblem(seed);
    for (double budget : budgetsFor(p))
      for (int looks : {1, 2, kUnlimitedLooks}) {
        SCOPED_TRACE("seed " + std::to_string(seed) + ", budget " + std::to_string(budget) + ", looks " +
                     std::to_string(looks));
        const test::ReferencePolicy ref = test::bellmanReference(p, budget, looks);
        const SolveResult r = solveAdaptive(p, budget, looks);
        ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
        ASSERT_TRUE(r.policy);
        EXPECT_TRUE(close(r.policy_summary.value().expected_reward, ref.value.reward))
            << r.policy_summary.value().expected_reward << " vs " << ref.value.reward;
        EXPECT_TRUE(close(r.policy_summary.value().expected_mission_time, ref.value.time))
            << r.policy_summary.value().expected_mission_time << " vs " << ref.value.time;
        const PolicyEvaluation ev = evaluatePolicy(p, *r.policy, budget, looks);
        ASSERT_TRUE(ev.valid) << ev.error;
        EXPECT_TRUE(test::near(ev.expected_reward, r.policy_summary.value().expected_reward));
        EXPECT_TRUE(test::near(ev.worst_mission_time, r.policy_summary.value().worst_mission_time));
        EXPECT_TRUE(fitsBudget(ev.worst_mission_time, budget));
        EXPECT_TRUE(evaluatePlan(p, r.plan).valid);
        ASSERT_TRUE(r.policy_summary.value().expected_reward_bound.has_value());
        EXPECT_EQ(r.policy_summary.value().policy_nodes, r.policy->nodes.size());
        EXPECT_EQ(r.policy_summary.value().branches, ev.branches);
        EXPECT_TRUE(
            close(r.policy_summary.value().expected_reward_bound.value(), r.policy_summary.value().expected_reward));
        nontrivial += ref.value.reward > 0 && !ref.policy.empty();
      }
  }
  EXPECT_GT(nontrivial, 15);  // the instances are not all "stay home"
}

// Integer times (as in SOP files): histories in another order meet in one state (same position,
// time, identified and used viewpoints), the MDP is a DAG and X_max sums over its parents.
TEST(AdaptiveMilp, IntegerTimesMergeHistoriesAndStayExact) {
  int merged = 0;
  for (unsigned seed = 41; seed <= 44; ++seed) {
    SearchProblem p = tinyProblem(seed, 3, 2);
    for (double& t : p.travelMatrix()) t = std::round(t / 3.0);
    for (auto& o : p.objects)
      for (auto& v : o.viewpoints) v.observe_time = std::round(v.observe_time);
    for (double budget : budgetsFor(p)) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", budget " + std::to_string(budget));
      const test::ReferencePolicy ref = test::bellmanReference(p, budget);
      const SolveResult r = solveAdaptive(p, budget, kUnlimitedLooks);
      ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
      EXPECT_TRUE(close(r.policy_summary.value().expected_reward, ref.value.reward))
          << r.policy_summary.value().expected_reward << " vs " << ref.value.reward;
      EXPECT_TRUE(close(r.policy_summary.value().expected_mission_time, ref.value.time))
          << r.policy_summary.value().expected_mission_time << " vs " << ref.value.time;
      EXPECT_TRUE(evaluatePolicy(p, *r.policy, budget).valid);
      merged += r.stats.at("merged_histories") > 0;
    }
  }
  EXPECT_GT(merged, 0);
}

TEST(AdaptiveMilp, WithCertainObservationsTheOptimumIsTheDeterministicOne) {
  for (unsigned seed = 11; seed <= 14; ++seed) {
    std::mt19937 rng(seed);
    test::RandomSpec spec;
    spec.max_objects = 4;
    spec.max_viewpoints = 2;
    SearchProblem p = test::randomProblem(rng, spec);
    for (auto& o : p.objects)
      for (auto& v : o.viewpoints) v.p_success = 1.0;
    for (double budget : budgetsFor(p)) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", budget " + std::to_string(budget));
      const test::BruteForceResult bf = test::bruteForce(p, budget);
      const SolveResult r = solveAdaptive(p, budget, kUnlimitedLooks);
      ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
      EXPECT_TRUE(close(r.policy_summary.value().expected_reward, bf.reward))
          << r.policy_summary.value().expected_reward << " vs " << bf.reward;
      EXPECT_TRUE(close(r.policy_summary.value().expected_mission_time, bf.time))
          << r.policy_summary.value().expected_mission_time << " vs " << bf.time;
      // Every observation succeeds: the all-success branch is the whole mission.
      const PlanEvaluation plan = evaluatePlan(p, r.plan);
      EXPECT_TRUE(close(plan.reward, bf.reward));
      EXPECT_TRUE(close(plan.mission_time, bf.time));
    }
  }
}

// The expected-time CMDP against the literal enumeration of every policy (no budget on branches).
TEST(AdaptiveMilp, ExpectedTimeVariantIsTheBestPolicyWithinTheBudgetInExpectation) {
  for (unsigned seed = 21; seed <= 24; ++seed) {
    const SearchProblem p = tinyProblem(seed, 2, 2);  // <= 4 viewpoints: every policy enumerable
    const std::vector<test::StochasticValue> all = test::enumerateAllPolicies(p, kInfBudget);
    for (double budget : budgetsFor(p)) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", budget " + std::to_string(budget));
      test::StochasticValue best{0.0, 0.0};
      for (const auto& v : all)
        if (fitsBudget(v.time, budget) && lexBetter(v.reward, v.time, best.reward, best.time)) best = v;
      const SolveResult hard = solveAdaptive(p, budget, kUnlimitedLooks);
      const SolveResult r = solveAdaptive(p, budget, kUnlimitedLooks, true);
      ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
      EXPECT_NE(r.message.find("expected mission time <= budget"), std::string::npos) << r.message;
      EXPECT_TRUE(close(r.policy_summary.value().expected_reward, best.reward))
          << r.policy_summary.value().expected_reward << " vs " << best.reward;
      EXPECT_TRUE(close(r.policy_summary.value().expected_mission_time, best.time))
          << r.policy_summary.value().expected_mission_time << " vs " << best.time;
      EXPECT_GE(
          r.policy_summary.value().expected_reward,
          hard.policy_summary.value().expected_reward - 1e-6 * (1.0 + hard.policy_summary.value().expected_reward));
      EXPECT_LE(r.policy_summary.value().expected_mission_time, budget + 1e-6 * (1.0 + budget));
      const PolicyEvaluation ev = evaluatePolicy(p, *r.policy, kInfBudget);
      ASSERT_TRUE(ev.valid) << ev.error;
      EXPECT_TRUE(test::near(ev.worst_mission_time, r.policy_summary.value().worst_mission_time));
    }
  }
}

TEST(AdaptiveMilp, MinRewardGivesTheFastestPolicyReachingItInExpectation) {
  for (unsigned seed = 31; seed <= 34; ++seed) {
    const SearchProblem p = tinyProblem(seed, 2, 2);
    const double budget = test::generousBudget(p);
    const std::vector<test::StochasticValue> all = test::enumerateAllPolicies(p, budget);
    const double target = 0.5 * test::bestOf(all).reward;
    if (!(target > 0)) continue;
    double fastest = kInfBudget;
    for (const auto& v : all)
      if (rewardReaches(v.reward, target)) fastest = std::min(fastest, v.time);
    const SolveResult r = solveAdaptive(p, budget, kUnlimitedLooks, false, target);
    ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
    EXPECT_TRUE(close(r.policy_summary.value().expected_mission_time, fastest))
        << r.policy_summary.value().expected_mission_time << " vs " << fastest;
    EXPECT_GE(r.policy_summary.value().expected_reward, target - 1e-6 * (1.0 + target));
    // More than any policy collects: infeasible.
    const SolveResult none = solveAdaptive(p, budget, kUnlimitedLooks, false, p.maxReward() + 1.0);
    EXPECT_EQ(none.status, SolveStatus::Infeasible);
  }
}

TEST(AdaptiveMilp, RefusesBadInputNamingTheField) {
  const SearchProblem p = tinyProblem(3);
  SolveOptions o;
  o.budget = 10.0;
  o.max_looks = 0;
  try {
    AdaptiveMilpSolver().solve(p, o);
    FAIL() << "max_looks 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_looks"), std::string::npos);
  }
  o.max_looks = 1;
  o.budget = -1.0;
  EXPECT_THROW(AdaptiveMilpSolver().solve(p, o), InputError);
  o.budget = std::nan("");
  EXPECT_THROW(AdaptiveMilpSolver().solve(p, o), InputError);
  o.budget = 10.0;
  o.time_limit_s = 0.0;
  EXPECT_THROW(AdaptiveMilpSolver().solve(p, o), InputError);
  o.time_limit_s = 10.0;
  o.max_states = 3;
  // The state cap answers as a limit that stopped the enumeration does (issue 25: exit 2 at 5 s,
  // a policy at 0.01 s): the heuristic's plan as a policy, saying why.
  const SolveResult capped = AdaptiveMilpSolver().solve(p, o);
  EXPECT_EQ(capped.status, SolveStatus::Feasible);
  ASSERT_TRUE(capped.policy);
  EXPECT_TRUE(evaluatePolicy(p, *capped.policy, o.budget).valid);
  EXPECT_NE(capped.message.find("max_states"), std::string::npos) << capped.message;
  o.time_limit_s = 0.01;
  const SolveResult short_limit = AdaptiveMilpSolver().solve(p, o);
  EXPECT_GE(capped.policy_summary.value().expected_reward, short_limit.policy_summary.value().expected_reward - 1e-9);
}

TEST(AdaptiveMilp, CancelledBeforeStartingAnswersTheHeuristicsPlanAndSaysSo) {
  const SearchProblem p = tinyProblem(4);
  std::atomic<bool> cancel{true};
  SolveOptions o;
  o.budget = test::generousBudget(p);
  o.cancel = &cancel;
  const SolveResult r = AdaptiveMilpSolver().solve(p, o);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  ASSERT_TRUE(r.policy);
  EXPECT_TRUE(evaluatePolicy(p, *r.policy, o.budget).valid);
  EXPECT_FALSE(r.policy->empty());  // the heuristic's plan, not staying home
  EXPECT_NE(r.message.find("cancelled"), std::string::npos) << r.message;
}

TEST(AdaptiveMilp, IsRegistered) {
  EXPECT_EQ(makeSolver("adaptive-milp")->name(), "adaptive-milp");
  const auto names = solverNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "adaptive-milp"), names.end());
}

}  // namespace
}  // namespace osp
