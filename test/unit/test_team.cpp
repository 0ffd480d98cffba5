// The team model (doc/DESIGN.md section 3a): a team of one is the one-robot problem, the team
// evaluation against evaluatePlan, and the team rules.
#include <gtest/gtest.h>

#include <random>

#include "object_search_planner/core/solvers/detail/vns.h"
#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/team_solver.h"
#include "object_search_planner/core/stochastic/team_simulate.h"
#include "object_search_planner/core/solvers/team_branch_price.h"
#include "object_search_planner/core/team.h"
#include "object_search_planner/io/top_format.h"
#include "team_reference.h"
#include "test_support.h"

namespace osp {
namespace {

TEST(Team, TeamOfOneIsTheOneRobotProblem) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const SearchProblem p = test::randomProblem(rng);
    const TeamProblem team = teamOfOne(p, 10.0);
    validateTeamProblem(team);
    const SearchProblem back = team.robotProblem(0);
    ASSERT_EQ(back.numNodes(), p.numNodes());
    EXPECT_EQ(back.travelMatrix(), p.travelMatrix());
    // Any plan: the team's evaluation equals the one-robot one.
    Plan plan;
    for (std::size_t i = 0; i < p.numObjects(); i += 2) plan.steps.push_back({static_cast<int>(i), 0});
    const PlanEvaluation one = evaluatePlan(p, plan);
    const TeamPlanEvaluation ev = evaluateTeamPlan(team, TeamPlan{{plan}});
    ASSERT_TRUE(ev.valid) << ev.error;
    EXPECT_DOUBLE_EQ(ev.reward, one.reward);
    EXPECT_DOUBLE_EQ(ev.mission_time, one.mission_time);
    EXPECT_DOUBLE_EQ(ev.makespan, one.mission_time);
    EXPECT_EQ(ev.robots[0].arrival, one.arrival);
  }
}

TEST(Team, EvaluationSumsToursAndRefusesAnObjectTwice) {
  std::mt19937 rng(3);
  test::RandomSpec spec;
  spec.max_objects = 6;
  SearchProblem p;
  do p = test::randomProblem(rng, spec);
  while (p.numObjects() < 3);
  const TeamProblem team = identicalRobots(p, 2, 5.0);
  const TeamPlan plan{{Plan{{{0, 0}}}, Plan{{{1, 0}, {2, 0}}}}};
  const TeamPlanEvaluation ev = evaluateTeamPlan(team, plan);
  ASSERT_TRUE(ev.valid) << ev.error;
  const PlanEvaluation a = evaluatePlan(p, plan.tours[0]), b = evaluatePlan(p, plan.tours[1]);
  EXPECT_DOUBLE_EQ(ev.reward, a.reward + b.reward);
  EXPECT_DOUBLE_EQ(ev.mission_time, a.mission_time + b.mission_time);
  EXPECT_DOUBLE_EQ(ev.makespan, std::max(a.mission_time, b.mission_time));
  const TeamPlan twice{{Plan{{{0, 0}}}, Plan{{{0, 0}}}}};
  const TeamPlanEvaluation bad = evaluateTeamPlan(team, twice);
  EXPECT_FALSE(bad.valid);
  EXPECT_NE(bad.error.find("already visited by robot 'robot_0'"), std::string::npos) << bad.error;
  EXPECT_FALSE(evaluateTeamPlan(team, TeamPlan{{Plan{}}}).valid);  // one tour for two robots
}

TEST(Team, EuclideanProfilesGiveEachRobotItsStartHomeAndSpeed) {
  TeamProblem t;
  t.objects = {{"a", 1.0, {{{3, 4, 0}, 0.0, 1.0}}}, {"b", 2.0, {{{6, 8, 0}, 1.0, 0.5}}}};
  RobotSpec r0{"slow", 100, {0, 0, 0}, std::nullopt, 1.0, 0.0, "slow"};
  RobotSpec r1{"fast", 100, {0, 0, 0}, Pose2D{6, 0, 0}, 2.0, 0.0, "fast"};
  t.robots = {r0, r1};
  t.finalize();
  validateTeamProblem(t);
  ASSERT_EQ(t.profiles.size(), 2u);
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 1), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 0, 1), 2.5);
  EXPECT_DOUBLE_EQ(t.travel(1, 2, 0), 4.0);  // (6,8) to home (6,0) at 2 m/s
  EXPECT_DOUBLE_EQ(t.travel(0, 1, 2), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 0, 0), 3.0);
}

TEST(Team, BadTeamsAreRefusedNamingTheField) {
  std::mt19937 rng(1);
  const SearchProblem p = test::randomProblem(rng);
  TeamProblem t = identicalRobots(p, 2, 5.0);
  t.robots[1].id = "robot_0";
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots[1].id: duplicate robot id"}));
  t.robots[1].id = "";
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots[1].id: must be a non-empty string"}));
  t.robots[1].id = "b";
  t.robots[1].budget = -1;
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots[1].budget"}));
  t.robots.clear();
  t.robot_travel.clear();
  EXPECT_TRUE(test::throwsInputError([&] { validateTeamProblem(t); }, {"robots: at least one robot"}));
  EXPECT_TRUE(test::throwsInputError([&] { identicalRobots(p, 0, 1.0); }, {"robots: must be at least 1"}));
}

TEST(TopFormat, ReadsPointsAsObjectsWithStartAndHome) {
  const TeamProblem t = parseTop("n 4\nm 2\ntmax 10.5\n0 0 0\n3 4 7\n1 1 0\n6 0 0\n", "t.txt");
  validateTeamProblem(t);
  ASSERT_EQ(t.numObjects(), 1u);  // the score-0 point adds nothing
  EXPECT_EQ(t.objects[0].reward, 7);
  ASSERT_EQ(t.numRobots(), 2u);
  EXPECT_EQ(t.robots[1].budget, 10.5);
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 1), 5.0);
  EXPECT_DOUBLE_EQ(t.travel(1, 1, 0), 5.0);  // (3,4) to the end (6,0)
  EXPECT_DOUBLE_EQ(t.travel(0, 0, 0), 6.0);
}

TEST(TopFormat, MalformedFilesNameTheLineAndField) {
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm 2\ntmax 5\n0 0 0\n1 1 1\n", "a.txt"); },
                                     {"a.txt:5: n: the file has 2 points, n says 3"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 2\nm 2\ntmax 5\n0 0 0\n1 1 1\n2 2 0\n", "b.txt"); },
                                     {"b.txt:6: n: the file has more than n = 2 points"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm x\n", "c.txt"); }, {"c.txt:2: m: expected a number"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm 0\ntmax 5\n", "d.txt"); },
                                     {"d.txt:2: m: expected an integer in [1"}));
  EXPECT_TRUE(test::throwsInputError([] { parseTop("n 3\nm 1\ntmax 5\n0 0 0\n1 nan 1\n2 2 0\n", "e.txt"); },
                                     {"e.txt:5: point 2.y"}));
}

TEST(TopFormat, ReadsEveryBenchmarkFileAndItsBestKnownRow) {
  const std::string dir = test::sharedDir() + "/benchmarks/top";
  const auto best = readTopBestKnownCsv(dir + "/best_known.csv");
  ASSERT_EQ(best.size(), 60u);
  int proven = 0;
  for (const auto& [file, row] : best) {
    const TeamProblem t = readTop(dir + "/instances/" + file);
    validateTeamProblem(t);
    EXPECT_GE(t.numRobots(), 2u);
    EXPECT_LE(t.numObjects(), 98u);
    if (!row.proven) continue;
    ++proven;
    EXPECT_GE(*row.best, row.chao1996) << file;
  }
  EXPECT_EQ(proven, 46);
}

// ---------------------------------------------------------------- team solvers

std::vector<std::pair<int, int>> steps(const Plan& plan) {
  std::vector<std::pair<int, int>> out;
  for (const PlanStep& s : plan.steps) out.push_back({s.object, s.viewpoint});
  return out;
}

TeamSolveOptions capped(std::size_t iterations, unsigned seed = 1) {
  TeamSolveOptions o;
  o.base.time_limit_s = 1e6;  // the iteration cap stops it, never the clock
  o.base.seed = seed;
  o.base.stop_on_stagnation = true;
  o.max_iterations = iterations;
  return o;
}

// Every plan: valid, no object twice, each tour within its budget, the reported totals and
// per-robot values equal to the recomputed ones.
void expectConsistent(const TeamProblem& t, const TeamSolveResult& r) {
  const TeamPlanEvaluation ev = evaluateTeamPlan(t, r.plan);
  ASSERT_TRUE(ev.valid) << ev.error;
  for (std::size_t k = 0; k < t.numRobots(); ++k) {
    EXPECT_TRUE(ev.within_budget[k]) << "robot " << k;
    EXPECT_TRUE(test::near(r.robot_reward[k], ev.robots[k].reward));
    EXPECT_TRUE(test::near(r.robot_mission_time[k], ev.robots[k].mission_time));
  }
  EXPECT_TRUE(test::near(r.reward, ev.reward));
  EXPECT_TRUE(test::near(r.mission_time, ev.mission_time));
  EXPECT_TRUE(test::near(r.makespan, ev.makespan));
}

TEST(TeamReference, BruteForceOfOneRobotIsTheOneRobotBruteForce) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const SearchProblem p = test::randomProblem(rng);
    const double budget = std::uniform_real_distribution<double>(0.0, 25.0)(rng);
    const test::TeamOptimum team = test::bruteForceTeam(teamOfOne(p, budget));
    const test::BruteForceResult one = test::bruteForce(p, budget);
    EXPECT_TRUE(test::near(team.reward, one.reward)) << trial;
    EXPECT_TRUE(test::near(team.mission_time, one.time)) << trial;
  }
}

TEST(TeamHeuristic, NeverAboveTheBruteForceAndAtItOnTinyTeams) {
  std::mt19937 rng(5);
  int at_optimum = 0, trials = 0, teams = 0;
  for (; trials < 150; ++trials) {
    const TeamProblem t = test::randomTeam(rng);
    teams += t.numRobots() > 1;
    const test::TeamOptimum opt = test::bruteForceTeam(t);
    const TeamPlanEvaluation oe = evaluateTeamPlan(t, opt.plan);
    ASSERT_TRUE(oe.valid) << oe.error;
    EXPECT_TRUE(test::near(oe.reward, opt.reward));
    EXPECT_TRUE(test::near(oe.mission_time, opt.mission_time));
    for (bool fits : oe.within_budget) EXPECT_TRUE(fits);
    const TeamSolveResult r = makeTeamSolver("heuristic")->solve(t, capped(300, static_cast<unsigned>(trials)));
    expectConsistent(t, r);
    EXPECT_LE(r.reward, opt.reward + toleranceFor(opt.reward)) << trials;
    const bool hit = test::near(r.reward, opt.reward) && test::near(r.mission_time, opt.mission_time);
    at_optimum += hit;
  }
  EXPECT_GE(teams, 80);
  // A local search may miss a few (the one-robot heuristic, which a team of one is, misses 4
  // of the 150 by a viewpoint of higher p; non-metric times hide pairs that fit only together).
  EXPECT_GE(at_optimum, trials * 95 / 100) << at_optimum << " of " << trials;
}

// With non-metric times a tour that gives a run of objects to another robot may take longer
// than before: relocate once returned such a plan over its robot's budget (1 of these 800; the
// 3-robot, 1000-viewpoint grid mission of bench_team scale after 1000 iterations).
TEST(TeamHeuristic, NeverOverABudgetOnNonMetricTimes) {
  int runs = 0;
  for (unsigned seed = 1; seed <= 16; ++seed) {
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 50; ++trial, ++runs) {
      const TeamProblem t = test::randomTeam(rng, 12, 3);
      TeamSolveResult r;
      ASSERT_NO_THROW(r = makeTeamSolver("heuristic")->solve(t, capped(200, seed)))
          << "seed " << seed << " trial " << trial;
      expectConsistent(t, r);
    }
  }
  EXPECT_EQ(runs, 16 * 50);
}

// The team heuristic's restricted index filters the full problem's neighbour lists instead of
// sorting anew: the same lists.
TEST(TeamHeuristic, RestrictedTourIndexEqualsAFreshOne) {
  std::mt19937 rng(41);
  test::RandomSpec spec;
  spec.max_objects = 40;
  for (int trial = 0; trial < 10; ++trial) {
    SearchProblem p;
    do p = test::randomProblem(rng, spec);
    while (p.numObjects() < 25);
    std::vector<int> node_to_full{0};
    SearchProblem sub = withoutViewpoints(p, [&](int obj, const Viewpoint&) { return obj % 3 == 1; });
    for (std::size_t w = 1; w < p.numNodes(); ++w)
      if (p.objectOf(static_cast<int>(w)) % 3 != 1) node_to_full.push_back(static_cast<int>(w));
    ASSERT_EQ(node_to_full.size(), sub.numNodes());
    const vns::TourIndex full(p);
    vns::TourIndex filtered(sub, full, node_to_full);
    vns::TourIndex fresh_copy(sub);
    std::vector<int> tour;
    for (std::size_t i = 0; i < sub.numObjects(); i += 2) tour.push_back(sub.node(static_cast<int>(i), 0));
    filtered.index(tour);
    fresh_copy.index(tour);
    for (std::size_t w = 0; w < sub.numNodes(); ++w) {
      std::vector<std::size_t> a, b;
      filtered.forNearPositions(static_cast<int>(w), sub.numObjects(), [&](std::size_t pos) { a.push_back(pos); });
      fresh_copy.forNearPositions(static_cast<int>(w), sub.numObjects(), [&](std::size_t pos) { b.push_back(pos); });
      EXPECT_EQ(a, b) << "trial " << trial << " node " << w;
    }
  }
}

TEST(TeamHeuristic, DeterministicForASeedAndAnIterationCap) {
  const TeamProblem t = readTop(test::sharedDir() + "/benchmarks/top/instances/p4.3.j.txt");
  const TeamSolveResult a = makeTeamSolver("heuristic")->solve(t, capped(40, 3));
  const TeamSolveResult b = makeTeamSolver("heuristic")->solve(t, capped(40, 3));
  expectConsistent(t, a);
  EXPECT_EQ(a.stats.at("iterations"), 40);
  ASSERT_EQ(a.plan.tours.size(), b.plan.tours.size());
  for (std::size_t k = 0; k < a.plan.tours.size(); ++k) EXPECT_EQ(steps(a.plan.tours[k]), steps(b.plan.tours[k]));
}

TEST(TeamHeuristic, TeamOfOneIsTheOneRobotHeuristic) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 30; ++trial) {
    test::RandomSpec spec;
    spec.max_objects = 30;
    const SearchProblem p = test::randomProblem(rng, spec);
    const double budget = std::uniform_real_distribution<double>(0.0, 60.0)(rng);
    TeamSolveOptions o = capped(0, static_cast<unsigned>(trial));
    SolveOptions one = o.base;
    one.budget = budget;
    const SolveResult single = HeuristicSolver().solve(p, one);
    const TeamSolveResult team = makeTeamSolver("heuristic")->solve(teamOfOne(p, budget), o);
    EXPECT_EQ(steps(team.plan.tours.at(0)), steps(single.plan)) << trial;
    EXPECT_DOUBLE_EQ(team.reward, single.reward);
    EXPECT_DOUBLE_EQ(team.mission_time, single.mission_time);
  }
}

// On a metric (Euclidean) floor: two robots with B each from one depot collect at least what one
// robot collects with B and at most what one collects with 2B (its tour can chain theirs).
TEST(TeamHeuristic, TwoRobotsFromOneDepotBetweenOneRobotWithBAndWith2B) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 40; ++trial) {
    test::RandomSpec spec;
    spec.max_objects = 6;
    SearchProblem p = test::randomProblem(rng, spec);
    const std::size_t n = p.numNodes();
    auto pose = [&](std::size_t w) { return w == 0 ? p.start : p.viewpointAt(static_cast<int>(w)).pose; };
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        p.setTravel(static_cast<int>(a), static_cast<int>(b), std::hypot(pose(a).x - pose(b).x, pose(a).y - pose(b).y));
    const double budget = std::uniform_real_distribution<double>(0.0, 30.0)(rng);
    const double one_b = test::solveWith("dp", p, budget).reward, one_2b = test::solveWith("dp", p, 2 * budget).reward;
    const TeamProblem two = identicalRobots(p, 2, budget);
    const TeamSolveResult r = makeTeamSolver("heuristic")->solve(two, capped(200));
    expectConsistent(two, r);
    const double exact = test::bruteForceTeam(two).reward;
    for (double got : {r.reward, exact}) {
      EXPECT_GE(got, one_b - toleranceFor(one_b)) << trial;
      EXPECT_LE(got, one_2b + toleranceFor(one_2b)) << trial;
    }
  }
}

TEST(TeamHeuristic, ZeroBudgetsGiveEmptyToursAndMinRewardTrims) {
  std::mt19937 rng(2);
  const SearchProblem p = test::randomProblem(rng);
  const TeamSolveResult none = makeTeamSolver("heuristic")->solve(identicalRobots(p, 3, 0.0), capped(20));
  for (const Plan& tour : none.plan.tours) EXPECT_TRUE(tour.steps.empty());
  // With min_reward, a plan reaching it that is no slower than the unconstrained best.
  const TeamProblem t = identicalRobots(p, 2, test::generousBudget(p));
  const TeamSolveResult full = makeTeamSolver("heuristic")->solve(t, capped(50));
  TeamSolveOptions o = capped(50);
  o.base.min_reward = full.reward / 2;
  const TeamSolveResult half = makeTeamSolver("heuristic")->solve(t, o);
  expectConsistent(t, half);
  EXPECT_TRUE(rewardReaches(half.reward, o.base.min_reward));
  EXPECT_LE(half.mission_time, full.mission_time + 1e-9);
}

TEST(TeamAuto, TeamOfOneIsTheOneRobotAuto) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const SearchProblem p = test::randomProblem(rng);
    const double budget = std::uniform_real_distribution<double>(0.0, 30.0)(rng);
    const SolveResult single = test::solveWith("auto", p, budget);
    TeamSolveOptions o;
    o.base.stop_on_stagnation = true;
    const TeamSolveResult team = makeTeamSolver("auto")->solve(teamOfOne(p, budget), o);
    EXPECT_EQ(steps(team.plan.tours.at(0)), steps(single.plan)) << trial;
    EXPECT_EQ(team.status, single.status);
    EXPECT_EQ(team.bound, single.bound);
  }
}

TEST(TeamAuto, TeamsGetTheHeuristicThenTheExactSolverWhenRegistered) {
  std::mt19937 rng(17);
  const std::vector<std::string> names = teamSolverNames();
  const bool exact = std::find(names.begin(), names.end(), "branch-price") != names.end();
  for (int trial = 0; trial < 30; ++trial) {
    const TeamProblem t = test::randomTeam(rng, 5, 3);
    if (t.numRobots() == 1) continue;
    const TeamSolveResult h = makeTeamSolver("heuristic")->solve(t, capped(100));
    const TeamSolveResult a = makeTeamSolver("auto")->solve(t, capped(100));
    expectConsistent(t, a);
    EXPECT_EQ(a.solver, "auto");
    EXPECT_GE(a.reward, h.reward - toleranceFor(h.reward));
    if (exact) continue;
    ASSERT_EQ(a.plan.tours.size(), h.plan.tours.size());
    for (std::size_t k = 0; k < a.plan.tours.size(); ++k) EXPECT_EQ(steps(a.plan.tours[k]), steps(h.plan.tours[k]));
    EXPECT_NE(a.auto_choice.find("no exact team solver"), std::string::npos) << a.auto_choice;
  }
}

// Above branch-price's size auto does not split its limit for a solver that would refuse: the
// heuristic keeps it all (a 3000-point team used a quarter of it and left two robots idle).
TEST(TeamAuto, AboveBranchPricesSizeTheHeuristicKeepsTheWholeLimit) {
  std::mt19937 rng(23);
  test::RandomSpec spec;
  spec.max_objects = 300;
  spec.max_viewpoints = 1;
  SearchProblem p;
  do p = test::randomProblem(rng, spec);
  while (p.numObjects() <= BranchPriceLimits{}.max_objects);
  const TeamProblem t = identicalRobots(p, 3, test::generousBudget(p) / 6);
  const TeamSolveResult a = makeTeamSolver("auto")->solve(t, capped(3));
  expectConsistent(t, a);
  EXPECT_NE(a.auto_choice.find("above branch-price's"), std::string::npos) << a.auto_choice;
  const TeamSolveResult h = makeTeamSolver("heuristic")->solve(t, capped(3));
  ASSERT_EQ(a.plan.tours.size(), h.plan.tours.size());
  for (std::size_t k = 0; k < a.plan.tours.size(); ++k) EXPECT_EQ(steps(a.plan.tours[k]), steps(h.plan.tours[k]));
}

// An unreachable min_reward: infeasible with empty tours, as for one robot (doc/tools.md).
TEST(TeamSolvers, AnUnreachableMinRewardIsInfeasibleWithEmptyTours) {
  std::mt19937 rng(29);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const TeamProblem t = test::randomTeam(rng, 5, 3);
    // Between the optimum and the total: below what the objects hold, above what the budgets allow.
    const double best = test::bruteForceTeam(t).reward;
    if (best >= t.maxReward() - 1e-6) continue;
    ++checked;
    TeamSolveOptions o = capped(30);
    o.base.min_reward = 0.5 * (best + t.maxReward());
    for (const char* solver : {"heuristic", "auto"}) {
      const TeamSolveResult r = makeTeamSolver(solver)->solve(t, o);
      EXPECT_EQ(r.status, SolveStatus::Infeasible) << solver << " trial " << trial;
      for (const Plan& tour : r.plan.tours) EXPECT_TRUE(tour.steps.empty()) << solver << " trial " << trial;
      EXPECT_EQ(r.reward, 0.0) << solver;
    }
  }
  EXPECT_GE(checked, 10);
}

// ---------------------------------------------------------------- team missions (team_simulate.h)

TEST(TeamSimulation, RestartedTeamStartsEachRobotWhereItIsWithItsBudgetLeft) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 30; ++trial) {
    const TeamProblem t = test::randomTeam(rng, 5, 3);
    std::vector<RobotState> at(t.numRobots());
    std::vector<char> done(t.numObjects(), 0), used(t.numNodes(), 0);
    for (std::size_t k = 0; k < at.size(); ++k)
      at[k] = {std::uniform_int_distribution<int>(0, static_cast<int>(t.numNodes()) - 1)(rng),
               0.5 * static_cast<double>(k)};
    done[0] = 1;
    used[t.numNodes() - 1] = 1;
    const RestartedTeam r = restartedTeam(t, at, done, used);
    validateTeamProblem(r.problem);
    for (std::size_t w = 1; w < r.node_of.size(); ++w) {
      EXPECT_FALSE(done[t.objectOf(r.node_of[w])]);
      EXPECT_FALSE(used[r.node_of[w]]);
    }
    for (std::size_t k = 0; k < at.size(); ++k) {
      const int rk = static_cast<int>(k);
      EXPECT_DOUBLE_EQ(r.problem.robots[k].budget, std::max(0.0, t.robots[k].budget - at[k].clock));
      for (std::size_t a = 0; a < r.node_of.size(); ++a)
        for (std::size_t b = 0; b < r.node_of.size(); ++b) {
          const int from = a == 0 ? at[k].node : r.node_of[a];
          if (a == 0 && b == 0) continue;
          EXPECT_DOUBLE_EQ(r.problem.travel(rk, static_cast<int>(a), static_cast<int>(b)),
                           t.travel(rk, from, r.node_of[b]));
        }
    }
  }
}

TEST(TeamSimulation, OpenLoopMeanIsThePlansExpectedRewardAndNoRobotOverruns) {
  const TeamProblem t = readTop(test::sharedDir() + "/benchmarks/top/instances/p4.3.c.txt");
  // TOP points are certain; give them p = 0.6 so that looks miss.
  TeamProblem q = t;
  for (auto& o : q.objects)
    for (auto& v : o.viewpoints) v.p_success = 0.6;
  TeamSimulationOptions o;
  o.solver = "heuristic";
  o.solve = capped(30);
  o.runs = 400;
  o.replan = false;
  const TeamSolveResult plan = makeTeamSolver("heuristic")->solve(q, o.solve);
  const TeamSimulationResult open = simulateTeam(q, o);
  EXPECT_EQ(open.replans, 0u);
  EXPECT_EQ(open.budget_violations, 0);
  EXPECT_NEAR(open.mean_reward, plan.reward, 4 * open.std_error + 1e-9);
  o.runs = 40;
  o.replan = true;
  const TeamSimulationResult replan = simulateTeam(q, o);
  EXPECT_GT(replan.replans, 0u);
  EXPECT_EQ(replan.budget_violations, 0);
  EXPECT_LE(replan.max_makespan, q.robots[0].budget + 1e-9);
  // Certain looks: both policies collect the plan's reward in every run.
  o.replan = true;
  o.runs = 5;
  const TeamSimulationResult certain = simulateTeam(t, o);
  EXPECT_EQ(certain.replans, 0u);
  EXPECT_DOUBLE_EQ(certain.mean_reward, makeTeamSolver("heuristic")->solve(t, o.solve).reward);
}

TEST(TeamSolvers, OnePlanForOneRobotOnlySolversAreRefusedNamingTheTeamSolvers) {
  EXPECT_TRUE(
      test::throwsInputError([] { makeTeamSolver("dp"); }, {"solver: 'dp' plans for one robot only; for teams use "}));
}

}  // namespace
}  // namespace osp
