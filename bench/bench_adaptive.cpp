// The adaptive solver (exact optimal policy for stochastic identification) on seeded random
// missions of 6, 8 and 10 objects x 3 viewpoints: p_success uniform in [0.3, 0.95], Euclidean
// times (20 x 20 m floor, 0.5 m/s, 2 s per observation) rounded to whole seconds, the budget half
// of a nearest-neighbour tour through all objects. Reports wall time, states, value pieces,
// memory, the expected reward against the one-look optimum (dp), and writes a Markdown table.
//   bench_adaptive [--md FILE] [--csv FILE] [--seeds N] [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/stochastic/adaptive.h"

using namespace osp;

namespace {

SearchProblem benchMission(int objects, unsigned seed) {
  RandomMissionSpec s;
  s.objects = objects;
  s.viewpoints_per_object = 3;
  s.unit_rewards = false;  // rewards 1-3
  s.seed = seed;
  SearchProblem p = makeRandomMission(s);
  std::mt19937 rng(seed + 1000);
  std::uniform_real_distribution<double> p_success(0.3, 0.95);
  for (auto& o : p.objects)
    for (auto& v : o.viewpoints) v.p_success = p_success(rng);
  for (auto& t : p.travelMatrix()) t = std::round(t);
  return p;
}

// Half of a nearest-neighbour tour through one viewpoint of every object, in whole seconds.
double halfTourBudget(const SearchProblem& p) {
  std::vector<char> seen(p.numObjects(), 0);
  int here = 0;
  double t = 0.0;
  for (std::size_t k = 0; k < p.numObjects(); ++k) {
    int best = -1;
    for (int w = 1; w < static_cast<int>(p.numNodes()); ++w)
      if (!seen[p.objectOf(w)] && (best < 0 || p.travel(here, w) < p.travel(here, best))) best = w;
    seen[p.objectOf(best)] = 1;
    t += p.travel(here, best) + p.observeTime(best);
    here = best;
  }
  return std::round(0.5 * (t + p.travel(here, 0)));
}

struct Row {
  int objects;
  unsigned seed;
  double budget, seconds, states, pieces, memory_mb, expected_reward, one_look, expected_time, worst, policy_nodes;
  std::string status;
};
std::vector<Row> rows;

void BM_Adaptive(benchmark::State& state) {
  const int objects = static_cast<int>(state.range(0));
  const unsigned seed = static_cast<unsigned>(state.range(1));
  const SearchProblem p = benchMission(objects, seed);
  SolveOptions o;
  o.budget = halfTourBudget(p);
  o.time_limit_s = 600;
  SolveResult r;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    r = AdaptiveSolver().solve(p, o);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const SolveResult one_look = DpSolver().solve(p, o);
  state.counters["states"] = r.stats["states"];
  state.counters["pieces"] = r.stats["value_pieces"];
  state.counters["memory_MB"] = r.stats["memory_mb"];
  state.counters["E_reward"] = r.policy_summary.value().expected_reward;
  state.counters["one_look"] = one_look.reward;
  state.counters["worst_s"] = r.policy_summary.value().worst_mission_time;
  state.counters["budget_s"] = o.budget;
  rows.push_back({objects, seed, o.budget, seconds, r.stats["states"], r.stats["value_pieces"], r.stats["memory_mb"],
                  r.policy_summary.value().expected_reward, one_look.reward,
                  r.policy_summary.value().expected_mission_time, r.policy_summary.value().worst_mission_time,
                  static_cast<double>(r.policy_summary.value().policy_nodes), toString(r.status)});
}

void writeCsv(const std::string& path) {
  std::ofstream csv(path);
  csv << "objects,viewpoints_per_object,seed,budget_s,status,time_s,states,value_pieces,memory_mb,expected_reward,"
         "one_look_reward,expected_mission_time_s,worst_mission_time_s,policy_nodes\n";
  for (const Row& r : rows)
    csv << r.objects << ",3," << r.seed << "," << r.budget << "," << r.status << "," << r.seconds << "," << r.states
        << "," << r.pieces << "," << r.memory_mb << "," << r.expected_reward << "," << r.one_look << ","
        << r.expected_time << "," << r.worst << "," << r.policy_nodes << "\n";
}

void writeMarkdown(const std::string& path) {
  std::ofstream md(path);
  md << "| mission | budget s | status | time s | states | value pieces | memory MB | E[reward] | one-look (dp) | gain "
        "| E[mission] s | worst s | policy nodes |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<int, std::vector<double>> times;
  char buf[512];
  for (const Row& r : rows) {
    std::snprintf(buf, sizeof buf,
                  "| %dx3 s%u | %.0f | %s | %.3f | %.0f | %.0f | %.1f | %.3f | %.3f | %+.1f%% | %.1f | %.0f | %.0f |\n",
                  r.objects, r.seed, r.budget, r.status.c_str(), r.seconds, r.states, r.pieces, r.memory_mb,
                  r.expected_reward, r.one_look, 100.0 * (r.expected_reward / r.one_look - 1.0), r.expected_time,
                  r.worst, r.policy_nodes);
    md << buf;
    times[r.objects].push_back(r.seconds);
  }
  md << "\n";
  for (auto& [n, t] : times) {
    std::sort(t.begin(), t.end());
    std::snprintf(buf, sizeof buf, "%dx3: median %.3f s, max %.3f s over %zu seeds\n", n, t[t.size() / 2], t.back(),
                  t.size());
    md << "- " << buf;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string md_path, csv_path;
  int seeds = 5;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--md") && i + 1 < argc)
      md_path = argv[++i];
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc)
      csv_path = argv[++i];
    else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
      seeds = std::max(1, std::atoi(argv[++i]));
    else
      rest.push_back(argv[i]);
  }
  for (int objects : {6, 8, 10})
    for (int seed = 1; seed <= seeds; ++seed)
      benchmark::RegisterBenchmark(("adaptive/" + std::to_string(objects) + "x3/seed:" + std::to_string(seed)).c_str(),
                                   BM_Adaptive)
          ->Args({objects, seed})
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!md_path.empty()) writeMarkdown(md_path);
  if (!csv_path.empty()) writeCsv(csv_path);
  return 0;
}
