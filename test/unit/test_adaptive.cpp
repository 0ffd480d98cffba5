// The adaptive solver against the independent references of stochastic_reference.h (exhaustive
// Bellman recursion, literal enumeration of every policy) on tiny non-metric instances, the
// deterministic optimum when p = 1, budgets exactly at a branch's time, looks caps, the
// lexicographic tie-break, bad input, the size cap, cancel, and an integer-time SOP instance.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <random>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/stochastic/adaptive.h"
#include "object_search_planner/io/plan_json.h"
#include "object_search_planner/io/sop_format.h"
#include "stochastic_reference.h"
#include "test_support.h"

namespace osp {
namespace {

using test::near;

SolveResult runAdaptive(const SearchProblem& p, double budget, int max_looks = kUnlimitedLooks) {
  SolveOptions o;
  o.budget = budget;
  o.max_looks = max_looks;
  o.time_limit_s = 600;
  return AdaptiveSolver().solve(p, o);
}

// The result's policy obeys every rule on every branch and its stats are its own evaluation.
void expectConsistent(const SearchProblem& p, const SolveResult& r, double budget, int max_looks,
                      const std::string& what) {
  ASSERT_TRUE(r.policy) << what;
  const PolicyEvaluation ev = evaluatePolicy(p, *r.policy, budget, max_looks);
  ASSERT_TRUE(ev.valid) << what << ": " << ev.error;
  EXPECT_TRUE(fitsBudget(ev.worst_mission_time, budget)) << what;
  EXPECT_DOUBLE_EQ(r.policy_summary.value().expected_reward, ev.expected_reward) << what;
  EXPECT_DOUBLE_EQ(r.policy_summary.value().expected_mission_time, ev.expected_mission_time) << what;
  EXPECT_DOUBLE_EQ(r.policy_summary.value().worst_mission_time, ev.worst_mission_time) << what;
  EXPECT_DOUBLE_EQ(r.policy_summary.value().expected_looks, ev.expected_looks) << what;
  EXPECT_EQ(r.policy_summary.value().policy_nodes, r.policy->nodes.size()) << what;
  EXPECT_EQ(r.policy_summary.value().branches, ev.branches) << what;
  EXPECT_FALSE(r.policy_summary.value().expected_reward_bound) << what;  // the DP has none to give
  const Plan branch = allSuccessBranch(*r.policy);
  ASSERT_EQ(branch.steps.size(), r.plan.steps.size()) << what;
  for (std::size_t k = 0; k < branch.steps.size(); ++k) {
    EXPECT_EQ(branch.steps[k].object, r.plan.steps[k].object) << what;
    EXPECT_EQ(branch.steps[k].viewpoint, r.plan.steps[k].viewpoint) << what;
  }
  const PlanEvaluation pe = evaluatePlan(p, r.plan);
  EXPECT_TRUE(near(r.reward, pe.reward)) << what;
  EXPECT_TRUE(near(r.mission_time, pe.mission_time)) << what;
}

// Budgets 0, exactly some branch's time (the longest and the all-success branch of the optimal
// policy at a huge budget, a one-look plan's time) and huge.
std::vector<double> budgetsFor(const SearchProblem& p) {
  const double huge = test::generousBudget(p);
  std::vector<double> budgets = {0.0, huge};
  const test::ReferencePolicy ref = test::bellmanReference(p, huge);
  const PolicyEvaluation ev = evaluatePolicy(p, ref.policy, huge);
  budgets.push_back(ev.worst_mission_time);
  budgets.push_back(evaluatePlan(p, allSuccessBranch(ref.policy)).mission_time);
  budgets.push_back(0.5 * ev.worst_mission_time);
  const test::BruteForceResult bf = test::bruteForce(p, 0.7 * ev.worst_mission_time);
  if (bf.found) budgets.push_back(bf.time);
  return budgets;
}

TEST(Adaptive, EqualsTheBellmanRecursionOnRandomNonMetricInstances) {
  std::mt19937 rng(11);
  test::RandomSpec spec;
  spec.max_objects = 3;
  spec.max_viewpoints = 2;
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const SearchProblem p = test::randomProblem(rng, spec);
    for (double budget : budgetsFor(p))
      for (int looks : {1, 2, kUnlimitedLooks}) {
        const std::string what =
            "trial " + std::to_string(trial) + " budget " + std::to_string(budget) + " looks " + std::to_string(looks);
        const test::ReferencePolicy ref = test::bellmanReference(p, budget, looks);
        const SolveResult r = runAdaptive(p, budget, looks);
        EXPECT_EQ(r.status, SolveStatus::Optimal) << what;
        expectConsistent(p, r, budget, looks, what);
        EXPECT_TRUE(near(r.policy_summary.value().expected_reward, ref.value.reward))
            << what << ": " << r.policy_summary.value().expected_reward << " vs " << ref.value.reward;
        EXPECT_TRUE(near(r.policy_summary.value().expected_mission_time, ref.value.time))
            << what << ": " << r.policy_summary.value().expected_mission_time << " vs " << ref.value.time;
        ++compared;
      }
  }
  EXPECT_GT(compared, 500);
}

TEST(Adaptive, EqualsTheBestOfAllPoliciesEnumerated) {
  std::mt19937 rng(12);
  test::RandomSpec spec;
  spec.max_objects = 3;
  spec.max_viewpoints = 2;
  int compared = 0;
  for (int trial = 0; compared < 150 && trial < 200; ++trial) {
    const SearchProblem p = test::randomProblem(rng, spec);
    if (p.numViewpoints() > 4) continue;
    for (double budget : budgetsFor(p))
      for (int looks : {1, 2, kUnlimitedLooks}) {
        const std::string what = "trial " + std::to_string(trial) + " budget " + std::to_string(budget);
        const test::StochasticValue best = test::bestOf(test::enumerateAllPolicies(p, budget, looks));
        const SolveResult r = runAdaptive(p, budget, looks);
        expectConsistent(p, r, budget, looks, what);
        EXPECT_TRUE(near(r.policy_summary.value().expected_reward, best.reward)) << what;
        EXPECT_TRUE(near(r.policy_summary.value().expected_mission_time, best.time)) << what;
        ++compared;
      }
  }
  EXPECT_GE(compared, 150);
}

TEST(Adaptive, CertainIdentificationIsTheDeterministicOptimum) {
  std::mt19937 rng(13);
  test::RandomSpec spec;
  spec.max_objects = 5;
  spec.max_viewpoints = 3;
  for (int trial = 0; trial < 40; ++trial) {
    SearchProblem p = test::randomProblem(rng, spec);
    for (auto& o : p.objects)
      for (auto& v : o.viewpoints) v.p_success = 1.0;
    const double budget = 0.3 * test::generousBudget(p) * (trial % 4) / 3.0;
    const test::BruteForceResult bf = test::bruteForce(p, budget);
    const SolveResult r = runAdaptive(p, budget);
    expectConsistent(p, r, budget, kUnlimitedLooks, "trial " + std::to_string(trial));
    EXPECT_TRUE(near(r.policy_summary.value().expected_reward, bf.reward)) << trial;
    EXPECT_TRUE(near(r.policy_summary.value().expected_mission_time, bf.time)) << trial;
    EXPECT_TRUE(near(r.reward, bf.reward)) << trial;  // the all-success branch is the whole policy
  }
}

// With one look per object both outcomes leave the same state (the object is done), so no policy
// can adapt: the optimum is the deterministic one on rewards r p, and the DAG is a chain.
TEST(Adaptive, OneLookIsTheDeterministicOptimumAsAChain) {
  std::mt19937 rng(19);
  test::RandomSpec spec;
  spec.max_objects = 5;
  spec.max_viewpoints = 3;
  for (int trial = 0; trial < 40; ++trial) {
    const SearchProblem p = test::randomProblem(rng, spec);
    const double budget = 0.3 * test::generousBudget(p) * (trial % 4) / 3.0;
    const test::BruteForceResult bf = test::bruteForce(p, budget);
    const SolveResult r = runAdaptive(p, budget, 1);
    expectConsistent(p, r, budget, 1, "trial " + std::to_string(trial));
    EXPECT_TRUE(near(r.policy_summary.value().expected_reward, bf.reward)) << trial;
    EXPECT_TRUE(near(r.policy_summary.value().expected_mission_time, bf.time)) << trial;
    EXPECT_EQ(r.policy->nodes.size(), r.plan.steps.size()) << trial;
  }
}

TEST(Adaptive, NeverBelowTheDeterministicOptimumAndLooksOnlyHelp) {
  std::mt19937 rng(14);
  test::RandomSpec spec;
  spec.max_objects = 4;
  spec.max_viewpoints = 3;
  for (int trial = 0; trial < 40; ++trial) {
    const SearchProblem p = test::randomProblem(rng, spec);
    const double budget = 0.25 * test::generousBudget(p) * (trial % 5) / 4.0;
    const test::BruteForceResult bf = test::bruteForce(p, budget);  // one look per object, r p summed
    double previous = -1.0;
    for (int looks : {1, 2, 3}) {
      const SolveResult r = runAdaptive(p, budget, looks);
      expectConsistent(p, r, budget, looks, "trial " + std::to_string(trial));
      const double value = r.policy_summary.value().expected_reward;
      EXPECT_GE(value, bf.reward - 1e-9) << trial;
      EXPECT_GE(value, previous - 1e-9) << trial << " looks " << looks;
      previous = value;
    }
  }
}

// One object, two certain viewpoints: the near one (2 s there and back) and the far one (10 s).
// Equal expected reward, so the lower expected mission time.
TEST(Adaptive, EqualRewardGoesToTheLowerExpectedTime) {
  SearchProblem p;
  p.objects = {{"a", 1.0, {{{5, 0, 0}, 0.0, 1.0}, {{1, 0, 0}, 0.0, 1.0}}}};
  p.finalize();
  const SolveResult r = runAdaptive(p, 100.0);
  ASSERT_EQ(r.plan.steps.size(), 1u);
  EXPECT_EQ(r.plan.steps[0].viewpoint, 1);
  EXPECT_TRUE(near(r.policy_summary.value().expected_mission_time, 2.0));

  // Stochastic: the near viewpoint p = 0.5, the far one 0.5 too. Looking near first and far on a
  // miss, or far first and near on a miss, collect the same 0.75; near first is faster on average.
  p.objects[0].viewpoints[0].p_success = 0.5;
  p.objects[0].viewpoints[1].p_success = 0.5;
  const SolveResult s = runAdaptive(p, 100.0);
  EXPECT_TRUE(near(s.policy_summary.value().expected_reward, 0.75));
  ASSERT_FALSE(s.plan.steps.empty());
  EXPECT_EQ(s.plan.steps[0].viewpoint, 1);
  EXPECT_TRUE(near(s.policy_summary.value().expected_mission_time, 0.5 * 2.0 + 0.5 * (1.0 + 4.0 + 5.0)));
  // More reward beats less time: with a budget of 10 both looks fit; with 9.99 only one does.
  EXPECT_TRUE(near(runAdaptive(p, 10.0).policy_summary.value().expected_reward, 0.75));
  EXPECT_TRUE(near(runAdaptive(p, 9.99).policy_summary.value().expected_reward, 0.5));
}

// A viewpoint whose direct way home is long but which reaches home through another viewpoint:
// feasibility is recursive (the other viewpoint must still be unused on every branch).
TEST(Adaptive, NonMetricWayHomeThroughAnotherViewpoint) {
  SearchProblem p;
  p.objects = {{"a", 1.0, {{{1, 0, 0}, 0.0, 0.5}}}, {"b", 1.0, {{{2, 0, 0}, 0.0, 0.5}}}};
  p.finalize();
  const int a = p.node(0, 0), b = p.node(1, 0);
  p.setTravel(0, a, 1.0);
  p.setTravel(a, 0, 50.0);
  p.setTravel(a, b, 1.0);
  p.setTravel(b, 0, 1.0);
  p.setTravel(0, b, 1.0);
  p.setTravel(b, a, 50.0);
  const SolveResult r = runAdaptive(p, 3.0);
  expectConsistent(p, r, 3.0, kUnlimitedLooks, "via b");
  EXPECT_TRUE(near(r.policy_summary.value().expected_reward, 1.0));  // a then b on every branch
  EXPECT_TRUE(near(r.policy_summary.value().worst_mission_time, 3.0));
  EXPECT_TRUE(near(r.policy_summary.value().expected_reward, test::bellmanReference(p, 3.0).value.reward));
}

TEST(Adaptive, RefusesBadInput) {
  std::mt19937 rng(15);
  const SearchProblem p = test::randomProblem(rng);
  SolveOptions o;
  o.budget = -1.0;
  EXPECT_THROW(AdaptiveSolver().solve(p, o), InputError);
  o.budget = 10.0;
  o.max_looks = 0;
  EXPECT_THROW(AdaptiveSolver().solve(p, o), InputError);
  o.max_looks = -3;
  EXPECT_THROW(AdaptiveSolver().solve(p, o), InputError);
  o.max_looks = kUnlimitedLooks;
  o.min_reward = 1.0;
  EXPECT_THROW(AdaptiveSolver().solve(p, o), InputError);
  o.min_reward = 0.0;
  o.expected_time_constraint = true;
  EXPECT_THROW(AdaptiveSolver().solve(p, o), InputError);
}

TEST(Adaptive, RefusesAboveTheStateCap) {
  std::mt19937 rng(16);
  test::RandomSpec spec;
  spec.max_objects = 6;
  SearchProblem p = test::randomProblem(rng, spec);
  while (p.numViewpoints() < 8) p = test::randomProblem(rng, spec);
  SolveOptions o;
  o.budget = test::generousBudget(p);
  o.max_states = 50;
  EXPECT_THROW(AdaptiveSolver().solve(p, o), ProblemTooLarge);

  SearchProblem wide;  // 59 viewpoints: more than a state key holds
  for (int i = 0; i < 59; ++i) wide.objects.push_back({"o" + std::to_string(i), 1.0, {{{1.0 * i, 0, 0}, 0.0, 0.5}}});
  wide.finalize();
  o.max_states = 0;
  try {
    AdaptiveSolver().solve(wide, o);
    ADD_FAILURE() << "59 viewpoints accepted";
  } catch (const ProblemTooLarge& e) {
    EXPECT_NE(std::string(e.what()).find("58 viewpoints"), std::string::npos) << e.what();
  }
}

// max_memory_mb = 1 holds 1365 value pieces (adaptiveMemoryCap): a problem that needs more
// answers the one-look fallback, says so naming max_memory_mb, and stays within it; with the
// default limit the same problem is solved exactly with more pieces than that.
TEST(Adaptive, MemoryLimitReturnsAValidOneLookPolicyAndSaysSo) {
  EXPECT_EQ(adaptiveMemoryCap(1), ((std::size_t{1} << 20) - (std::size_t{1} << 16) * 12) / 192);
  EXPECT_EQ(adaptiveMemoryCap(0), 0u);
  std::mt19937 rng(19);
  test::RandomSpec spec;
  spec.max_objects = 6;
  SearchProblem p;
  SolveOptions o;
  o.max_memory_mb = 1;
  SolveResult r;
  for (int tries = 0; tries < 100; ++tries) {  // the first problem that needs more than 1 MiB
    p = test::randomProblem(rng, spec);
    if (p.numViewpoints() < 10) continue;
    o.budget = 0.6 * test::generousBudget(p);
    r = AdaptiveSolver().solve(p, o);
    if (r.stats.at("memory_limit_hit") == 1.0) break;
  }
  ASSERT_EQ(r.stats.at("memory_limit_hit"), 1.0);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_NE(r.message.find("max_memory_mb = 1"), std::string::npos) << r.message;
  EXPECT_LE(r.stats.at("value_pieces"), static_cast<double>(adaptiveMemoryCap(1)));
  EXPECT_LE(r.stats.at("memory_mb"), 1.0);
  expectConsistent(p, r, o.budget, kUnlimitedLooks, "memory limit");
  o.max_memory_mb = kDefaultMaxMemoryMb;
  const SolveResult exact = AdaptiveSolver().solve(p, o);
  EXPECT_EQ(exact.status, SolveStatus::Optimal);
  EXPECT_EQ(exact.stats.at("memory_limit_hit"), 0.0);
  EXPECT_GT(exact.stats.at("value_pieces"), static_cast<double>(adaptiveMemoryCap(1)));
  EXPECT_LE(r.policy_summary.value().expected_reward, exact.policy_summary.value().expected_reward + 1e-9);
  // max_states below the memory cap still refuses, as before.
  o.max_states = 50;
  EXPECT_THROW(AdaptiveSolver().solve(p, o), ProblemTooLarge);
}

TEST(Adaptive, CancelledReturnsAValidOneLookPolicy) {
  std::mt19937 rng(17);
  test::RandomSpec spec;
  spec.max_objects = 6;
  const SearchProblem p = test::randomProblem(rng, spec);
  std::atomic<bool> stop{true};
  SolveOptions o;
  o.budget = 0.3 * test::generousBudget(p);
  o.cancel = &stop;
  const SolveResult r = AdaptiveSolver().solve(p, o);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_NE(r.message.find("cancelled"), std::string::npos) << r.message;
  expectConsistent(p, r, o.budget, kUnlimitedLooks, "cancelled");
}

// A limit far below one clock check's worth of work (1024 expansions): the one-look fallback.
TEST(Adaptive, TimeLimitReturnsAValidOneLookPolicy) {
  std::mt19937 rng(18);
  test::RandomSpec spec;
  spec.max_objects = 6;
  SearchProblem p = test::randomProblem(rng, spec);
  while (p.numViewpoints() < 12) p = test::randomProblem(rng, spec);
  SolveOptions o;
  o.budget = 0.5 * test::generousBudget(p);
  o.time_limit_s = 1e-6;
  const SolveResult r = AdaptiveSolver().solve(p, o);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_NE(r.message.find("time limit"), std::string::npos) << r.message;
  expectConsistent(p, r, o.budget, kUnlimitedLooks, "time limit");
  EXPECT_GT(r.policy_summary.value().expected_reward, 0.0);
}

// The first `objects` objects of an SOP file (integer CEIL_2D times) with their first two
// viewpoints, identification probabilities 0.4-0.9.
SearchProblem sopExcerpt(const SearchProblem& full, int objects) {
  SearchProblem p;
  p.name = full.name;
  p.start = full.start;
  std::vector<int> kept = {0};
  for (int i = 0; i < objects; ++i) {
    SearchObject o = full.objects[i];
    o.viewpoints.resize(std::min<std::size_t>(2, o.viewpoints.size()));
    for (std::size_t v = 0; v < o.viewpoints.size(); ++v) {
      o.viewpoints[v].p_success = 0.4 + 0.1 * ((i + 2 * v) % 6);
      kept.push_back(full.node(i, static_cast<int>(v)));
    }
    p.objects.push_back(o);
  }
  const std::size_t n = kept.size();
  p.travelMatrix().assign(n * n, 0.0);
  p.finalize();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      p.setTravel(static_cast<int>(a), static_cast<int>(b), full.travel(kept[a], kept[b]));
  return p;
}

TEST(Adaptive, IntegerTimeSopInstance) {
  const std::string file = test::sharedDir() + "/benchmarks/sop/instances/11berlin52_T40_p1.sop";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file << " (../shared absent)";
  const SearchProblem full = readSop(file);
  const SearchProblem p = sopExcerpt(full, static_cast<int>(full.numObjects()));
  validateProblem(p);
  const double budget = *full.budget;
  const SolveResult r = runAdaptive(p, budget);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  expectConsistent(p, r, budget, kUnlimitedLooks, file);
  SolveOptions o;
  o.budget = budget;
  const SolveResult one_look = DpSolver().solve(p, o);
  EXPECT_GE(r.policy_summary.value().expected_reward, one_look.reward - 1e-9);
  EXPECT_LE(r.policy_summary.value().worst_mission_time, budget);
}

}  // namespace
}  // namespace osp

namespace osp {
namespace {

// The typed summary reaches the plan JSON and table as the stats map carried it before: the same
// keys in "stats" (numbers as doubles) beside the solver's counters, and the top-level fields.
TEST(AdaptiveJson, TheSummaryIsWrittenUnderItsOldNames) {
  SearchProblem p;
  p.objects = {{"a", 1.0, {{{5, 0, 0}, 0.0, 0.5}, {{1, 0, 0}, 0.0, 0.5}}}, {"b", 2.0, {{{0, 3, 0}, 1.0, 0.7}}}};
  p.finalize();
  SolveOptions o;
  o.budget = 30.0;
  const SolveResult r = runAdaptive(p, o.budget);
  ASSERT_TRUE(r.policy_summary);
  const PolicySummary& s = *r.policy_summary;
  EXPECT_GT(s.branches, 2u);
  const nlohmann::json j = planToJson(p, o, r);
  EXPECT_EQ(j["expected_reward"].get<double>(), s.expected_reward);
  EXPECT_EQ(j["expected_mission_time"].get<double>(), s.expected_mission_time);
  EXPECT_EQ(j["worst_mission_time"].get<double>(), s.worst_mission_time);
  EXPECT_EQ(j["expected_looks"].get<double>(), s.expected_looks);
  const nlohmann::json& st = j.at("stats");
  EXPECT_TRUE(st.at("expected_reward").is_number_float());
  EXPECT_EQ(st.at("expected_reward").get<double>(), s.expected_reward);
  EXPECT_EQ(st.at("expected_mission_time").get<double>(), s.expected_mission_time);
  EXPECT_EQ(st.at("worst_mission_time").get<double>(), s.worst_mission_time);
  EXPECT_EQ(st.at("expected_looks").get<double>(), s.expected_looks);
  EXPECT_TRUE(st.at("policy_nodes").is_number_float());
  EXPECT_EQ(st.at("policy_nodes").get<double>(), static_cast<double>(s.policy_nodes));
  EXPECT_EQ(st.at("branches").get<double>(), static_cast<double>(s.branches));
  EXPECT_FALSE(st.contains("expected_reward_bound"));
  EXPECT_EQ(st.at("states").get<double>(), r.stats.at("states"));  // the diagnostics stay counters
  char line[128];
  std::snprintf(line, sizeof line, "policy: expected reward %.4g | expected mission %.2f s", s.expected_reward,
                s.expected_mission_time);
  EXPECT_NE(planToTable(p, o, r).find(line), std::string::npos) << planToTable(p, o, r);
}

// A DAG whose unfolded tree has 2^20 leaves (both outcomes share the next decision): the JSON
// stops at a depth that fits and says so, instead of printing a million nodes.
TEST(AdaptiveJson, AHugeUnfoldedTreeIsCappedAndSaysSo) {
  SearchProblem p;
  for (int i = 0; i < 20; ++i) p.objects.push_back({"o" + std::to_string(i), 1.0, {{{1.0 * i, 0, 0}, 0.0, 0.5}}});
  p.finalize();
  SolveResult r;
  r.solver = "adaptive";
  r.status = SolveStatus::Optimal;
  Plan plan;
  for (int i = 0; i < 20; ++i) plan.steps.push_back({i, 0});
  r.policy = std::make_shared<const Policy>(policyFromPlan(p, plan));
  r.plan = plan;
  SolveOptions o;
  o.budget = 1000;
  const nlohmann::json j = planToJson(p, o, r);
  ASSERT_TRUE(j.contains("policy_truncated"));
  EXPECT_EQ(j["policy_nodes"].get<std::size_t>(), (1u << 20) - 1);
  EXPECT_LT(j.dump().size(), 5'000'000u);
  std::size_t depth = 0;
  for (auto node = j["policy"]; node.is_object() && !node.contains("truncated"); node = node["on_failure"]) ++depth;
  EXPECT_GT(depth, 5u);
  EXPECT_LT(depth, 20u);
  const std::string table = planToTable(p, o, r);
  EXPECT_NE(table.find("policy printed to depth"), std::string::npos);
  EXPECT_LT(table.size(), 1'000'000u);
}

}  // namespace
}  // namespace osp
