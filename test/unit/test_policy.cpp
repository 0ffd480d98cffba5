// The policy evaluator: exact expectations against an independent enumeration of outcome
// sequences, and every rule of the stochastic model refused with the branch named.
#include <gtest/gtest.h>

#include <random>

#include "object_search_planner/core/stochastic/policy.h"
#include "object_search_planner/core/stochastic/policy_follower.h"
#include "stochastic_reference.h"
#include "test_support.h"

namespace osp {
namespace {

// Two objects, one with two viewpoints; integer times; start = node 0.
SearchProblem twoObjects() {
  SearchProblem p;
  p.objects = {{"a", 2.0, {{{1, 0, 0}, 1.0, 0.5}, {{2, 0, 0}, 0.0, 0.8}}}, {"b", 1.0, {{{0, 1, 0}, 2.0, 0.9}}}};
  p.finalize();
  const int n = static_cast<int>(p.numNodes());
  for (int u = 0; u < n; ++u)
    for (int w = 0; w < n; ++w) p.setTravel(u, w, u == w ? 0.0 : 1.0 + u + 2 * w);
  return p;
}

// Looks at a[0]; found -> b; missed -> a[1] -> b either way.
Policy lookTwice(const SearchProblem& p) {
  const int a0 = p.node(0, 0), a1 = p.node(0, 1), b = p.node(1, 0);
  Policy pol;
  const double t_a0 = p.travel(0, a0);
  const double leave_a0 = t_a0 + 1.0;
  const double t_b_after_a0 = leave_a0 + p.travel(a0, b);
  const double t_a1 = leave_a0 + p.travel(a0, a1);
  const double t_b_after_a1 = t_a1 + p.travel(a1, b);
  pol.nodes = {{0, 0, t_a0, 1, 2}, {1, 0, t_b_after_a0, -1, -1}, {0, 1, t_a1, 3, 3}, {1, 0, t_b_after_a1, -1, -1}};
  pol.root = 0;
  return pol;
}

TEST(Policy, ExpectationsMatchAnEnumerationOfOutcomes) {
  const SearchProblem p = twoObjects();
  const Policy pol = lookTwice(p);
  const PolicyEvaluation ev = evaluatePolicy(p, pol, 1e6);
  ASSERT_TRUE(ev.valid) << ev.error;
  const int a0 = p.node(0, 0), a1 = p.node(0, 1), b = p.node(1, 0);
  // Branch times, written out from the travel-time formula.
  const double home_via_a0 = p.travel(0, a0) + 1.0 + p.travel(a0, b) + 2.0 + p.travel(b, 0);
  const double home_via_a1 = p.travel(0, a0) + 1.0 + p.travel(a0, a1) + 0.0 + p.travel(a1, b) + 2.0 + p.travel(b, 0);
  EXPECT_TRUE(test::near(ev.expected_reward, 0.5 * 2.0 + 0.5 * 0.8 * 2.0 + 0.9 * 1.0));
  EXPECT_TRUE(test::near(ev.expected_mission_time, 0.5 * home_via_a0 + 0.5 * home_via_a1));
  EXPECT_TRUE(test::near(ev.worst_mission_time, std::max(home_via_a0, home_via_a1)));
  EXPECT_TRUE(test::near(ev.expected_looks, 1.0 + 1.0 + 0.5));
  EXPECT_EQ(ev.branches, 6u);  // found: b found/missed; missed: a1 found/missed x b found/missed
}

TEST(Policy, RefusesEveryBrokenRuleNamingTheBranch) {
  const SearchProblem p = twoObjects();
  const Policy good = lookTwice(p);
  const double worst = evaluatePolicy(p, good, 1e6).worst_mission_time;
  EXPECT_TRUE(evaluatePolicy(p, good, worst).valid);
  const PolicyEvaluation over = evaluatePolicy(p, good, worst - 0.5);
  EXPECT_FALSE(over.valid);
  EXPECT_NE(over.error.find("over the budget"), std::string::npos) << over.error;
  EXPECT_FALSE(evaluatePolicy(p, good, 1e6, 1).valid);  // a second look at a

  Policy again = good;                                      // after finding a, look at it again
  again.nodes[1] = {0, 1, again.nodes[2].arrival, -1, -1};  // a[1] right after a[0], as node 2
  const PolicyEvaluation twice = evaluatePolicy(p, again, 1e6);
  EXPECT_FALSE(twice.valid);
  EXPECT_NE(twice.error.find("already identified"), std::string::npos) << twice.error;

  Policy reuse = good;  // after missing from a[0], look from a[0] again
  reuse.nodes[2].viewpoint = 0;
  EXPECT_FALSE(evaluatePolicy(p, reuse, 1e6).valid);

  Policy late = good;
  late.nodes[1].arrival += 1.0;
  const PolicyEvaluation wrong_time = evaluatePolicy(p, late, 1e6);
  EXPECT_FALSE(wrong_time.valid);
  EXPECT_NE(wrong_time.error.find("arrival"), std::string::npos) << wrong_time.error;

  Policy dangling = good;
  dangling.nodes[0].on_success = 7;
  EXPECT_FALSE(evaluatePolicy(p, dangling, 1e6).valid);
}

TEST(Policy, APlanAsAPolicyHasThePlansValue) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const SearchProblem p = test::randomProblem(rng);
    const double budget = test::generousBudget(p);
    const test::BruteForceResult best = test::bruteForce(p, budget * 0.3);
    ASSERT_TRUE(best.found);
    const Plan plan = planFromNodes(p, best.nodes);
    const Policy pol = policyFromPlan(p, plan);
    const PolicyEvaluation ev = evaluatePolicy(p, pol, budget * 0.3);
    ASSERT_TRUE(ev.valid) << ev.error;
    EXPECT_TRUE(test::near(ev.expected_reward, best.reward));
    EXPECT_TRUE(test::near(ev.worst_mission_time, best.time));
    EXPECT_TRUE(test::near(ev.expected_mission_time, best.time));
    const Plan back = allSuccessBranch(pol);
    EXPECT_EQ(nodesOfPlan(p, back), best.nodes);
  }
}

TEST(Policy, ASubPolicyKeepsItsBranchesAndTheirLatestReturn) {
  const SearchProblem p = twoObjects();
  const Policy pol = lookTwice(p);
  const PolicyEvaluation ev = evaluatePolicy(p, pol, 1e6);
  EXPECT_DOUBLE_EQ(latestReturnBelow(p, pol, pol.root), ev.worst_mission_time);
  // After missing a from a[0]: a[1] then b (node 2 of lookTwice).
  const Policy missed = subPolicy(pol, 2);
  ASSERT_EQ(missed.nodes.size(), 2u);  // node 3 shared by both outcomes of a[1]
  EXPECT_EQ(missed.nodes[missed.root].viewpoint, 1);
  EXPECT_EQ(missed.nodes[0].on_success, missed.nodes[0].on_failure);
  const int b = p.node(1, 0);
  EXPECT_DOUBLE_EQ(latestReturnBelow(p, missed, missed.root), pol.nodes[3].arrival + 2.0 + p.travel(b, 0));
  EXPECT_EQ(latestReturnBelow(p, pol, -1), -1.0);
  EXPECT_TRUE(subPolicy(pol, -1).empty());
}

TEST(PolicyFollower, FollowsForeseenOutcomesAndHandsBackTheRest) {
  auto p = std::make_shared<const SearchProblem>(twoObjects());
  auto pol = std::make_shared<const Policy>(lookTwice(*p));
  const double worst = evaluatePolicy(*p, *pol, 1e6).worst_mission_time;
  const double leave_a0 = pol->nodes[0].arrival + 1.0;

  PolicyFollower missed(p, pol, worst);
  EXPECT_EQ(missed.expectedObject(), "a");
  const auto d1 = missed.observe("a", false, leave_a0);
  ASSERT_TRUE(d1.followed) << d1.reason;
  ASSERT_EQ(d1.remaining.steps.size(), 2u);  // a[1], then b
  EXPECT_EQ(d1.remaining.steps[0].viewpoint, 1);
  EXPECT_EQ(d1.remaining.steps[1].object, 1);
  EXPECT_DOUBLE_EQ(d1.planned_return, worst);  // the missed branch is the long one here
  const auto d2 = missed.observe("a", true, pol->nodes[2].arrival);
  ASSERT_TRUE(d2.followed) << d2.reason;
  EXPECT_EQ(missed.expectedObject(), "b");
  const auto d3 = missed.observe("b", false, pol->nodes[3].arrival + 2.0);
  ASSERT_TRUE(d3.followed);
  EXPECT_TRUE(d3.remaining.steps.empty());
  EXPECT_EQ(missed.current(), -1);
  EXPECT_FALSE(missed.observe("b", true, 100).followed);  // home: nothing more to follow

  PolicyFollower found(p, pol, worst);
  const auto f = found.observe("a", true, leave_a0);
  ASSERT_TRUE(f.followed);
  ASSERT_EQ(f.remaining.steps.size(), 1u);
  EXPECT_EQ(f.remaining.steps[0].object, 1);
}

TEST(PolicyFollower, RefusesUnforeseenResultsAndLatenessThatCouldOverrun) {
  auto p = std::make_shared<const SearchProblem>(twoObjects());
  auto pol = std::make_shared<const Policy>(lookTwice(*p));
  const double worst = evaluatePolicy(*p, *pol, 1e6).worst_mission_time;
  const double leave_a0 = pol->nodes[0].arrival + 1.0;
  PolicyFollower wrong(p, pol, worst);
  const auto d = wrong.observe("b", true, leave_a0);
  EXPECT_FALSE(d.followed);
  EXPECT_NE(d.reason.find("'a'"), std::string::npos) << d.reason;
  EXPECT_EQ(wrong.expectedObject(), "a");  // unchanged

  PolicyFollower late(p, pol, worst);
  EXPECT_FALSE(late.observe("a", false, leave_a0 + 0.5).followed);  // the long branch would overrun
  PolicyFollower late_but_fine(p, pol, worst + 1.0);
  EXPECT_TRUE(late_but_fine.observe("a", false, leave_a0 + 0.5).followed);
  PolicyFollower early(p, pol, worst);
  EXPECT_TRUE(early.observe("a", false, leave_a0 - 3.0).followed);
}

// Finding an object and missing its only viewpoint lead to the same state, and a plan followed
// whatever happens shares every sub-policy: the evaluator must walk each node once, not each of
// the 2^40 histories.
TEST(Policy, ASharedDagIsEvaluatedOncePerNode) {
  SearchProblem p;
  for (int i = 0; i < 40; ++i) p.objects.push_back({"o" + std::to_string(i), 1.0, {{{1.0 * i, 0, 0}, 0.0, 0.5}}});
  p.finalize();
  Plan plan;
  for (int i = 0; i < 40; ++i) plan.steps.push_back({i, 0});
  const Policy pol = policyFromPlan(p, plan);
  const PolicyEvaluation ev = evaluatePolicy(p, pol, 1e6);
  ASSERT_TRUE(ev.valid) << ev.error;
  EXPECT_TRUE(test::near(ev.expected_reward, 20.0));
  EXPECT_EQ(ev.branches, std::size_t{1} << 40);
  EXPECT_FALSE(evaluatePolicy(p, pol, 1e6, 0).valid);  // no look allowed at all
}

TEST(Policy, StayingHomeIsWorthNothingAndTakesNoTime) {
  const SearchProblem p = twoObjects();
  const PolicyEvaluation ev = evaluatePolicy(p, Policy{}, 0.0);
  ASSERT_TRUE(ev.valid);
  EXPECT_EQ(ev.expected_reward, 0.0);
  EXPECT_EQ(ev.worst_mission_time, 0.0);
  EXPECT_EQ(ev.branches, 1u);
}

// The two references agree with each other and with the evaluator, on problems small enough to
// enumerate every policy: this is what makes them trustworthy for the solvers' tests.
TEST(StochasticReference, BellmanEqualsTheBestOfAllPoliciesAndItsTreeEvaluatesToItsValue) {
  std::mt19937 rng(5);
  int adaptive_gains = 0;
  for (int trial = 0; trial < 150; ++trial) {
    test::RandomSpec spec;
    spec.max_objects = 3;
    spec.max_viewpoints = 2;
    SearchProblem p = test::randomProblem(rng, spec);
    while (p.numViewpoints() > 4) p = test::randomProblem(rng, spec);
    const double budget = test::generousBudget(p) * std::uniform_real_distribution<double>(0.0, 0.6)(rng);
    const int looks = trial % 3 == 0 ? 1 : kUnlimitedLooks;
    const test::ReferencePolicy ref = test::bellmanReference(p, budget, looks);
    const test::StochasticValue best = test::bestOf(test::enumerateAllPolicies(p, budget, looks));
    EXPECT_TRUE(test::near(ref.value.reward, best.reward)) << trial;
    EXPECT_TRUE(test::near(ref.value.time, best.time)) << trial;
    const PolicyEvaluation ev = evaluatePolicy(p, ref.policy, budget, looks);
    ASSERT_TRUE(ev.valid) << ev.error;
    EXPECT_TRUE(test::near(ev.expected_reward, ref.value.reward));
    EXPECT_TRUE(test::near(ev.expected_mission_time, ref.value.time));
    EXPECT_LE(ev.worst_mission_time, budget + toleranceFor(budget));
    // Never below the best one-look plan (that plan, followed whatever happens, is a policy);
    // count how often looking again is worth something, so the instances do test it.
    const test::BruteForceResult plan = test::bruteForce(p, budget);
    ASSERT_TRUE(plan.found);
    EXPECT_GE(ref.value.reward, plan.reward - 1e-9);
    if (ref.value.reward > plan.reward + 1e-9) ++adaptive_gains;
  }
  EXPECT_GT(adaptive_gains, 10);
}

TEST(StochasticReference, WithCertainObservationsTheOptimumIsTheDeterministicOne) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    test::RandomSpec spec;
    spec.max_objects = 4;
    spec.max_viewpoints = 2;
    spec.unit_rewards = trial % 2 == 0;
    SearchProblem p = test::randomProblem(rng, spec);
    for (auto& o : p.objects)
      for (auto& v : o.viewpoints) v.p_success = 1.0;
    const double budget = test::generousBudget(p) * std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    const test::ReferencePolicy ref = test::bellmanReference(p, budget);
    const test::BruteForceResult plan = test::bruteForce(p, budget);
    EXPECT_TRUE(test::near(ref.value.reward, plan.reward)) << trial;
    EXPECT_TRUE(test::near(ref.value.time, plan.time)) << trial;
  }
}

}  // namespace
}  // namespace osp
