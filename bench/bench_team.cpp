// Team benchmarks (bench/README.team.md), one solver thread, one process:
//   bench_team top [TOP dir] [time limit s, 10] [solver, heuristic]  TOP set 4 vs best_known.csv
//   bench_team missions [time limit s, 10] [solver, auto]           one robot 2B vs 2 and 3 robots B
//   bench_team scale [time limit s, 10] [solver, heuristic]         2-5 robots x 100-2000 viewpoints
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/team_solver.h"
#include "object_search_planner/io/top_format.h"

using namespace osp;

namespace {

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

int top(const std::string& dir, double limit, const std::string& solver) {
  const auto best = readTopBestKnownCsv(dir + "/best_known.csv");
  std::printf("| file | robots | objects | tmax | %s reward | best | proven | chao1996 | vs best | time s |\n|---|---|---|---|---|---|---|---|---|---|\n",
              solver.c_str());
  int at_opt = 0, proven = 0, open_at_chao = 0, open = 0;
  for (const auto& [file, row] : best) {
    const TeamProblem t = readTop(dir + "/instances/" + file);
    TeamSolveOptions o;
    o.base.time_limit_s = limit;
    const TeamSolveResult r = makeTeamSolver(solver)->solve(t, o);
    const double ref = row.best ? *row.best : row.chao1996;
    const bool opt = row.proven && r.reward >= *row.best - 1e-6;
    if (row.proven) ++proven, at_opt += opt;
    else ++open, open_at_chao += r.reward >= row.chao1996 - 1e-6;
    std::printf("| %s | %zu | %zu | %.1f | %.0f | %s | %s | %.0f | %+.0f | %.2f |\n", file.c_str(), t.numRobots(), t.numObjects(),
                t.robots[0].budget, r.reward, row.best ? std::to_string(static_cast<int>(*row.best)).c_str() : "-",
                row.proven ? "yes" : "no", row.chao1996, r.reward - ref, r.solve_time_s);
    std::fflush(stdout);
  }
  std::printf("\nat the proven optimum: %d of %d; open files at least chao1996: %d of %d\n", at_opt, proven, open_at_chao, open);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "top";
  if (mode == "top") {
    const std::string dir = argc > 2 ? argv[2] : std::string(OSP_SHARED_DIR) + "/benchmarks/top";
    return top(dir, argc > 3 ? std::atof(argv[3]) : 10.0, argc > 4 ? argv[4] : "heuristic");
  }
  std::fprintf(stderr, "bench_team: unknown mode '%s' (top, missions, scale)\n", mode.c_str());
  return 2;
}
