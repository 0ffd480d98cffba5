// Random instances shaped like robot missions (objects scattered over a floor, viewpoints on a
// ring around each, grid-like asymmetric non-metric travel times): solve time and gap of `auto`
// and of the heuristic as the size grows.
//   bench_missions [OUT.csv] [time limit s, 30] [sizes, e.g. 20x4,50x8; all of 20-200 x 4-12]
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/core/solvers/solver.h"

using namespace osp;

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "bench/results/missions.csv";
  const double limit = argc > 2 ? std::atof(argv[2]) : 30.0;
  std::vector<std::pair<int, int>> sizes;
  if (argc > 3) {
    std::stringstream list(argv[3]);
    std::string item;
    int n = 0, m = 0;
    while (std::getline(list, item, ','))
      if (std::sscanf(item.c_str(), "%dx%d", &n, &m) == 2) sizes.push_back({n, m});
  } else {
    for (int n : {20, 50, 100, 200})
      for (int m : {4, 8, 12}) sizes.push_back({n, m});
  }
  std::ofstream csv(out);
  csv << "objects,viewpoints,budget,solver,choice,status,reward,bound,gap_pct,time_s,heuristic_reward,heuristic_time_s,"
         "lp_bound,lp_bound_model\n";
  std::printf(
      "| objects | viewpoints | budget s | auto: status | reward | bound | gap %% | time s | chose | heuristic (10 s) "
      "reward |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [n, m] : sizes) {
    const SearchProblem p = gridMission(n, m, benchMissionSeed(n, m));
    SolveOptions o;
    o.budget = gridMissionBudget(p);
    o.time_limit_s = limit;
    const auto t0 = std::chrono::steady_clock::now();
    const SolveResult a = makeSolver("auto")->solve(p, o);
    const double ta = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    SolveOptions h = o;
    h.time_limit_s = 10.0;
    const SolveResult hr = makeSolver("heuristic")->solve(p, h);
    const double bound = a.bound ? *a.bound : p.maxReward();
    const double gap = bound > 0 ? 100.0 * (bound - a.reward) / bound : 0.0;
    auto stat = [&](const char* key) { return a.stats.count(key) ? std::to_string(a.stats.at(key)) : std::string(); };
    std::string choice = a.auto_choice.substr(0, a.auto_choice.find(' '));
    std::printf("| %d | %d | %.0f | %s | %.2f | %.2f | %.2f | %.1f | %s | %.2f |\n", n, m, o.budget,
                toString(a.status).c_str(), a.reward, bound, gap, ta, choice.c_str(), hr.reward);
    std::fflush(stdout);
    csv << n << "," << m << "," << o.budget << ",auto," << choice << "," << toString(a.status) << "," << a.reward << ","
        << bound << "," << gap << "," << ta << "," << hr.reward << "," << hr.solve_time_s << "," << stat("lp_bound")
        << "," << stat("lp_bound_model") << "\n";
  }
  return 0;
}
