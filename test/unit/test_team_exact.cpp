// The exact team solver branch-price against a brute force over every assignment of objects to
// robots (and, per robot, every order and viewpoint choice) on tiny instances.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/team_branch_price.h"
#include "object_search_planner/core/solvers/team_solver.h"
#include "object_search_planner/core/team.h"
#include "object_search_planner/io/top_format.h"
#include "test_support.h"

namespace osp {
namespace {

struct Best {
  double reward = -1.0;  // -1: no tour with exactly these objects fits
  double time = 0.0;
};

// Robot k's best tour (most reward, then least time) visiting exactly the objects of `mask`.
Best bestTourOver(const TeamProblem& p, int k, unsigned mask) {
  std::vector<int> objs;
  for (std::size_t i = 0; i < p.numObjects(); ++i)
    if (mask >> i & 1U) objs.push_back(static_cast<int>(i));
  Best best;
  if (objs.empty()) return Best{0.0, 0.0};
  std::sort(objs.begin(), objs.end());
  do {
    // Every viewpoint choice for this order.
    std::vector<int> choice(objs.size(), 0);
    for (;;) {
      double t = 0.0, r = 0.0;
      int here = 0;
      for (std::size_t j = 0; j < objs.size(); ++j) {
        const int v = p.node(objs[j], choice[j]);
        t += p.travel(k, here, v);
        t += p.observeTime(v);
        r += p.nodeReward(v);
        here = v;
      }
      t += p.travel(k, here, 0);
      if (fitsBudget(t, p.robots[k].budget) && lexBetter(r, t, best.reward, best.time)) best = {r, t};
      std::size_t j = 0;
      while (j < objs.size() && ++choice[j] == static_cast<int>(p.objects[objs[j]].viewpoints.size())) choice[j++] = 0;
      if (j == objs.size()) break;
    }
  } while (std::next_permutation(objs.begin(), objs.end()));
  return best;
}

// The team optimum: every assignment of each object to one robot or to none.
Best bruteForceTeam(const TeamProblem& p) {
  const int n = static_cast<int>(p.numObjects()), m = static_cast<int>(p.numRobots());
  std::vector<std::vector<Best>> per(m, std::vector<Best>(1U << n));
  for (int k = 0; k < m; ++k)
    for (unsigned s = 0; s < (1U << n); ++s) per[k][s] = bestTourOver(p, k, s);
  Best best{0.0, 0.0};
  std::vector<int> owner(n, 0);  // 0 = none, k + 1 = robot k
  for (;;) {
    std::vector<unsigned> mask(m, 0);
    for (int i = 0; i < n; ++i)
      if (owner[i]) mask[owner[i] - 1] |= 1U << i;
    double r = 0.0, t = 0.0;
    bool ok = true;
    for (int k = 0; k < m && ok; ++k) {
      const Best& b = per[k][mask[k]];
      if (b.reward < 0) ok = false;
      r += b.reward;
      t += b.time;
    }
    if (ok && lexBetter(r, t, best.reward, best.time)) best = {r, t};
    int i = 0;
    while (i < n && ++owner[i] == m + 1) owner[i++] = 0;
    if (i == n) break;
  }
  return best;
}

// A team on the random one-robot problem's objects: each robot its own asymmetric non-metric
// start and home legs and budget, two motion profiles (one matrix each).
TeamProblem randomTeam(std::mt19937& rng, int robots, const test::RandomSpec& spec) {
  const SearchProblem base = test::randomProblem(rng, spec);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  TeamProblem t;
  t.name = "random-team";
  t.objects = base.objects;
  const std::size_t nv = base.numViewpoints();
  for (int pr = 0; pr < 2; ++pr) {
    TravelProfile prof;
    prof.name = "p" + std::to_string(pr);
    prof.between.assign(nv * nv, 0.0);
    const double speed = pr == 0 ? 1.0 : 0.5 + u01(rng);
    for (std::size_t a = 0; a < nv; ++a)
      for (std::size_t b = 0; b < nv; ++b)
        if (a != b) prof.between[a * nv + b] = base.travel(static_cast<int>(a + 1), static_cast<int>(b + 1)) / speed;
    t.profiles.push_back(prof);
  }
  double total = test::generousBudget(base);
  for (int k = 0; k < robots; ++k) {
    RobotSpec r;
    r.id = "r" + std::to_string(k);
    const double x = u01(rng);
    r.budget = x < 0.1 ? 0.0 : (x < 0.2 ? total : 3.0 + 20.0 * u01(rng));
    t.robots.push_back(r);
    RobotTravel rt;
    rt.profile = k % 2;
    for (std::size_t v = 0; v < nv; ++v) {
      const double a = u01(rng), b = u01(rng);
      rt.from_start.push_back(a < 0.1 ? 0.0 : 12.0 * u01(rng));
      rt.to_home.push_back(b < 0.1 ? 0.0 : 12.0 * u01(rng));
    }
    rt.start_to_home = 5.0 * u01(rng);
    t.robot_travel.push_back(rt);
  }
  t.finalize();
  return t;
}

TeamSolveResult solveBp(const TeamProblem& t, BranchPriceLimits limits = {}) {
  TeamSolveOptions o;
  o.base.time_limit_s = 600.0;  // the limits below stop it, not the clock
  return TeamBranchPriceSolver(limits).solve(t, o);
}

TEST(TeamBranchPrice, EqualsBruteForceOnRandomTeams) {
  std::mt19937 rng(2301);
  test::RandomSpec spec;
  spec.max_objects = 5;
  spec.max_viewpoints = 2;
  for (int trial = 0; trial < 200; ++trial) {
    const int robots = 1 + trial % 3;
    const TeamProblem t = randomTeam(rng, robots, spec);
    const Best bf = bruteForceTeam(t);
    const TeamSolveResult r = solveBp(t);
    ASSERT_EQ(r.status, SolveStatus::Optimal) << "trial " << trial << ": " << r.message;
    EXPECT_NEAR(r.reward, bf.reward, 1e-6) << "trial " << trial;
    ASSERT_TRUE(r.bound.has_value());
    EXPECT_GE(*r.bound, bf.reward - 1e-6) << "trial " << trial;
    // The plan is checked by finishTeamResult (no object twice, each tour within its budget);
    // its reported times are the recomputed ones.
    const TeamPlanEvaluation ev = evaluateTeamPlan(t, r.plan);
    EXPECT_DOUBLE_EQ(ev.mission_time, r.mission_time);
    EXPECT_GE(r.mission_time, bf.time - 1e-6) << "no plan of that reward is faster";
  }
}

TEST(TeamBranchPrice, IdenticalRobotsFromOneDepotAsOneClass) {
  std::mt19937 rng(77);
  test::RandomSpec spec;
  spec.max_objects = 6;
  spec.max_viewpoints = 2;
  spec.symmetric = true;
  for (int trial = 0; trial < 40; ++trial) {
    const SearchProblem p = test::randomProblem(rng, spec);
    const double budget = 4.0 + trial % 5 * 4.0;
    const TeamProblem t = identicalRobots(p, 2 + trial % 2, budget);
    const Best bf = bruteForceTeam(t);
    const TeamSolveResult r = solveBp(t);
    ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
    EXPECT_NEAR(r.reward, bf.reward, 1e-6) << "trial " << trial;
    EXPECT_EQ(r.stats.at("classes"), 1.0);
  }
}

TEST(TeamBranchPrice, TeamOfOneEqualsTheOneRobotDp) {
  std::mt19937 rng(5);
  test::RandomSpec spec;
  spec.max_objects = 7;
  for (int trial = 0; trial < 60; ++trial) {
    const SearchProblem p = test::randomProblem(rng, spec);
    const double budget = trial % 4 == 0 ? 0.0 : (trial % 4 == 1 ? test::generousBudget(p) : 2.0 + trial % 7 * 3.0);
    SolveOptions so;
    so.budget = budget;
    const SolveResult dp = DpSolver().solve(p, so);
    const TeamSolveResult r = solveBp(teamOfOne(p, budget));
    ASSERT_EQ(r.status, SolveStatus::Optimal) << r.message;
    EXPECT_NEAR(r.reward, dp.reward, 1e-6) << "trial " << trial;
  }
}

TEST(TeamBranchPrice, ExactBudgetIsFeasible) {
  // Two objects, each exactly one robot's budget away and back: both robots use all of it.
  SearchProblem p;
  p.objects = {SearchObject{"a", 2.0, {Viewpoint{{3, 0, 0}, 0.0, 1.0}}},
               SearchObject{"b", 1.0, {Viewpoint{{0, 4, 0}, 0.0, 0.5}}}};
  p.finalize();
  const TeamProblem t = identicalRobots(p, 2, 8.0);
  const TeamSolveResult r = solveBp(t);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_DOUBLE_EQ(r.reward, 2.5);
  EXPECT_DOUBLE_EQ(r.makespan, 8.0);
}

TEST(TeamBranchPrice, NodeLimitStillGivesAValidBound) {
  std::mt19937 rng(11);
  test::RandomSpec spec;
  spec.max_objects = 6;
  spec.max_viewpoints = 2;
  int stopped = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const TeamProblem t = randomTeam(rng, 2, spec);
    BranchPriceLimits lim;
    lim.max_nodes = 1;
    lim.max_labels_per_pricing = 30;  // exact pricing cut short: the bound comes from open labels
    const TeamSolveResult r = solveBp(t, lim);
    const Best bf = bruteForceTeam(t);
    ASSERT_TRUE(r.bound.has_value());
    EXPECT_GE(*r.bound, bf.reward - 1e-6) << "trial " << trial;
    EXPECT_LE(r.reward, bf.reward + 1e-6);
    if (r.status == SolveStatus::Optimal)
      EXPECT_NEAR(r.reward, bf.reward, 1e-6);
    else
      ++stopped;
  }
  EXPECT_GT(stopped, 0) << "the limits never stopped a solve: the test tests nothing";
}

TEST(TeamBranchPrice, SolvesATopFileAndRefusesTheLeastTimeQuery) {
  // A small TOP file by hand: 5 points, 2 vehicles; Euclidean, the last point the home.
  const TeamProblem t = parseTop("n 5\nm 2\ntmax 7.5\n0 0 0\n1 2 10\n2 -2 20\n-3 0 15\n0 1 0\n", "inline");
  const Best bf = bruteForceTeam(t);
  const TeamSolveResult r = solveBp(t);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_DOUBLE_EQ(r.reward, bf.reward);
  TeamSolveOptions seeded;
  seeded.initial_team_plan = r.plan;  // a known plan is taken as the incumbent
  BranchPriceLimits none;
  none.max_nodes = 0;
  const TeamSolveResult again = TeamBranchPriceSolver(none).solve(t, seeded);
  EXPECT_DOUBLE_EQ(again.reward, r.reward);
  TeamSolveOptions o;
  o.base.min_reward = 1.0;
  EXPECT_THROW(TeamBranchPriceSolver().solve(t, o), InputError);
  EXPECT_EQ(makeTeamSolver("branch-price")->name(), "branch-price");
}

}  // namespace
}  // namespace osp
