// The independent reference for team solvers: brute force over every assignment of objects to
// robots and every order and viewpoint choice of each robot's objects (tiny instances only), and
// random tiny teams that exercise the model (asymmetric non-metric times, different starts,
// homes, budgets and speeds, p_success < 1). For test_team and the exact team solver's tests.
#pragma once

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "object_search_planner/core/team.h"
#include "test_support.h"

namespace osp::test {

struct TeamOptimum {
  double reward = 0.0;
  double mission_time = 0.0;  ///< the least sum of mission times among plans of maximal reward
  TeamPlan plan;
};

/// Maximal reward with every robot within its budget, then the least summed time. Per robot, the
/// lexicographically best tour of every subset of objects (every order and viewpoint choice);
/// then every assignment of objects to robots (or to none). At most ~7 objects.
inline TeamOptimum bruteForceTeam(const TeamProblem& p) {
  const std::size_t n = p.numObjects(), m = p.numRobots();
  const std::size_t subsets = std::size_t{1} << n;
  struct Best {
    bool feasible = false;
    double reward = 0.0, time = 0.0;
    Plan plan;
  };
  std::vector<std::vector<Best>> best(m, std::vector<Best>(subsets));
  for (std::size_t k = 0; k < m; ++k) {
    best[k][0] = {true, 0.0, 0.0, {}};
    Plan seq;
    std::function<void(std::size_t, int, double, double)> extend = [&](std::size_t used, int here, double t, double r) {
      for (std::size_t i = 0; i < n; ++i) {
        if (used >> i & 1) continue;
        for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v) {
          const int w = p.node(static_cast<int>(i), static_cast<int>(v));
          const double arrive = t + p.travel(static_cast<int>(k), here, w) + p.observeTime(w);
          const double rr = r + p.nodeReward(w);
          seq.steps.push_back({static_cast<int>(i), static_cast<int>(v)});
          const std::size_t s = used | std::size_t{1} << i;
          const double total = arrive + p.travel(static_cast<int>(k), w, 0);
          Best& b = best[k][s];
          if (fitsBudget(total, p.robots[k].budget) && (!b.feasible || lexBetter(rr, total, b.reward, b.time)))
            b = {true, rr, total, seq};
          extend(s, w, arrive, rr);  // times only grow: no pruning needed on tiny instances
          seq.steps.pop_back();
        }
      }
    };
    extend(0, 0, 0.0, 0.0);
  }
  TeamOptimum opt;
  bool have = false;
  std::vector<int> assign(n, 0);  // 0 = nobody, k + 1 = robot k
  for (;;) {
    std::vector<std::size_t> set(m, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (assign[i] > 0) set[assign[i] - 1] |= std::size_t{1} << i;
    double r = 0.0, t = 0.0;
    bool ok = true;
    for (std::size_t k = 0; k < m && ok; ++k) {
      const Best& b = best[k][set[k]];
      ok = b.feasible;
      r += b.reward, t += b.time;
    }
    if (ok && (!have || lexBetter(r, t, opt.reward, opt.mission_time))) {
      have = true;
      opt.reward = r, opt.mission_time = t;
      opt.plan.tours.clear();
      for (std::size_t k = 0; k < m; ++k) opt.plan.tours.push_back(best[k][set[k]].plan);
    }
    std::size_t i = 0;
    while (i < n && assign[i] == static_cast<int>(m)) assign[i++] = 0;
    if (i == n) break;
    ++assign[i];
  }
  return opt;
}

/// A random tiny team on a random problem (test_support.h randomProblem): 1..max_robots robots,
/// each its own start and home legs (asymmetric, non-metric), profiles shared by pairs of robots
/// with different speeds, budgets 0 / one object's exact round trip / huge / random.
inline TeamProblem randomTeam(std::mt19937& rng, int max_objects = 5, int max_robots = 3) {
  RandomSpec spec;
  spec.max_objects = max_objects;
  spec.max_viewpoints = 2;
  const SearchProblem base = randomProblem(rng, spec);
  const int m = std::uniform_int_distribution<int>(1, max_robots)(rng);
  TeamProblem t = identicalRobots(base, m, 0.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const std::size_t nv = t.numViewpoints();
  // A second, slower profile (non-metric: its own random matrix) for odd robots.
  TravelProfile slow = t.profiles[0];
  slow.name = "slow";
  for (double& x : slow.between) x = u01(rng) < 0.2 ? 0.0 : 1.5 * x + 3.0 * u01(rng);
  t.profiles.push_back(slow);
  for (int k = 0; k < m; ++k) {
    RobotTravel& rt = t.robot_travel[k];
    rt.profile = k % 2;
    if (k > 0)  // robot 0 keeps the base problem's start; the others start and end elsewhere
      for (std::size_t v = 0; v < nv; ++v) {
        rt.from_start[v] = 10.0 * u01(rng);
        rt.to_home[v] = u01(rng) < 0.2 ? 0.0 : 10.0 * u01(rng);
      }
    if (k > 0) rt.start_to_home = 5.0 * u01(rng);
    t.robots[k].motion_profile = t.profiles[rt.profile].name;
    const int kind = std::uniform_int_distribution<int>(0, 3)(rng);
    const int w = 1 + std::uniform_int_distribution<int>(0, static_cast<int>(nv) - 1)(rng);
    const double exact = t.travel(k, 0, w) + t.observeTime(w) + t.travel(k, w, 0);
    t.robots[k].budget = kind == 0 ? 0.0 : kind == 1 ? exact : kind == 2 ? 1e6 : 30.0 * u01(rng);
  }
  validateTeamProblem(t);
  return t;
}

}  // namespace osp::test
