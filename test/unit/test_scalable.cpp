// compact-milp, heuristic and auto against the exact DP; GSEC separation; time limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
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
#include "object_search_planner/core/solvers/detail/vns.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/io/sop_format.h"
#include "test_support.h"

using namespace osp;
using namespace osp::test;

namespace {

// A grid-like mission (asymmetric, non-metric) of any width and rewards (gridMission: the tables').
SearchProblem floorMission(int objects, int viewpoints, double width_m, bool unit_rewards, unsigned seed) {
  RandomMissionSpec spec;
  spec.objects = objects;
  spec.viewpoints_per_object = viewpoints;
  spec.width_m = width_m;
  spec.grid_like = true;
  spec.unit_rewards = unit_rewards;
  spec.seed = seed;
  return makeRandomMission(spec);
}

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
      const SolveResult dp = solveWith("dp", p, b);
      const SolveResult m = solveWith("compact-milp", p, b);
      ASSERT_EQ(m.status, SolveStatus::Optimal) << "trial " << trial << " " << m.message;
      EXPECT_TRUE(near(m.reward, dp.reward))
          << "trial " << trial << " budget " << b << ": " << m.reward << " vs " << dp.reward;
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
  int unfinished = 0;
  const int trials = trialsFor(60, 15);
  for (int trial = 0; trial < trials; ++trial) {
    const SearchProblem p = floorMission(8 + trial % 5, 3, 20.0, trial % 2 == 0, 500 + trial);
    const double b = gridMissionBudget(p);
    const SolveResult dp = solveWith("dp", p, b);
    SolveOptions o;
    o.budget = b;
    o.time_limit_s = 30.0;
    o.cbc_extra_args = {"-maxNodes", "0", "-cuts", "off"};
    const SolveResult m = makeSolver("compact-milp")->solve(p, o);
    ASSERT_TRUE(m.bound.has_value());
    EXPECT_GE(*m.bound, dp.reward - 1e-9) << "trial " << trial;
    unfinished += m.status == SolveStatus::Feasible && *m.bound < knapsackRewardBound(p, b) - 1e-9;
  }
  RecordProperty("unfinished_with_cbc_bound", unfinished);
  EXPECT_GE(unfinished, trials / 6);  // the test exercises the CBC bound, not only the knapsack fallback
}

TEST(CompactMilpProperty, MinRewardQueryEqualsTheDp) {
  std::mt19937 rng(5150);
  int with_plan = 0;
  for (int trial = 0; trial < 30; ++trial) {
    RandomSpec spec;
    spec.max_objects = 4;
    const SearchProblem p = randomProblem(rng, spec);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double budget = u(rng) * generousBudget(p) * 0.5, min_reward = (0.1 + u(rng)) * p.maxReward();
    const SolveResult dp = solveWith("dp", p, budget, min_reward);
    const SolveResult m = solveWith("compact-milp", p, budget, min_reward);
    ASSERT_EQ(m.status, dp.status) << "trial " << trial << " " << m.message;
    if (dp.status == SolveStatus::Optimal) {
      EXPECT_TRUE(near(m.mission_time, dp.mission_time)) << "trial " << trial;
      ++with_plan;
    }
  }
  std::printf("min-reward queries with a plan: %d of 30\n", with_plan);
  EXPECT_GE(with_plan, 5);  // the times were compared, not only "infeasible" twice
  EXPECT_LE(with_plan, 28);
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
    const SolveResult dp = solveWith("dp", p, b);
    const SolveResult h = solveWith("heuristic", p, b, 0.0, 5.0);
    EXPECT_EQ(h.status, SolveStatus::Feasible) << "trial " << trial;  // a plan, never a proof
    ASSERT_TRUE(h.bound.has_value());
    EXPECT_GE(*h.bound, dp.reward - 1e-9) << "trial " << trial;  // its bound holds for the optimum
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

// A shake that removes viewpoints can make a tour longer when times break the triangle
// inequality (start -> a -> v -> start shorter than start -> v -> start): the heuristic then kept an
// over-budget tour as its current one and returned it (SolverError "plan over the budget" on seed
// 4 of this loop before the fix). Every removal now ends with the budget repaired.
TEST(HeuristicProperty, NeverOverTheBudgetAfterRemovalsOnNonMetricTimes) {
  int runs = 0;
  const unsigned seeds = static_cast<unsigned>(trialsFor(12, 3));
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    std::mt19937 rng(seed);
    RandomSpec spec;
    spec.max_objects = 6;
    spec.max_viewpoints = 2;
    spec.symmetric = seed % 2 == 1;
    for (int trial = 0; trial < 40; ++trial) {
      const SearchProblem p = randomProblem(rng, spec);
      for (double budget : {3.0, 6.0, 12.0, 25.0}) {
        SolveOptions o;
        o.budget = budget;
        o.time_limit_s = 60;  // a guard: stagnation (an iteration count) ends each solve
        o.stop_on_stagnation = true;
        o.seed = seed;
        SolveResult r;
        ASSERT_NO_THROW(r = makeSolver("heuristic")->solve(p, o))
            << "seed " << seed << " trial " << trial << " budget " << budget;
        EXPECT_TRUE(fitsBudget(r.mission_time, budget));
        ++runs;
      }
    }
  }
  EXPECT_EQ(runs, static_cast<int>(seeds) * 40 * 4);
}

// 28pr136_T40_p2's optimum drops two visited objects for one unvisited one; the VNS without
// its 2-for-1 swap stalled 2.7% below it on every seed, for 175,000 iterations.
TEST(HeuristicOnSop, FindsTheTwoForOneOptimumOf28pr136T40p2) {
  const SearchProblem p = readSop(std::string(OSP_TEST_DATA_DIR) + "/sop/28pr136_T40_p2.sop");
  ASSERT_TRUE(p.budget.has_value());
  const double budget = *p.budget;
  const SolveResult dp = solveWith("dp", p, budget, 0.0, 120.0);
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
    const SolveResult dp = solveWith("dp", p, b);
    const double kb = knapsackRewardBound(p, b);
    EXPECT_GE(kb, dp.reward - 1e-9) << "trial " << trial << " budget " << b;
    const std::optional<LpBound> lp = lpRewardBound(p, b, 30.0);  // non-metric, asymmetric ones too
    ASSERT_TRUE(lp.has_value());
    EXPECT_TRUE(lp->converged) << "trial " << trial;
    EXPECT_GE(lp->value, dp.reward - 1e-9) << "trial " << trial << " budget " << b;
    EXPECT_LE(kb, p.maxReward() + 1e-9);
    tighter += kb < p.maxReward() - 1e-9;
    const SolveResult h = solveWith("heuristic", p, b, 0.0, 2.0);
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
    const SearchProblem p = gridMission(12, 4, seed);
    const double b = gridMissionBudget(p);
    const SolveResult dp = solveWith("dp", p, b);
    const std::optional<LpBound> lp = lpRewardBound(p, b, 30.0);
    ASSERT_TRUE(lp.has_value());
    EXPECT_TRUE(lp->converged);
    EXPECT_GE(lp->value, dp.reward - 1e-9) << "seed " << seed;
    EXPECT_LT(lp->value, knapsackRewardBound(p, b) - 1e-6) << "seed " << seed;
  }
}

TEST(AutoOnLargeMissions, ReportsTheLpBound) {
  // 100 x 5: beyond dp (64 objects) and compact-milp (400 nodes).
  const SearchProblem p = floorMission(100, 5, 100.0, false, 1);
  const double b = gridMissionBudget(p);
  const SolveResult r = solveWith("auto", p, b, 0.0, 5.0, false);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_NE(r.auto_choice.find("LP bound"), std::string::npos) << r.auto_choice;
  ASSERT_TRUE(r.bound.has_value());
  ASSERT_EQ(r.stats.count("lp_bound"), 1u);
  EXPECT_GE(*r.bound, r.reward - 1e-9);
  EXPECT_LT(*r.bound, knapsackRewardBound(p, b) - 1e-6);
}

// 50 objects x 12 viewpoints: the DP (seeded by the heuristic) stops at its time or memory limit;
// auto must still give the LP bound its share (it used to get none and report only the knapsack
// bound here). Asserted on what the stage was given and, when its LP finished, on its value:
// whether one LP finishes in its share on a loaded machine is speed, not this test's question.
TEST(AutoOnLargeMissions, KeepsTimeForTheLpBoundAfterTheDp) {
  const SearchProblem p = gridMission(50, 12, 5012);
  const double limit = 5.0;
  const SolveResult a = solveWith("auto", p, gridMissionBudget(p), 0.0, limit);
  ASSERT_EQ(a.status, SolveStatus::Feasible) << a.auto_choice;
  ASSERT_TRUE(a.stats.count("lp_bound_seconds")) << a.auto_choice;
  EXPECT_GE(a.stats.at("lp_bound_seconds"), 0.5 * 0.3 * limit) << a.auto_choice;  // half its share at least
  ASSERT_TRUE(a.bound.has_value());
  EXPECT_GE(*a.bound, a.reward - 1e-9);
  if (a.stats.count("lp_bound")) {
    EXPECT_LT(*a.bound, knapsackRewardBound(p, gridMissionBudget(p)) - 1e-6) << a.auto_choice;
  }
}

TEST(AutoProperty, EqualsTheDpAndSaysWhatItChose) {
  std::mt19937 rng(2718);
  for (int trial = 0; trial < 40; ++trial) {
    const SearchProblem p = randomProblem(rng);
    const double b = 0.3 * generousBudget(p);
    const SolveResult dp = solveWith("dp", p, b);
    const SolveResult a = solveWith("auto", p, b);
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
  arc(3, 4, 0.5), arc(4, 3, 0.5);  // a fractional subtour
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

// Each solver on a mission it cannot finish within a short limit: it stops with a valid plan
// (not the empty one) and says that the plan is not proven optimal. No timing assertions.
TEST(TimeLimits, EachSolverStopsWithAValidUnprovenPlan) {
  struct Case {
    std::string solver;
    int objects, viewpoints;
    double limit_s;
  };
  // 150 x 6: beyond dp and compact-milp (auto: heuristic and LP bound); 50 x 12: dp accepts it and
  // runs out of time (auto: dp after the heuristic); 100 x 14 (1401 nodes, 2M arcs): compact-milp's
  // model build alone outlasts 0.2 s, so it returns its warm start.
  const Case cases[] = {{"heuristic", 150, 6, 1.0},
                        {"auto", 150, 6, 1.0},
                        {"auto", 50, 12, 1.0},
                        {"dp", 50, 12, 1.0},
                        {"compact-milp", 100, 14, 0.2}};
  for (const Case& c : cases) {
    const SearchProblem p = gridMission(c.objects, c.viewpoints, 5012);
    const double b = gridMissionBudget(p);
    const std::string what = c.solver + " on " + std::to_string(c.objects) + " x " + std::to_string(c.viewpoints);
    const SolveResult r = solveWith(c.solver, p, b, 0.0, c.limit_s, false);
    EXPECT_EQ(r.status, SolveStatus::Feasible) << what << ": " << r.message;
    EXPECT_NE(r.message.find("not proven"), std::string::npos) << what << ": " << r.message;
    EXPECT_TRUE(evaluatePlan(p, r.plan).valid) << what;
    EXPECT_TRUE(fitsBudget(r.mission_time, b)) << what;
    EXPECT_GT(r.plan.steps.size(), 0u) << what;
    if (c.solver == "compact-milp")
      RecordProperty("compact_milp_cbc_rounds", static_cast<int>(r.stats.at("cbc_rounds")));
  }
}

// ---------------------------------------------------------------- the VNS moves one by one

namespace {

// A random tour: a random subset of the objects (each kept with probability `keep`) in random
// order, at a random viewpoint each.
std::vector<int> randomTour(const SearchProblem& p, std::mt19937& rng, double keep = 0.7) {
  std::vector<int> objects(p.numObjects());
  std::iota(objects.begin(), objects.end(), 0);
  std::shuffle(objects.begin(), objects.end(), rng);
  std::vector<int> nodes;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int j : objects) {
    if (u(rng) > keep) continue;
    const int v = std::uniform_int_distribution<int>(0, static_cast<int>(p.objects[j].viewpoints.size()) - 1)(rng);
    nodes.push_back(p.node(j, v));
  }
  return nodes;
}

// Short tours (the full scans) and long ones (the neighbour lists, beyond vns::kFullScanTour).
SearchProblem moveTestProblem(int trial, std::mt19937& rng) {
  if (trial % 2 == 0) {
    RandomSpec spec;
    spec.max_objects = 8;
    spec.symmetric = trial % 4 == 0;
    return randomProblem(rng, spec);
  }
  return floorMission(25 + trial % 20, 2 + trial % 3, 40.0, trial % 3 == 0, 700 + trial);
}

std::vector<int> sortedObjects(const SearchProblem& p, const std::vector<int>& nodes) {
  std::vector<int> objects;
  for (int w : nodes) objects.push_back(p.objectOf(w));
  std::sort(objects.begin(), objects.end());
  return objects;
}

// The tour's reported time and reward are evaluatePlan's.
::testing::AssertionResult reportsTheTruth(const SearchProblem& p, const vns::Tour& t) {
  const PlanEvaluation ev = evaluatePlan(p, planFromNodes(p, t.nodes));
  if (!ev.valid) return ::testing::AssertionFailure() << "invalid plan: " << ev.error;
  if (!near(t.time, ev.mission_time))
    return ::testing::AssertionFailure() << "time " << t.time << " vs " << ev.mission_time;
  if (!near(t.reward, ev.reward)) return ::testing::AssertionFailure() << "reward " << t.reward << " vs " << ev.reward;
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(VnsRouteMoves, NeverLengthenTheTourAndReportItsTrueTime) {
  std::mt19937 rng(606);
  const char* names[] = {"2-opt", "or-opt", "viewpoint re-selection"};
  int changed[3] = {0, 0, 0}, long_changed[3] = {0, 0, 0};
  for (int trial = 0; trial < 120; ++trial) {
    const SearchProblem p = moveTestProblem(trial, rng);
    SolveOptions o;
    o.budget = 1e12;
    vns::ThrottledDeadline deadline(o);
    vns::TourIndex index(p);
    for (int move = 0; move < 3; ++move) {
      vns::Tour t = vns::makeTour(p, randomTour(p, rng));
      const vns::Tour before = t;
      const bool c = move == 0   ? vns::twoOpt(index, t, deadline)
                     : move == 1 ? vns::orOpt(index, t, deadline)
                                 : vns::reselectViewpoints(p, t);
      const std::string what = std::string(names[move]) + ", trial " + std::to_string(trial);
      EXPECT_TRUE(reportsTheTruth(p, t)) << what;
      EXPECT_EQ(sortedObjects(p, t.nodes), sortedObjects(p, before.nodes)) << what;  // the same objects
      EXPECT_GE(t.reward, before.reward - 1e-9) << what;
      if (c) {
        EXPECT_LT(t.time, before.time) << what;  // a change is a strict gain
      } else {
        EXPECT_EQ(t.nodes, before.nodes) << what;
      }
      if (move < 2) {  // 2-opt and or-opt keep every viewpoint
        std::vector<int> a = t.nodes, b = before.nodes;
        std::sort(a.begin(), a.end()), std::sort(b.begin(), b.end());
        EXPECT_EQ(a, b) << what;
      }
      changed[move] += c;
      long_changed[move] += c && before.nodes.size() > vns::kFullScanTour;
    }
  }
  for (int move = 0; move < 3; ++move) {
    RecordProperty(std::string(names[move]) + " changed", changed[move]);
    std::printf("%s changed %d of 120 random tours (%d long)\n", names[move], changed[move], long_changed[move]);
  }
  EXPECT_GE(changed[0], 60);  // the property is checked on real moves, not only on no-ops
  EXPECT_GE(changed[1], 60);
  EXPECT_GE(changed[2], 45);
  EXPECT_GE(long_changed[0], 30);  // and on the neighbour-list variants
  EXPECT_GE(long_changed[1], 30);
}

TEST(VnsRouteMoves, ShortenEndsInALocalOptimumOfEachMove) {
  std::mt19937 rng(607);
  for (int trial = 0; trial < 40; ++trial) {
    const SearchProblem p = moveTestProblem(trial, rng);
    SolveOptions o;
    o.budget = 1e12;
    vns::ThrottledDeadline deadline(o);
    vns::TourIndex index(p);
    vns::Tour t = vns::makeTour(p, randomTour(p, rng));
    const double start = t.time;
    vns::shorten(index, t, deadline);
    EXPECT_TRUE(reportsTheTruth(p, t)) << "trial " << trial;
    EXPECT_LE(t.time, start + 1e-9) << "trial " << trial;
    vns::Tour again = t;
    EXPECT_FALSE(vns::twoOpt(index, again, deadline)) << "trial " << trial;
    EXPECT_FALSE(vns::orOpt(index, again, deadline)) << "trial " << trial;
    EXPECT_FALSE(vns::reselectViewpoints(p, again)) << "trial " << trial;
  }
}

TEST(VnsTourIndex, SlotsAreExactInsertionCosts) {
  std::mt19937 rng(608);
  int granular = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const SearchProblem p = moveTestProblem(trial, rng);
    vns::TourIndex index(p);
    const std::vector<int> nodes = randomTour(p, rng, 0.8);
    index.index(nodes);
    std::vector<char> used(p.numObjects(), 0);
    for (int w : nodes) used[p.objectOf(w)] = 1;
    for (int w = 1; w < static_cast<int>(p.numNodes()); ++w) {
      if (used[p.objectOf(w)]) continue;
      const vns::Slot exact = index.scanSlots(nodes, w), fast = index.cheapestSlot(nodes, w);
      for (const vns::Slot& s : {exact, fast}) {
        std::vector<int> with = nodes;
        with.insert(with.begin() + static_cast<std::ptrdiff_t>(s.pos), w);
        EXPECT_TRUE(near(tourTime(p, with), tourTime(p, nodes) + s.added)) << "trial " << trial << " node " << w;
      }
      EXPECT_LE(exact.added, fast.added + 1e-9);  // the full scan is the cheapest
      if (nodes.size() <= vns::kFullScanTour) {
        EXPECT_TRUE(near(exact.added, fast.added));
      }
      granular += nodes.size() > vns::kFullScanTour;
    }
  }
  EXPECT_GE(granular, 100);  // the neighbour-list slots were checked too
}

TEST(VnsObjectMoves, KeepTheBudgetReportTheTruthAndOnlyImprove) {
  std::mt19937 rng(609);
  int added = 0, swapped = 0, two_for_one = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const SearchProblem p = moveTestProblem(trial, rng);
    const double budget = trial % 2 == 0 ? std::uniform_real_distribution<double>(0.1, 0.5)(rng) * generousBudget(p)
                                         : gridMissionBudget(p);
    SolveOptions o;
    o.budget = budget;
    vns::ThrottledDeadline deadline(o);
    vns::TourIndex index(p);
    std::mt19937 move_rng(trial);
    vns::ObjectMoves moves(index, budget, deadline, move_rng);
    // A random tour within the budget: objects dropped from its end until it fits.
    std::vector<int> nodes = randomTour(p, rng, 0.5);
    while (!nodes.empty() && !fitsBudget(tourTime(p, nodes), budget)) nodes.pop_back();
    const vns::Tour start = vns::makeTour(p, nodes);
    const std::string what = "trial " + std::to_string(trial);

    vns::Tour a = start;
    const bool did_add = moves.insertAll(a);
    EXPECT_TRUE(reportsTheTruth(p, a)) << what;
    EXPECT_TRUE(fitsBudget(a.time, budget)) << what;
    EXPECT_EQ(did_add, a.nodes.size() > start.nodes.size()) << what;
    EXPECT_GE(a.reward, start.reward - 1e-9) << what;
    added += did_add;

    // After insertAll (swapIn then reuses its slots), and on a tour it has not seen.
    for (const vns::Tour& from : {a, start}) {
      vns::Tour s = from;
      const bool did_swap = moves.swapIn(s);
      EXPECT_TRUE(reportsTheTruth(p, s)) << what;
      EXPECT_TRUE(fitsBudget(s.time, budget)) << what;
      EXPECT_EQ(did_swap, vns::better(s, from)) << what;  // a change is a lexicographic gain
      if (!did_swap) {
        EXPECT_EQ(s.nodes, from.nodes) << what;
      }
      swapped += did_swap;
    }

    vns::Tour d = a;
    const bool did_two = moves.swapTwoForOne(d);
    EXPECT_TRUE(reportsTheTruth(p, d)) << what;
    EXPECT_TRUE(fitsBudget(d.time, budget)) << what;
    EXPECT_EQ(did_two, vns::better(d, a)) << what;
    if (!did_two) {
      EXPECT_EQ(d.nodes, a.nodes) << what;
    }
    two_for_one += did_two;

    vns::Tour f = start;
    moves.forceIn(f, 1 + trial % 3);
    EXPECT_TRUE(reportsTheTruth(p, f)) << what;
    EXPECT_TRUE(fitsBudget(f.time, budget)) << what;
  }
  std::printf("insertAll added on %d, swapIn gained on %d, the 2-for-1 swap on %d\n", added, swapped, two_for_one);
  EXPECT_GE(added, 50);  // the checks above ran on real moves
  EXPECT_GE(swapped, 50);
  EXPECT_GE(two_for_one, 10);
}
