// The exact team solver branch-price on TOP set 4 (Chao, Golden and Wasil 1996) and on STOP
// teams built from the SOP files (M robots, each with budget ceil(TMAX / M), as in Nguyen et al.
// 2025): reward, bound, proven, time per file to CSV (rows flushed as they finish) and a
// Markdown table on stdout.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/team_solver.h"
#include "object_search_planner/io/sop_format.h"
#include "object_search_planner/io/top_format.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"branch-price team benchmark"};
  std::string set = "top", pattern = ".", csv_path, shared = OSP_SHARED_DIR, solver = "branch-price";
  double time_limit = 60;
  int max_nodes = 100;
  int min_nodes = 0;
  std::vector<int> robots = {2, 3};
  app.add_option("--set", set, "top | stop");
  app.add_option("--solver", solver);
  app.add_option("--pattern", pattern, "regex on the file name");
  app.add_option("--time-limit", time_limit);
  app.add_option("--max-nodes", max_nodes, "stop: SOP files with at most this many nodes");
  app.add_option("--min-nodes", min_nodes, "stop: SOP files with at least this many nodes");
  app.add_option("--robots", robots, "stop: team sizes M");
  app.add_option("--csv", csv_path);
  app.add_option("--shared", shared);
  CLI11_PARSE(app, argc, argv);

  struct Job {
    std::string file;
    int m = 0;  // stop: team size
    std::size_t nodes = 0;
  };
  std::vector<Job> jobs;
  const std::regex re(pattern);
  std::map<std::string, osp::TopBestKnown> top_best;
  const std::string dir = shared + "/benchmarks/" + (set == "top" ? "top" : "sop");
  try {
    if (set == "top") top_best = osp::readTopBestKnownCsv(dir + "/best_known.csv");
    for (const auto& e : fs::directory_iterator(dir + "/instances")) {
      const std::string name = e.path().filename().string();
      if (!std::regex_search(name, re)) continue;
      if (set == "top") {
        jobs.push_back({name, 0, 0});
      } else {
        const std::size_t nodes = osp::readSop(e.path().string()).numViewpoints() + 1;
        if (static_cast<int>(nodes) > max_nodes || static_cast<int>(nodes) < min_nodes) continue;
        for (int m : robots) jobs.push_back({name, m, nodes});
      }
    }
  } catch (const osp::InputError& e) {
    std::cerr << "bench_team_exact: " << e.what() << "\n";
    return 2;
  }
  std::sort(jobs.begin(), jobs.end(),
            [](const Job& a, const Job& b) { return std::tie(a.nodes, a.file, a.m) < std::tie(b.nodes, b.file, b.m); });

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "file,robots,objects,budget,solver,status,reward,best,best_proven,chao1996,bound,gap_pct,time_s,nodes,"
           "columns,message\n";
  }
  std::cout << "| file | M | reward | best | bound | gap % | proven | time s | B&B nodes "
               "|\n|---|---|---|---|---|---|---|---|---|\n";
  for (const Job& j : jobs) {
    osp::TeamProblem team;
    double best = 0, chao = 0;
    bool best_proven = false;
    if (set == "top") {
      team = osp::readTop(dir + "/instances/" + j.file);
      const auto it = top_best.find(j.file);
      if (it != top_best.end()) {
        best = it->second.best.value_or(0.0);
        best_proven = it->second.proven;
        chao = it->second.chao1996;
      }
    } else {
      const osp::SearchProblem p = osp::readSop(dir + "/instances/" + j.file);
      team = osp::identicalRobots(p, j.m, std::ceil(*p.budget / j.m));
    }
    osp::TeamSolveOptions o;
    o.base.time_limit_s = time_limit;
    osp::TeamSolveResult r;
    std::string message;
    try {
      r = osp::makeTeamSolver(solver)->solve(team, o);
      message = r.message;
    } catch (const std::exception& e) {
      message = e.what();
      r.status = osp::SolveStatus::Infeasible;
    }
    const double bound = r.bound.value_or(NAN);
    const double gap = r.bound && *r.bound > 0 ? 100.0 * (*r.bound - r.reward) / *r.bound : 0.0;
    const bool proven = r.status == osp::SolveStatus::Optimal;
    std::replace(message.begin(), message.end(), ',', ';');
    if (csv.is_open())
      csv << j.file << "," << team.numRobots() << "," << team.numObjects() << "," << team.robots.front().budget << ","
          << solver << "," << osp::toString(r.status) << "," << r.reward << "," << best << "," << best_proven << ","
          << chao << "," << bound << "," << gap << "," << r.solve_time_s << "," << r.stats["nodes"] << ","
          << r.stats["columns"] << "," << message << std::endl;
    std::cout << "| " << j.file << " | " << team.numRobots() << " | " << r.reward << " | " << best << " | " << bound
              << " | " << gap << " | " << (proven ? "yes" : "no") << " | " << r.solve_time_s << " | "
              << r.stats["nodes"] << " |" << std::endl;
  }
  return 0;
}
