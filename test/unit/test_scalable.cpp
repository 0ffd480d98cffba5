// compact-milp, heuristic and auto against the exact DP; GSEC separation; time limits.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numeric>
#include <random>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/bounds.h"
#include "object_search_planner/core/solvers/compact_milp.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/io/sop_format.h"
#include "test_support.h"

using namespace osp;
using namespace osp::test;

namespace {

SolveResult run(const std::string& solver, const SearchProblem& p, double budget, double min_reward = 0.0,
                double time_limit = 30.0, bool stop_on_stagnation = true) {
  SolveOptions o;
  o.stop_on_stagnation = stop_on_stagnation;
  o.budget = budget;
  o.min_reward = min_reward;
  o.time_limit_s = time_limit;
  return makeSolver(solver)->solve(p, o);
}

// A grid-like mission (asymmetric, non-metric) as bench_missions draws them.
SearchProblem gridMission(int objects, int viewpoints, double width_m, bool unit_rewards, unsigned seed) {
  RandomMissionSpec spec;
  spec.objects = objects;
  spec.viewpoints_per_object = viewpoints;
  spec.width_m = width_m;
  spec.grid_like = true;
  spec.unit_rewards = unit_rewards;
  spec.seed = seed;
  return makeRandomMission(spec);
}

// bench_missions' budget: 40% of a greedy tour through every object.
double missionBudget(const SearchProblem& p) { return 0.4 * tourTime(p, greedyInsertion(p, 1e18)); }

}  // namespace

TEST(CompactMilpProperty, EqualsTheDp) {
  std::mt19937 rng(31337);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomSpec spec;
    spec.max_objects = 5;
    spec.unit_rewards = trial % 2 == 0;
    spec.symmetric = trial % 3 == 0;
    const SearchProblem p = randomProblem(rng, spec);
    const double full = generousBudget(p);
    std::uniform_real_distribution<double> frac(0.05, 0.5);
    for (double b : {0.0, frac(rng) * full, full}) {
      const SolveResult dp = run("dp", p, b);
      const SolveResult m = run("compact-milp", p, b);
      ASSERT_EQ(m.status, SolveStatus::Optimal) << "trial " << trial << " " << m.message;
      EXPECT_TRUE(near(m.reward, dp.reward)) << "trial " << trial << " budget " << b << ": " << m.reward << " vs " << dp.reward;
      EXPECT_TRUE(near(m.mission_time, dp.mission_time))
          << "trial " << trial << " budget " << b << ": " << m.mission_time << " vs " << dp.mission_time;
      ASSERT_TRUE(m.bound.has_value());
      EXPECT_TRUE(near(*m.bound, m.reward));
      ++compared;
    }
  }
  EXPECT_EQ(compared, 180);
}

// CBC stopped at its root (-maxNodes 0): the reward bound derived from CBC's objective bound
// must still be at least the optimum.
TEST(CompactMilpProperty, BoundOfAnUnfinishedSearchIsValid) {
  struct CbcArgs {  // unset again however the test ends (an ASSERT returns early)
    CbcArgs() { setenv("OSP_CBC_ARGS", "-maxNodes 0 -cuts off", 1); }
    ~CbcArgs() { unsetenv("OSP_CBC_ARGS"); }
  } cbc_args;
  int unfinished = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const SearchProblem p = gridMission(8 + trial % 5, 3, 20.0, trial % 2 == 0, 500 + trial);
    const double b = missionBudget(p);
    const SolveResult dp = run("dp", p, b);
    const SolveResult m = run("compact-milp", p, b);
    ASSERT_TRUE(m.bound.has_value());
    EXPECT_GE(*m.bound, dp.reward - 1e-9) << "trial " << trial;
    unfinished += m.status == SolveStatus::Feasible && *m.bound < knapsackRewardBound(p, b) - 1e-9;
  }
  RecordProperty("unfinished_with_cbc_bound", unfinished);
  EXPECT_GE(unfinished, 10);  // the test exercises the CBC bound, not only the knapsack fallback
}

TEST(CompactMilpProperty, MinRewardQueryEqualsTheDp) {
  std::mt19937 rng(5150);
  for (int trial = 0; trial < 30; ++trial) {
    RandomSpec spec;
    spec.max_objects = 4;
    const SearchProblem p = randomProblem(rng, spec);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double budget = u(rng) * generousBudget(p) * 0.5, min_reward = (0.1 + u(rng)) * p.maxReward();
    const SolveResult dp = run("dp", p, budget, min_reward);
    const SolveResult m = run("compact-milp", p, budget, min_reward);
    ASSERT_EQ(m.status, dp.status) << "trial " << trial << " " << m.message;
    if (dp.status == SolveStatus::Optimal) {
      EXPECT_TRUE(near(m.mission_time, dp.mission_time)) << "trial " << trial;
    }
  }
}

TEST(HeuristicProperty, NeverBeatsTheDpAndMostlyMatchesIt) {
  std::mt19937 rng(8080);
  int total = 0, equal = 0, equal_reward = 0;
  for (int trial = 0; trial < 200; ++trial) {
    RandomSpec spec;
    spec.unit_rewards = trial % 2 == 0;
    const SearchProblem p = randomProblem(rng, spec);
    std::uniform_real_distribution<double> frac(0.05, 0.6);
    const double b = frac(rng) * generousBudget(p);
    const SolveResult dp = run("dp", p, b);
    const SolveResult h = run("heuristic", p, b, 0.0, 5.0);
    EXPECT_NE(h.status, SolveStatus::Optimal);  // it never claims a proof
    EXPECT_TRUE(fitsBudget(h.mission_time, b));
    // Never better than the exact optimum (that would be an evaluator bug).
    EXPECT_FALSE(lexBetter(h.reward, h.mission_time, dp.reward, dp.mission_time)) << "trial " << trial;
    ++total;
    equal += near(h.reward, dp.reward) && near(h.mission_time, dp.mission_time);
    equal_reward += near(h.reward, dp.reward);
  }
  RecordProperty("heuristic_equal_to_dp", std::to_string(equal) + "/" + std::to_string(total));
  std::printf("heuristic equals the DP optimum on %d of %d instances (reward alone: %d)\n", equal, total, equal_reward);
  // Adversarial non-metric instances: 145/200 when written, 147 with record-to-record acceptance,
  // 177 once viewpoint re-selection stopped trading reward for time.
  EXPECT_GE(equal, total * 4 / 5);
}

// 28pr136_T40_p2's optimum drops two visited objects for one unvisited one; the VNS without
// its 2-for-1 swap stalled 2.7% below it on every seed, for 175,000 iterations.
TEST(HeuristicOnSop, FindsTheTwoForOneOptimumOf28pr136T40p2) {
  const SearchProblem p = readSop(std::string(OSP_TEST_DATA_DIR) + "/sop/28pr136_T40_p2.sop");
  ASSERT_TRUE(p.budget.has_value());
  const double budget = *p.budget;
  const SolveResult dp = run("dp", p, budget, 0.0, 120.0);
  ASSERT_EQ(dp.status, SolveStatus::Optimal);
  for (unsigned seed : {1u, 2u, 3u}) {
    SolveOptions o;
    o.budget = budget;
    o.seed = seed;
    o.stop_on_stagnation = true;  // iteration-counted, so the outcome does not depend on CPU speed
    o.time_limit_s = 120.0;
    const SolveResult h = makeSolver("heuristic")->solve(p, o);
    EXPECT_NEAR(h.reward, dp.reward, 1e-6) << "seed " << seed;
    EXPECT_TRUE(fitsBudget(h.mission_time, budget));
  }
}

// A 6 x 7 lattice of spacing 10 m: the start at a corner, one object at every other point (ids
// shuffled), each with a second viewpoint far outside. With every object affordable the fastest
// tour is a Hamiltonian cycle of 42 unit steps (no step is shorter; one dimension is even), which
// greedy insertion does not find. The 41-node tours run the neighbour-list 2-opt, or-opt and
// insertion.
TEST(HeuristicOnLongTours, FindsTheUnitStepCycleOfALattice) {
  const int cols = 6, rows = 7;
  const double step = 10.0;
  for (unsigned seed : {1u, 2u, 3u}) {
    std::vector<int> cell(cols * rows - 1);
    std::iota(cell.begin(), cell.end(), 1);
    std::shuffle(cell.begin(), cell.end(), std::mt19937(seed));
    SearchProblem p;
    p.start = {0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < cell.size(); ++i) {
      const double x = step * (cell[i] % cols), y = step * (cell[i] / cols);
      SearchObject o;
      o.id = "o" + std::to_string(i);
      o.viewpoints = {Viewpoint{{x, y, 0.0}, 0.0, 1.0}, Viewpoint{{x + 500.0, y + 500.0, 0.0}, 0.0, 1.0}};
      p.objects.push_back(o);
    }
    p.finalize(1.0);
    const double cycle = step * cols * rows;
    SolveOptions o;
    o.budget = 10 * cycle;
    o.seed = seed;
    o.stop_on_stagnation = true;
    o.time_limit_s = 60.0;
    EXPECT_GT(tourTime(p, greedyInsertion(p, o.budget)), cycle + 1.0) << "greedy already optimal: a weak test";
    const SolveResult h = makeSolver("heuristic")->solve(p, o);
    EXPECT_NEAR(h.reward, static_cast<double>(cell.size()), 1e-9) << "seed " << seed;
    EXPECT_NEAR(h.mission_time, cycle, 1e-6) << "seed " << seed;
  }
}

TEST(RewardBounds, KnapsackAndLpAreAtLeastTheOptimum) {
  std::mt19937 rng(4242);
  int tighter = 0;
  for (int trial = 0; trial < 300; ++trial) {
    RandomSpec spec;
    spec.unit_rewards = trial % 3 == 0;
    spec.max_objects = 7;
    const SearchProblem p = randomProblem(rng, spec);
    std::uniform_real_distribution<double> frac(0.0, 0.8);
    const double b = frac(rng) * generousBudget(p);
    const SolveResult dp = run("dp", p, b);
    const double kb = knapsackRewardBound(p, b);
    EXPECT_GE(kb, dp.reward - 1e-9) << "trial " << trial << " budget " << b;
    const std::optional<LpBound> lp = lpRewardBound(p, b, 30.0);  // non-metric, asymmetric ones too
    ASSERT_TRUE(lp.has_value());
    EXPECT_TRUE(lp->converged) << "trial " << trial;
    EXPECT_GE(lp->value, dp.reward - 1e-9) << "trial " << trial << " budget " << b;
    EXPECT_LE(kb, p.maxReward() + 1e-9);
    tighter += kb < p.maxReward() - 1e-9;
    const SolveResult h = run("heuristic", p, b, 0.0, 2.0);
    ASSERT_TRUE(h.bound.has_value());
    EXPECT_GE(*h.bound, dp.reward - 1e-9);
    EXPECT_GE(*h.bound, h.reward - 1e-9);
  }
  EXPECT_GE(tighter, 20);  // below the sum of rewards (34 of 300 when written: tiny, generous instances)
  // The paper's deterministic case on a line: 0 --1-- a --1-- b, observe 0, budget 2: only a.
  SearchProblem line;
  line.objects = {{"a", 1.0, {{{1, 0, 0}, 0.0, 1.0}}}, {"b", 1.0, {{{2, 0, 0}, 0.0, 1.0}}}};
  line.travelMatrix() = {0, 1, 2, 1, 0, 1, 2, 1, 0};
  line.finalize();
  EXPECT_NEAR(knapsackRewardBound(line, 2.0), 1.0, 1e-6);  // a weighs (1 + 1) / 2, start 1
  EXPECT_EQ(knapsackRewardBound(line, 0.5), 0.0);
}

TEST(LpBound, PrunesWhatNoTourReaches) {
  // a 1 s from the start, b 11 s: a budget of 4 s reaches a and back, never b.
  SearchProblem line;
  line.objects = {{"a", 1.0, {{{1, 0, 0}, 0.0, 1.0}}}, {"b", 5.0, {{{11, 0, 0}, 0.0, 1.0}}}};
  line.travelMatrix() = {0, 1, 11, 1, 0, 10, 11, 10, 0};
  line.finalize();
  EXPECT_NEAR(lpRewardBound(line, 4.0, 10.0)->value, 1.0, 1e-6);
  EXPECT_NEAR(lpRewardBound(line, 0.5, 10.0)->value, 0.0, 1e-6);
}

// On robot-like missions (viewpoints clustered around their object) the tour's connectivity is
// what limits the reward; the knapsack bound ignores it.
TEST(LpBound, IsBelowTheKnapsackBoundOnMissions) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const SearchProblem p = gridMission(12, 4, 10.0 * std::sqrt(12.0), false, seed);
    const double b = missionBudget(p);
    const SolveResult dp = run("dp", p, b);
    const std::optional<LpBound> lp = lpRewardBound(p, b, 30.0);
    ASSERT_TRUE(lp.has_value());
    EXPECT_TRUE(lp->converged);
    EXPECT_GE(lp->value, dp.reward - 1e-9) << "seed " << seed;
    EXPECT_LT(lp->value, knapsackRewardBound(p, b) - 1e-6) << "seed " << seed;
  }
}

TEST(AutoOnLargeMissions, ReportsTheLpBound) {
  // 100 x 5: beyond dp (64 objects) and compact-milp (400 nodes).
  const SearchProblem p = gridMission(100, 5, 100.0, false, 1);
  const double b = missionBudget(p);
  const SolveResult r = run("auto", p, b, 0.0, 5.0, false);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_NE(r.auto_choice.find("LP bound"), std::string::npos) << r.auto_choice;
  ASSERT_TRUE(r.bound.has_value());
  ASSERT_EQ(r.stats.count("lp_bound"), 1u);
  EXPECT_GE(*r.bound, r.reward - 1e-9);
  EXPECT_LT(*r.bound, knapsackRewardBound(p, b) - 1e-6);
}

// 50 objects x 12 viewpoints: the DP (seeded by the heuristic) runs to its time limit; auto must
// still have time for the LP bound (it used to report only the knapsack bound here). 15 s, not
// 5: the bound's share (20%) must hold one LP solve of 50 objects on a loaded 2-core machine
// under the sanitizers (0.1-0.3 s alone; it failed there with the 1 s share of a 5 s limit).
TEST(AutoOnLargeMissions, KeepsTimeForTheLpBoundAfterTheDp) {
  const SearchProblem p = gridMission(50, 12, 10.0 * std::sqrt(50.0), false, 5012);
  const double limit = 15.0;
  const SolveResult a = run("auto", p, missionBudget(p), 0.0, limit);
  ASSERT_EQ(a.status, SolveStatus::Feasible) << a.auto_choice;
  ASSERT_TRUE(a.stats.count("lp_bound")) << a.auto_choice;
  ASSERT_TRUE(a.bound.has_value());
  EXPECT_LT(*a.bound, knapsackRewardBound(p, missionBudget(p)) - 1e-6) << a.auto_choice;
  EXPECT_GE(*a.bound, a.reward - 1e-9);
  EXPECT_LT(a.solve_time_s, limit + 2.0);  // the deadline holds for the whole call
}

TEST(AutoProperty, EqualsTheDpAndSaysWhatItChose) {
  std::mt19937 rng(2718);
  for (int trial = 0; trial < 40; ++trial) {
    const SearchProblem p = randomProblem(rng);
    const double b = 0.3 * generousBudget(p);
    const SolveResult dp = run("dp", p, b);
    const SolveResult a = run("auto", p, b);
    EXPECT_EQ(a.status, SolveStatus::Optimal);
    EXPECT_TRUE(near(a.reward, dp.reward) && near(a.mission_time, dp.mission_time)) << "trial " << trial;
    EXPECT_NE(a.auto_choice.find("dp"), std::string::npos) << a.auto_choice;
  }
}

TEST(ViewpointReselection, IsExactForTheOrder) {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 100; ++trial) {
    const SearchProblem p = randomProblem(rng);
    std::vector<int> order(p.numObjects());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), rng);
    // A random current tour in that order: the reward-keeping variant may only use viewpoints
    // worth at least the current one's.
    std::vector<int> current;
    for (int obj : order)
      current.push_back(p.node(obj, std::uniform_int_distribution<int>(0, p.objects[obj].viewpoints.size() - 1)(rng)));
    const std::vector<int> nodes = bestViewpointsForOrder(p, order);
    const std::vector<int> kept = fasterViewpoints(p, current);
    // Brute force over every viewpoint choice for this order.
    double best = std::numeric_limits<double>::infinity(), best_kept = best;
    std::vector<int> pick(order.size(), 0);
    std::function<void(std::size_t)> rec = [&](std::size_t k) {
      if (k == order.size()) {
        std::vector<int> seq;
        bool keeps = true;
        for (std::size_t i = 0; i < order.size(); ++i) {
          seq.push_back(p.node(order[i], pick[i]));
          keeps = keeps && p.nodeReward(seq.back()) >= p.nodeReward(current[i]) - 1e-12;
        }
        const double t = evaluatePlan(p, planFromNodes(p, seq)).mission_time;
        best = std::min(best, t);
        if (keeps) best_kept = std::min(best_kept, t);
        return;
      }
      for (std::size_t v = 0; v < p.objects[order[k]].viewpoints.size(); ++v) pick[k] = static_cast<int>(v), rec(k + 1);
    };
    rec(0);
    EXPECT_TRUE(near(evaluatePlan(p, planFromNodes(p, nodes)).mission_time, best)) << "trial " << trial;
    ASSERT_EQ(kept.size(), current.size());
    const PlanEvaluation ev = evaluatePlan(p, planFromNodes(p, kept));
    EXPECT_TRUE(near(ev.mission_time, best_kept)) << "trial " << trial;
    for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_GE(p.nodeReward(kept[i]), p.nodeReward(current[i]) - 1e-12);
  }
}

// A fractional LP point with a subtour {3, 4} carrying half a unit, disconnected from the start:
// the cut found must be violated by it and satisfied by every tour of the instance.
TEST(SubtourSeparation, CutIsViolatedAndValid) {
  const std::size_t n = 5;  // start + 4 viewpoints (one object each)
  std::vector<double> y(n, 0.0), x(n * n, 0.0);
  auto arc = [&](int u, int w, double v) { x[u * n + w] = v; };
  y[1] = y[2] = 1.0;
  arc(0, 1, 1), arc(1, 2, 1), arc(2, 0, 1);  // a real tour through 1, 2
  y[3] = y[4] = 0.5;
  arc(3, 4, 0.5), arc(4, 3, 0.5);            // a fractional subtour
  const std::vector<SubtourCut> cuts = separateSubtourCuts(n, y, x);
  ASSERT_FALSE(cuts.empty());
  for (const SubtourCut& c : cuts) {
    std::vector<char> in_s(n, 0);
    for (int v : c.set) {
      ASSERT_NE(v, 0);
      in_s[v] = 1;
    }
    ASSERT_TRUE(in_s[c.k]);
    auto lhs = [&](const std::vector<double>& xs) {
      double f = 0;
      for (std::size_t u = 0; u < n; ++u)
        for (std::size_t w = 0; w < n; ++w)
          if (!in_s[u] && in_s[w]) f += xs[u * n + w];
      return f;
    };
    EXPECT_LT(lhs(x), y[c.k] - 1e-6);  // violated
    EXPECT_NEAR(c.violation, y[c.k] - lhs(x), 1e-9);
    // Valid for every tour: all orderings of every subset of {1..4}.
    for (int mask = 0; mask < 16; ++mask) {
      std::vector<int> nodes;
      for (int v = 1; v <= 4; ++v)
        if (mask >> (v - 1) & 1) nodes.push_back(v);
      do {
        std::vector<double> xt(n * n, 0.0), yt(n, 0.0);
        int here = 0;
        for (int v : nodes) xt[here * n + v] = 1, yt[v] = 1, here = v;
        if (!nodes.empty()) xt[here * n] = 1;
        EXPECT_GE(lhs(xt), yt[c.k] - 1e-12);
      } while (std::next_permutation(nodes.begin(), nodes.end()));
    }
  }
  // A point whose every visited node is reached from the start has no violated cut.
  std::vector<double> y2(n, 0.0), x2(n * n, 0.0);
  y2[1] = y2[2] = 1.0;
  x2[0 * n + 1] = x2[1 * n + 2] = x2[2 * n + 0] = 1.0;
  EXPECT_TRUE(separateSubtourCuts(n, y2, x2).empty());
}

TEST(RewardGranularity, FindsTheStepBetweenRewards) {
  SearchProblem p;
  p.start = {0, 0, 0};
  p.objects = {{"a", 1.0, {{{1, 0, 0}, 0, 0.9}}}, {"b", 1.0, {{{2, 0, 0}, 0, 0.75}}}};
  p.finalize(1.0);
  EXPECT_NEAR(rewardGranularity(p), 0.15, 1e-12);
  p.objects[0].viewpoints[0].p_success = 1.0 / 3.0;
  EXPECT_EQ(rewardGranularity(p), 0.0);
}

TEST(TimeLimits, AreHonouredWithAValidPlan) {
  RandomMissionSpec spec;
  spec.objects = 150;
  spec.viewpoints_per_object = 6;
  spec.grid_like = true;
  const SearchProblem p = makeRandomMission(spec);
  for (const std::string solver : {"heuristic", "auto", "dp"}) {
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult r;
    try {
      r = run(solver, p, 150.0, 0.0, 1.0, false);
    } catch (const ProblemTooLarge&) {
      EXPECT_EQ(solver, "dp");  // dp refuses 150 objects at once instead of running
      continue;
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(secs, 3.0) << solver;
    EXPECT_EQ(r.status, SolveStatus::Feasible) << solver;
    EXPECT_FALSE(r.message.empty());
    EXPECT_TRUE(evaluatePlan(p, r.plan).valid);
    EXPECT_TRUE(fitsBudget(r.mission_time, 150.0));
    EXPECT_GT(r.plan.steps.size(), 0u);
  }
}
