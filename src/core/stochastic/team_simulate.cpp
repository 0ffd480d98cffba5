#include "object_search_planner/core/stochastic/team_simulate.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>

#include "object_search_planner/core/errors.h"

namespace osp {

RestartedTeam restartedTeam(const TeamProblem& p, const std::vector<RobotState>& robots,
                            const std::vector<char>& done_object, const std::vector<char>& used_node) {
  RestartedTeam r;
  TeamProblem& t = r.problem;
  t.name = p.name;
  t.robots = p.robots;
  r.node_of.push_back(0);
  for (std::size_t i = 0; i < p.numObjects(); ++i) {
    if (done_object[i]) continue;
    SearchObject o{p.objects[i].id, p.objects[i].reward, {}};
    for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v) {
      const int w = p.node(static_cast<int>(i), static_cast<int>(v));
      if (used_node[w]) continue;
      o.viewpoints.push_back(p.objects[i].viewpoints[v]);
      r.node_of.push_back(w);
    }
    if (!o.viewpoints.empty()) t.objects.push_back(std::move(o));
  }
  const std::size_t nv = r.node_of.size() - 1;
  for (const TravelProfile& prof : p.profiles) {
    TravelProfile q{prof.name, std::vector<double>(nv * nv)};
    for (std::size_t a = 0; a < nv; ++a)
      for (std::size_t b = 0; b < nv; ++b)
        q.between[a * nv + b] =
            prof.between[static_cast<std::size_t>(r.node_of[a + 1] - 1) * p.numViewpoints() + (r.node_of[b + 1] - 1)];
    t.profiles.push_back(std::move(q));
  }
  for (std::size_t k = 0; k < p.numRobots(); ++k) {
    const int at = robots[k].node;
    RobotTravel rt;
    rt.profile = p.robot_travel[k].profile;
    rt.from_start.resize(nv);
    rt.to_home.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      rt.from_start[v] = p.travel(static_cast<int>(k), at, r.node_of[v + 1]);
      rt.to_home[v] = p.travel(static_cast<int>(k), r.node_of[v + 1], 0);
    }
    rt.start_to_home = p.travel(static_cast<int>(k), at, 0);
    t.robot_travel.push_back(std::move(rt));
    t.robots[k].budget = std::max(0.0, p.robots[k].budget - robots[k].clock);
  }
  t.finalize();
  return r;
}

namespace {

struct Robot {
  RobotState state;
  std::deque<int> queue;  // original nodes still to look from
  bool left = false;      // has left its start
};

}  // namespace

TeamSimulationResult simulateTeam(const TeamProblem& p, const TeamSimulationOptions& o) {
  validateTeamProblem(p);
  if (o.runs < 1) throw InputError("runs: must be at least 1");
  auto solver = makeTeamSolver(o.solver);
  // The first plan does not depend on the outcomes: solved once.
  const TeamSolveResult first = solver->solve(p, o.solve);
  TeamSimulationResult res;
  res.runs = o.runs;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const std::size_t m = p.numRobots();
  double sum = 0.0, sum_sq = 0.0;
  for (int run = 0; run < o.runs; ++run) {
    std::vector<double> draw(p.numNodes());
    for (double& d : draw) d = u01(rng);
    std::vector<Robot> robots(m);
    for (std::size_t k = 0; k < m; ++k)
      for (const PlanStep& s : first.plan.tours[k].steps) robots[k].queue.push_back(p.node(s.object, s.viewpoint));
    std::vector<char> identified(p.numObjects(), 0), used(p.numNodes(), 0);
    double reward = 0.0;
    int looks = 0;
    for (;;) {
      // The next event: the earliest look to finish.
      std::size_t k = m;
      double finish = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < m; ++j) {
        if (robots[j].queue.empty()) continue;
        const int w = robots[j].queue.front();
        const double t =
            robots[j].state.clock + p.travel(static_cast<int>(j), robots[j].state.node, w) + p.observeTime(w);
        if (t < finish) finish = t, k = j;
      }
      if (k == m) break;
      Robot& r = robots[k];
      const int w = r.queue.front();
      r.queue.pop_front();
      const int obj = p.objectOf(w);
      if (used[w] || identified[obj]) throw SolverError(o.solver + " planned a used viewpoint or an identified object");
      used[w] = 1;
      r.state = {w, finish};
      r.left = true;
      ++looks;
      const bool success = draw[w] < p.viewpointAt(w).p_success;
      if (success) {
        identified[obj] = 1;
        reward += p.objects[obj].reward;
        continue;
      }
      if (!o.replan) continue;
      // Replan every robot from where it is.
      std::vector<RobotState> at(m);
      std::vector<char> done = identified;
      std::vector<char> busy(m, 0);
      for (std::size_t j = 0; j < m; ++j) {
        Robot& q = robots[j];
        if (j == k) {
          at[j] = q.state;
        } else if (!q.queue.empty()) {  // on its way: its look in progress is kept
          const int head = q.queue.front();
          at[j] = {head, q.state.clock + p.travel(static_cast<int>(j), q.state.node, head) + p.observeTime(head)};
          done[p.objectOf(head)] = 1;
          busy[j] = 1;
        } else if (!q.left) {
          at[j] = {0, finish};  // never left: leaves now
        } else {
          at[j] = {q.state.node, p.robots[j].budget};  // on its way home: no budget left
        }
      }
      const RestartedTeam rt = restartedTeam(p, at, done, used);
      if (rt.problem.numObjects() == 0) {  // nothing left to plan: the looks in progress finish
        for (std::size_t j = 0; j < m; ++j)
          if (!busy[j]) robots[j].queue.clear();
        continue;
      }
      ++res.replans;
      const TeamSolveResult again = solver->solve(rt.problem, o.solve);
      for (std::size_t j = 0; j < m; ++j) {
        Robot& q = robots[j];
        const int head = busy[j] ? q.queue.front() : -1;
        q.queue.clear();
        if (head >= 0) q.queue.push_back(head);
        for (const PlanStep& s : again.plan.tours[j].steps)
          q.queue.push_back(rt.node_of[rt.problem.node(s.object, s.viewpoint)]);
        if (!q.left && !busy[j] && !q.queue.empty()) q.state.clock = finish;  // it leaves now
      }
    }
    double total = 0.0, makespan = 0.0;
    bool over = false;
    for (std::size_t j = 0; j < m; ++j) {
      const Robot& q = robots[j];
      const double t = q.left ? q.state.clock + p.travel(static_cast<int>(j), q.state.node, 0) : 0.0;
      total += t;
      makespan = std::max(makespan, t);
      over = over || !fitsBudget(t, p.robots[j].budget);
    }
    res.budget_violations += over;
    res.mean_mission_time += total;
    res.mean_makespan += makespan;
    res.max_makespan = std::max(res.max_makespan, makespan);
    res.mean_looks += looks;
    res.identified_fraction +=
        p.numObjects() ? std::count(identified.begin(), identified.end(), 1) / static_cast<double>(p.numObjects())
                       : 0.0;
    sum += reward;
    sum_sq += reward * reward;
  }
  const double n = o.runs;
  res.mean_reward = sum / n;
  res.std_error = o.runs > 1 ? std::sqrt(std::max(0.0, (sum_sq - sum * sum / n) / (n - 1)) / n) : 0.0;
  res.mean_mission_time /= n;
  res.mean_makespan /= n;
  res.mean_looks /= n;
  res.identified_fraction /= n;
  return res;
}

}  // namespace osp
