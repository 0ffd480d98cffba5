// The Monte-Carlo evaluator and the scalable policies of core/stochastic/{online_policies,simulate}:
// Monte-Carlo means against exact expectations (evaluatePolicy, bellmanReference, an enumeration of
// outcomes), the budget on every branch (non-metric matrices), p = 1 against the deterministic
// optimum, and the multi-look reduction's claims against the exact open-loop value.
#include <gtest/gtest.h>

#include <random>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/stochastic/online_policies.h"
#include "object_search_planner/core/stochastic/simulate.h"
#include "stochastic_reference.h"
#include "test_support.h"

namespace osp {
namespace {

OnlinePolicyOptions exactOptions(double budget, int max_looks = kUnlimitedLooks) {
  OnlinePolicyOptions o;
  o.budget = budget;
  o.max_looks = max_looks;
  o.solver = "dp";  // exact and deterministic: the same plan for the same problem
  o.time_limit_s = 60.0;
  return o;
}

SimulationResult runMonteCarlo(const SearchProblem& p, OnlinePolicy& policy, double budget, int runs,
                               int max_looks = kUnlimitedLooks, std::uint64_t seed = 7) {
  SimulationOptions s;
  s.budget = budget;
  s.max_looks = max_looks;
  s.runs = runs;
  s.seed = seed;
  return simulate(p, policy, s);
}

// Within five standard errors (the seed is fixed: deterministic), exactly when the reward is constant.
void expectAgrees(const SimulationResult& mc, double exact, const std::string& what) {
  EXPECT_LE(std::abs(mc.mean_reward - exact), 5.0 * mc.std_error + 1e-9)
      << what << ": Monte Carlo " << mc.mean_reward << " +- " << mc.std_error << ", exact " << exact;
}

double tinyBudget(std::mt19937& rng) { return std::uniform_real_distribution<double>(8.0, 35.0)(rng); }

const std::vector<std::string> kPlanningPolicies = {"replan", "replan-multi", "open-loop", "rollout"};

TEST(StochasticSim, PolicyTreesMonteCarloMeanAgreesWithTheExactExpectation) {
  std::mt19937 rng(11);
  int compared = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const SearchProblem p = test::randomProblem(rng, {3, 2});
    const double budget = tinyBudget(rng);
    const int max_looks = trial % 3 == 0 ? 1 : kUnlimitedLooks;
    const test::ReferencePolicy ref = test::bellmanReference(p, budget, max_looks);
    const PolicyEvaluation ev = evaluatePolicy(p, ref.policy, budget, max_looks);
    ASSERT_TRUE(ev.valid) << ev.error;
    auto tree = makeOnlinePolicy("adaptive", p, exactOptions(budget, max_looks), &ref.policy);
    const SimulationResult mc = runMonteCarlo(p, *tree, budget, 4000, max_looks);
    expectAgrees(mc, ev.expected_reward, "bellman trial " + std::to_string(trial));
    EXPECT_LE(std::abs(mc.mean_mission_time - ev.expected_mission_time), 0.05 * ev.expected_mission_time + 1e-9);
    EXPECT_EQ(mc.budget_violations, 0);
    EXPECT_LE(mc.max_mission_time, ev.worst_mission_time + 1e-9);
    // The enumeration of outcomes replays the same policy exactly.
    const ExactOutcome en = enumerateOutcomes(p, *tree, budget, max_looks);
    EXPECT_TRUE(test::near(en.expected_reward, ev.expected_reward))
        << en.expected_reward << " vs " << ev.expected_reward;
    EXPECT_TRUE(test::near(en.expected_mission_time, ev.expected_mission_time));
    EXPECT_TRUE(test::near(en.worst_mission_time, ev.worst_mission_time));
    EXPECT_EQ(en.over_budget_probability, 0.0);

    // A deterministic plan as a tree: its value is sum r p.
    SolveOptions so;
    so.budget = budget;
    const SolveResult dp = makeSolver("dp")->solve(p, so);
    const Policy from_plan = policyFromPlan(p, dp.plan);
    auto plan_tree = makeOnlinePolicy("adaptive", p, exactOptions(budget), &from_plan);
    const SimulationResult mc_plan = runMonteCarlo(p, *plan_tree, budget, 4000);
    expectAgrees(mc_plan, dp.reward, "policyFromPlan trial " + std::to_string(trial));
    EXPECT_EQ(mc_plan.budget_violations, 0);
    compared += ev.expected_reward > 0;
  }
  EXPECT_GE(compared, 8);  // most instances have something within the budget
}

TEST(StochasticSim, MonteCarloIsReproducibleForASeed) {
  std::mt19937 rng(5);
  const SearchProblem p = test::randomProblem(rng, {4, 3});
  const double budget = 30.0;
  auto a = makeOnlinePolicy("replan", p, exactOptions(budget));
  auto b = makeOnlinePolicy("replan", p, exactOptions(budget));
  const SimulationResult ra = runMonteCarlo(p, *a, budget, 200, kUnlimitedLooks, 3);
  const SimulationResult rb = runMonteCarlo(p, *b, budget, 200, kUnlimitedLooks, 3);
  EXPECT_EQ(ra.mean_reward, rb.mean_reward);
  EXPECT_EQ(ra.mean_mission_time, rb.mean_mission_time);
  EXPECT_EQ(ra.decisions, rb.decisions);
}

// issue 25: object_search_evaluate --runs 1e8 grew past 1 GB keeping every run's reward. The
// streamed statistics (keep_run_rewards false) equal those computed from the kept rewards.
TEST(StochasticSim, StreamedStatisticsEqualTheOnesFromEveryRun) {
  std::mt19937 rng(9);
  const SearchProblem p = test::randomProblem(rng, {4, 3});
  const double budget = 30.0;
  SimulationOptions s;
  s.budget = budget;
  s.runs = 500;
  auto a = makeOnlinePolicy("replan", p, exactOptions(budget));
  const SimulationResult kept = simulate(p, *a, s);
  ASSERT_EQ(kept.run_rewards.size(), 500u);
  s.keep_run_rewards = false;
  auto b = makeOnlinePolicy("replan", p, exactOptions(budget));
  const SimulationResult streamed = simulate(p, *b, s);
  EXPECT_TRUE(streamed.run_rewards.empty());
  double mean = 0.0, ss = 0.0;  // two-pass, from the kept rewards
  for (double x : kept.run_rewards) mean += x / 500.0;
  for (double x : kept.run_rewards) ss += (x - mean) * (x - mean);
  EXPECT_NEAR(streamed.mean_reward, mean, 1e-12);
  EXPECT_NEAR(streamed.std_error, std::sqrt(ss / 499.0 / 500.0), 1e-12);
  EXPECT_EQ(streamed.mean_mission_time, kept.mean_mission_time);
}

TEST(StochasticSim, NoPolicyEverExceedsTheBudgetOnNonMetricMatrices) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 24; ++trial) {
    const SearchProblem p = test::randomProblem(rng, {4, 2});  // asymmetric, zero and long arcs
    const double budget = tinyBudget(rng);
    const int max_looks = trial % 2 ? 1 : kUnlimitedLooks;
    for (const std::string& name : kPlanningPolicies) {
      auto policy = makeOnlinePolicy(name, p, exactOptions(budget, max_looks));
      const ExactOutcome en = enumerateOutcomes(p, *policy, budget, max_looks);
      EXPECT_EQ(en.over_budget_probability, 0.0) << name << " trial " << trial;
      EXPECT_TRUE(fitsBudget(en.worst_mission_time, budget))
          << name << " trial " << trial << ": " << en.worst_mission_time;
      const SimulationResult mc = runMonteCarlo(p, *policy, budget, 300, max_looks);
      EXPECT_EQ(mc.budget_violations, 0) << name << " trial " << trial;
      expectAgrees(mc, en.expected_reward, name + " trial " + std::to_string(trial));
    }
    const test::ReferencePolicy ref = test::bellmanReference(p, budget, max_looks);
    auto tree = makeOnlinePolicy("adaptive", p, exactOptions(budget, max_looks), &ref.policy);
    EXPECT_EQ(runMonteCarlo(p, *tree, budget, 300, max_looks).budget_violations, 0);
  }
}

TEST(StochasticSim, OnShortestPathTimesNoPolicyBeatsTheOptimalAdaptiveOne) {
  // Passing a skipped viewpoint is a move a Policy tree does not have; on a matrix closed under
  // shortest paths it never helps, and every policy here is one of the trees Bellman searches.
  std::mt19937 rng(29);
  for (int trial = 0; trial < 24; ++trial) {
    SearchProblem p = test::randomProblem(rng, {4, 2});
    closeUnderShortestPaths(p);
    const int n = static_cast<int>(p.numNodes());
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c) ASSERT_LE(p.travel(a, c), p.travel(a, b) + p.travel(b, c) + 1e-12);
    const double budget = tinyBudget(rng);
    const int max_looks = trial % 2 ? 1 : kUnlimitedLooks;
    const test::ReferencePolicy ref = test::bellmanReference(p, budget, max_looks);
    for (const std::string& name : kPlanningPolicies) {
      auto policy = makeOnlinePolicy(name, p, exactOptions(budget, max_looks));
      const ExactOutcome en = enumerateOutcomes(p, *policy, budget, max_looks);
      EXPECT_LE(en.expected_reward, ref.value.reward + 1e-9) << name << " trial " << trial;
      EXPECT_EQ(en.over_budget_probability, 0.0) << name << " trial " << trial;
    }
  }
}

// A -> a1 (p 0.5) -> a2 (p 0.5) -> C: once a1 identifies A, the direct arc a1 -> c (10 s) is
// longer than passing a2 without observing (2 s); home from a1 or a2 is far.
SearchProblem skipTrap() {
  SearchProblem p;
  p.objects = {{"A", 1.0, {{{0, 0, 0}, 1.0, 0.5}, {{0, 0, 0}, 1.0, 0.5}}}, {"C", 1.0, {{{0, 0, 0}, 1.0, 1.0}}}};
  p.finalize();
  const int n = static_cast<int>(p.numNodes());
  for (int u = 0; u < n; ++u)
    for (int w = 0; w < n; ++w) p.setTravel(u, w, u == w ? 0.0 : 100.0);
  const int a1 = p.node(0, 0), a2 = p.node(0, 1), c = p.node(1, 0);
  p.setTravel(0, a1, 1.0);
  p.setTravel(0, a2, 3.0);
  p.setTravel(a1, a2, 1.0);
  p.setTravel(a2, c, 1.0);
  p.setTravel(a1, c, 10.0);
  p.setTravel(c, 0, 1.0);
  return p;
}

TEST(StochasticSim, SkippingALookNeverLengthensTheRoute) {
  const SearchProblem p = skipTrap();
  const double budget = 7.0;  // 0 -> a1 -> a2 -> c -> 0 with three observations, exactly
  const MultiLookPlan plan = planMultiLook(p, MissionState::start(p), exactOptions(budget));
  ASSERT_EQ(plan.route, (std::vector<int>{p.node(0, 0), p.node(0, 1), p.node(1, 0)}));
  EXPECT_TRUE(test::near(plan.open_loop_value, 0.75 + 1.0));
  for (const std::string name : {"open-loop", "replan-multi"}) {
    auto policy = makeOnlinePolicy(name, p, exactOptions(budget));
    const ExactOutcome en = enumerateOutcomes(p, *policy, budget);
    EXPECT_TRUE(test::near(en.expected_reward, 1.75)) << name << ": " << en.expected_reward;
    EXPECT_TRUE(fitsBudget(en.worst_mission_time, budget)) << name << ": " << en.worst_mission_time;
    // Found at a1: a2 passed without its observation second: 6 s; otherwise 7 s.
    EXPECT_TRUE(test::near(en.expected_mission_time, 0.5 * 6.0 + 0.5 * 7.0))
        << name << ": " << en.expected_mission_time;
  }
}

TEST(StochasticSim, WithEveryPEqualToOneEveryPolicyCollectsTheDeterministicOptimum) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 8; ++trial) {
    test::RandomSpec spec{5, 3, true};
    const SearchProblem p = test::randomProblem(rng, spec);
    const double budget = tinyBudget(rng);
    SolveOptions so;
    so.budget = budget;
    const SolveResult dp = makeSolver("dp")->solve(p, so);
    for (const std::string& name : kPlanningPolicies) {
      auto policy = makeOnlinePolicy(name, p, exactOptions(budget));
      const SimulationResult mc = runMonteCarlo(p, *policy, budget, 20);
      EXPECT_TRUE(test::near(mc.mean_reward, dp.reward))
          << name << " trial " << trial << ": " << mc.mean_reward << " vs " << dp.reward;
      EXPECT_EQ(mc.std_error, 0.0);
      EXPECT_EQ(mc.budget_violations, 0);
    }
    const Policy from_plan = policyFromPlan(p, dp.plan);
    auto tree = makeOnlinePolicy("adaptive", p, exactOptions(budget), &from_plan);
    EXPECT_TRUE(test::near(runMonteCarlo(p, *tree, budget, 20).mean_reward, dp.reward));
    if (p.numViewpoints() <= 7) {
      const test::ReferencePolicy ref = test::bellmanReference(p, budget);
      EXPECT_TRUE(test::near(ref.value.reward, dp.reward));
      auto bellman = makeOnlinePolicy("adaptive", p, exactOptions(budget), &ref.policy);
      EXPECT_TRUE(test::near(runMonteCarlo(p, *bellman, budget, 20).mean_reward, dp.reward));
    }
  }
}

TEST(StochasticSim, ReplanOnADeterministicProblemEqualsSolvingOnce) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 8; ++trial) {
    test::RandomSpec spec{6, 3, true};
    const SearchProblem p = test::randomProblem(rng, spec);
    const double budget = tinyBudget(rng);
    SolveOptions so;
    so.budget = budget;
    const SolveResult once = makeSolver("dp")->solve(p, so);
    auto replan = makeOnlinePolicy("replan", p, exactOptions(budget));
    const ExactOutcome en = enumerateOutcomes(p, *replan, budget);
    EXPECT_EQ(en.branches, 1u);
    EXPECT_TRUE(test::near(en.expected_reward, once.reward)) << en.expected_reward << " vs " << once.reward;
    // The optimum's rest is optimal from every state it passes (lexicographic: also its time).
    EXPECT_TRUE(test::near(en.expected_mission_time, once.mission_time))
        << en.expected_mission_time << " vs " << once.mission_time;
  }
}

TEST(StochasticSim, MultiLookClaimIsALowerBoundOfTheExactOpenLoopValueAndExactWhenItKeepsItsLooks) {
  std::mt19937 rng(53);
  int exact_claims = 0, multi_look_routes = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const SearchProblem p = test::randomProblem(rng, {4, 3});
    const double budget = tinyBudget(rng) + 10.0;
    const OnlinePolicyOptions o = exactOptions(budget);
    const MultiLookPlan plan = planMultiLook(p, MissionState::start(p), o);
    auto open_loop = makeOnlinePolicy("open-loop", p, o);
    const ExactOutcome en = enumerateOutcomes(p, *open_loop, budget);
    // The open-loop policy executes that route; its exact value is the formula's.
    EXPECT_TRUE(test::near(en.expected_reward, plan.open_loop_value))
        << en.expected_reward << " vs " << plan.open_loop_value;
    EXPECT_EQ(en.over_budget_probability, 0.0);
    EXPECT_LE(plan.claimed_value, plan.open_loop_value + 1e-9);
    if (plan.claim_exact) {
      EXPECT_TRUE(test::near(plan.claimed_value, plan.open_loop_value))
          << plan.claimed_value << " vs " << plan.open_loop_value;
      ++exact_claims;
    }
    std::vector<int> looks(p.numObjects(), 0);
    for (int node : plan.route) ++looks[p.objectOf(node)];
    multi_look_routes += *std::max_element(looks.begin(), looks.end()) > 1;
    // Its first round is the one-look problem: never below the one-look optimum.
    SolveOptions so;
    so.budget = budget;
    EXPECT_GE(plan.open_loop_value, makeSolver("dp")->solve(p, so).reward - 1e-9);
  }
  EXPECT_GE(exact_claims, 10);
  EXPECT_GE(multi_look_routes, 3);  // the rounds do add second looks
}

TEST(StochasticSim, RemainingProblemStartsAtTheCurrentNodeWithoutWhatIsDone) {
  std::mt19937 rng(61);
  const SearchProblem p = test::randomProblem(rng, {5, 3});
  MissionState s = MissionState::start(p);
  s.here = p.node(0, 0);
  s.used[s.here] = 1;
  s.looks[0] = 1;
  s.identified[p.numObjects() - 1] = 1;
  s.time_used = 3.0;
  const RemainingProblem r = remainingProblem(p, s, kUnlimitedLooks);
  std::size_t expected_nodes = 1;
  for (int v = 1; v < static_cast<int>(p.numNodes()); ++v) expected_nodes += !s.used[v] && !s.identified[p.objectOf(v)];
  ASSERT_EQ(r.problem.numNodes(), expected_nodes);
  for (int k = 1; k < static_cast<int>(r.problem.numNodes()); ++k) {
    const int orig = r.original_node[k];
    EXPECT_EQ(r.problem.travel(0, k), p.travel(s.here, orig));
    EXPECT_EQ(r.problem.travel(k, 0), p.travel(orig, 0));
    EXPECT_EQ(r.problem.viewpointAt(k).p_success, p.viewpointAt(orig).p_success);
    EXPECT_NE(orig, s.here);
    EXPECT_FALSE(s.identified[p.objectOf(orig)]);
  }
  // With one look per object, the looked-at object is gone too.
  const RemainingProblem one = remainingProblem(p, s, 1);
  for (int k = 1; k < static_cast<int>(one.problem.numNodes()); ++k) EXPECT_NE(p.objectOf(one.original_node[k]), 0);
}

TEST(StochasticSim, BadInputIsRefused) {
  std::mt19937 rng(3);
  const SearchProblem p = test::randomProblem(rng);
  EXPECT_THROW(makeOnlinePolicy("nope", p, exactOptions(10)), InputError);
  EXPECT_THROW(makeOnlinePolicy("adaptive", p, exactOptions(10)), InputError);  // no tree
  OnlinePolicyOptions bad_solver = exactOptions(10);
  bad_solver.solver = "nope";
  EXPECT_THROW(makeOnlinePolicy("replan", p, bad_solver), InputError);
  auto policy = makeOnlinePolicy("replan", p, exactOptions(10));
  EXPECT_THROW(runMonteCarlo(p, *policy, 10, 0), InputError);
}

}  // namespace
}  // namespace osp
