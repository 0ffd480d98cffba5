// Team benchmarks (bench/README.team.md), one solver thread, one process:
//   bench_team top [TOP dir] [time limit s, 10] [solver, heuristic]  TOP set 4 vs best_known.csv
//   bench_team missions [time limit s, 10] [solver, auto]           one robot 2B vs 2 and 3 robots B
//   bench_team scale [time limit s, 10]                             2-5 robots x 100-2000 viewpoints, heuristic and
//   auto
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/solvers/team_solver.h"
#include "object_search_planner/io/top_format.h"

using namespace osp;

namespace {

int top(const std::string& dir, double limit, const std::string& solver) {
  const auto best = readTopBestKnownCsv(dir + "/best_known.csv");
  std::printf(
      "| file | robots | objects | tmax | %s reward | best | proven | chao1996 | vs best | time s "
      "|\n|---|---|---|---|---|---|---|---|---|---|\n",
      solver.c_str());
  int at_opt = 0, proven = 0, open_at_chao = 0, open = 0;
  for (const auto& [file, row] : best) {
    const TeamProblem t = readTop(dir + "/instances/" + file);
    TeamSolveOptions o;
    o.base.time_limit_s = limit;
    const TeamSolveResult r = makeTeamSolver(solver)->solve(t, o);
    const double ref = row.best ? *row.best : row.chao1996;
    const bool opt = row.proven && r.reward >= *row.best - 1e-6;
    if (row.proven)
      ++proven, at_opt += opt;
    else
      ++open, open_at_chao += r.reward >= row.chao1996 - 1e-6;
    std::printf("| %s | %zu | %zu | %.1f | %.0f | %s | %s | %.0f | %+.0f | %.2f |\n", file.c_str(), t.numRobots(),
                t.numObjects(), t.robots[0].budget, r.reward,
                row.best ? std::to_string(static_cast<int>(*row.best)).c_str() : "-", row.proven ? "yes" : "no",
                row.chao1996, r.reward - ref, r.solve_time_s);
    std::fflush(stdout);
  }
  std::printf("\nat the proven optimum: %d of %d; open files at least chao1996: %d of %d\n", at_opt, proven,
              open_at_chao, open);
  return 0;
}

// One robot with 2B against two and three robots with B each, all from the mission's start
// (B = half of gridMissionBudget, so the one robot has the one-robot tables' budget): the one
// robot by the one-robot solver `auto`, the teams by the team solver `solver`.
int missions(double limit, const std::string& solver) {
  std::printf(
      "| objects | viewpoints | team | budget each s | reward | makespan s | summed time s | solve s "
      "|\n|---|---|---|---|---|---|---|---|\n");
  for (int n : {20, 50, 100}) {
    const int m = 8;
    const SearchProblem p = gridMission(n, m, benchMissionSeed(n, m));
    const double b = gridMissionBudget(p) / 2;
    SolveOptions o;
    o.budget = 2 * b;
    o.time_limit_s = limit;
    const SolveResult one = makeSolver("auto")->solve(p, o);
    std::printf("| %d | %d | 1 robot, 2B (auto) | %.0f | %.2f | %.1f | %.1f | %.1f |\n", n, m, 2 * b, one.reward,
                one.mission_time, one.mission_time, one.solve_time_s);
    std::fflush(stdout);
    for (int robots : {2, 3}) {
      const TeamProblem t = identicalRobots(p, robots, b);
      TeamSolveOptions to;
      to.base.time_limit_s = limit;
      const TeamSolveResult r = makeTeamSolver(solver)->solve(t, to);
      std::printf("| %d | %d | %d robots, B (%s) | %.0f | %.2f | %.1f | %.1f | %.1f |\n", n, m, robots, solver.c_str(),
                  b, r.reward, r.makespan, r.mission_time, r.solve_time_s);
      std::fflush(stdout);
    }
  }
  return 0;
}

// 2-5 robots x 100-2000 viewpoints (objects of 10 viewpoints, each robot half the mission's
// budget, B of the missions table), each run in a child process so that its peak RSS is its own.
int scale(double limit) {
  std::printf(
      "| robots | objects | viewpoints | solver | reward | summed time s | solve s | peak RSS MB "
      "|\n|---|---|---|---|---|---|---|---|\n");
  for (int vps : {100, 1000, 2000})
    for (int robots : {2, 3, 5})
      for (const char* solver : {"heuristic", "auto"}) {
        int fd[2];
        if (pipe(fd) != 0) return 1;
        const pid_t child = fork();
        if (child == 0) {
          close(fd[0]);
          const int n = vps / 10;
          const SearchProblem p = gridMission(n, 10, benchMissionSeed(n, 10));
          const TeamProblem t = identicalRobots(p, robots, gridMissionBudget(p) / 2);
          TeamSolveOptions o;
          o.base.time_limit_s = limit;
          const TeamSolveResult r = makeTeamSolver(solver)->solve(t, o);
          const std::string line =
              std::to_string(r.reward) + " " + std::to_string(r.mission_time) + " " + std::to_string(r.solve_time_s);
          if (write(fd[1], line.c_str(), line.size()) < 0) _exit(1);
          _exit(0);
        }
        close(fd[1]);
        char buf[256] = {0};
        const ssize_t got = read(fd[0], buf, sizeof buf - 1);
        close(fd[0]);
        int status = 0;
        rusage u{};
        wait4(child, &status, 0, &u);
        double reward = 0, time = 0, solve = 0;
        if (got <= 0 || std::sscanf(buf, "%lf %lf %lf", &reward, &time, &solve) != 3) {
          std::printf("| %d | %d | %d | %s | failed (status %d) | | | |\n", robots, vps / 10, vps, solver, status);
          continue;
        }
        std::printf("| %d | %d | %d | %s | %.2f | %.1f | %.1f | %.0f |\n", robots, vps / 10, vps, solver, reward, time,
                    solve, u.ru_maxrss / 1024.0);
        std::fflush(stdout);
      }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "top";
  if (mode == "top") {
    const std::string dir = argc > 2 ? argv[2] : std::string(OSP_SHARED_DIR) + "/benchmarks/top";
    return top(dir, argc > 3 ? std::atof(argv[3]) : 10.0, argc > 4 ? argv[4] : "heuristic");
  }
  if (mode == "missions") return missions(argc > 2 ? std::atof(argv[2]) : 10.0, argc > 3 ? argv[3] : "auto");
  if (mode == "scale") return scale(argc > 2 ? std::atof(argv[2]) : 10.0);
  std::fprintf(stderr, "bench_team: unknown mode '%s' (top, missions, scale)\n", mode.c_str());
  return 2;
}
