// Runs one solver on the SOP benchmark files and writes reward, best known, gap, proven and time
// per file to CSV (and a Markdown table on stdout). The files are read from ../shared.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <cmath>
#include <cstdio>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/io/plan_json.h"
#include "object_search_planner/io/sop_format.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"SOP benchmark"};
  std::string solver_name = "dp", pattern = "_T40_", csv_path, shared = OSP_SHARED_DIR, strategy;
  int max_nodes = 100, min_nodes = 0;
  double time_limit = 30;
  unsigned seed = 1;
  app.add_option("--solver", solver_name);
  app.add_option("--seed", seed, "seed of the heuristic");
  app.add_option("--strategy", strategy);
  app.add_option("--pattern", pattern, "regex on the file name");
  app.add_option("--max-nodes", max_nodes);
  app.add_option("--min-nodes", min_nodes);
  app.add_option("--time-limit", time_limit);
  app.add_option("--csv", csv_path);
  app.add_option("--shared", shared);
  std::string instances_dir, best_known_csv;
  app.add_option("--dir", instances_dir, "folder of .sop files (default: the shared Set 1 instances)");
  app.add_option("--best-known", best_known_csv, "best-known CSV (default: the shared best_known.csv)");
  std::string plans_dir;
  app.add_option("--plans", plans_dir, "write each plan JSON here (for bench/verify_sop_plan.py)");
  CLI11_PARSE(app, argc, argv);

  const std::string dir = shared + "/benchmarks/sop";
  // --dir without --best-known: no best known values (gap 0).
  if (best_known_csv.empty() && instances_dir.empty()) best_known_csv = dir + "/best_known.csv";
  if (instances_dir.empty()) instances_dir = dir + "/instances";
  std::map<std::string, osp::BestKnown> best;  // file -> best known reward, proven
  try {
    if (!best_known_csv.empty()) best = osp::readBestKnownCsv(best_known_csv);
  } catch (const osp::InputError& e) {
    std::cerr << "bench_sop: " << e.what() << "\n";
    return 2;
  }
  struct Entry {
    std::size_t nodes;
    std::string name;
  };
  std::vector<Entry> files;
  const std::regex re(pattern);
  for (const auto& e : fs::directory_iterator(instances_dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() < 4 || name.substr(name.size() - 4) != ".sop" || !std::regex_search(name, re)) continue;
    const std::size_t nodes = osp::readSop(e.path().string()).numViewpoints() + 1;
    if (static_cast<int>(nodes) > max_nodes || static_cast<int>(nodes) < min_nodes) continue;
    files.push_back({nodes, name});
  }
  std::sort(files.begin(), files.end(),
            [](const Entry& a, const Entry& b) { return a.nodes != b.nodes ? a.nodes < b.nodes : a.name < b.name; });

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "file,objects,nodes,budget,solver,status,reward,best_known,gap_pct,bound,proven,time_s,message\n";
  }
  std::cout << "| file | objects | nodes | reward | best known | gap % | bound | proven | time s |\n"
            << "|---|---|---|---|---|---|---|---|---|\n";
  int proven_count = 0, at_best = 0;
  for (const Entry& f : files) {
    const osp::SearchProblem p = osp::readSop(instances_dir + "/" + f.name);
    osp::SolveOptions o;
    o.budget = *p.budget;
    o.time_limit_s = time_limit;
    o.seed = seed;
    o.strategy = strategy;
    osp::SolveResult r;
    std::string status, message;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      r = osp::makeSolver(solver_name)->solve(p, o);
      status = osp::toString(r.status);
      message = r.message;
    } catch (const std::exception& e) {
      status = "error";
      message = e.what();
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!plans_dir.empty() && status != "error") {
      fs::create_directories(plans_dir);
      std::ofstream(plans_dir + "/" + f.name + ".json") << osp::planToJson(p, o, r).dump(1) << "\n";
    }
    const double bk = best.count(f.name) ? best[f.name].reward : 0.0;  // 0: none (T100 files)
    const double gap = bk > 0 ? 100.0 * (bk - r.reward) / bk : 0.0;
    const bool proven = status == "optimal";
    proven_count += proven;
    at_best += r.reward >= bk - 1e-9;
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %zu | %zu | %.0f | %.0f | %.2f | %s | %s | %.2f |\n", f.name.c_str(),
                  p.numObjects(), f.nodes, r.reward, bk, gap,
                  r.bound ? std::to_string(static_cast<long long>(std::floor(*r.bound + 1e-6))).c_str() : "-",
                  proven ? "yes" : (status == "error" ? "error" : "no"), secs);
    std::cout << row << std::flush;
    if (csv) {
      std::replace(message.begin(), message.end(), ',', ';');
      csv << f.name << "," << p.numObjects() << "," << f.nodes << "," << o.budget << "," << solver_name << "," << status
          << "," << r.reward << "," << bk << "," << gap << "," << (r.bound ? std::to_string(*r.bound) : "") << ","
          << proven << "," << secs << "," << message << "\n";
    }
  }
  std::cout << "\n"
            << files.size() << " files: " << proven_count << " proven optimal, " << at_best
            << " at the best known reward\n";
  return 0;
}
