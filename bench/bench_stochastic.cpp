// Stochastic identification (issue 15): the scalable policies of core/stochastic/online_policies
// against the exact adaptive optimum on small random missions, and against each other on 20-100
// objects (Monte Carlo with common random numbers: every policy sees the same outcome draws).
//
//   bench_stochastic small [--csv F] [--seeds N] [--exact adaptive|bellman|none] [--only NxM] [--exact-time-limit S]
//                          [--budget-fraction F] [--max-viewpoints N (bellman)] [--metric 0|1]
//   bench_stochastic large [--csv F] [--runs N[,N..] (per size)] [--rollout-runs N[,N..]] [--time-limit S]
//                          [--sizes 20,50,100] [--solver S] [--policies replan,...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/random_problem.h"
#include "object_search_planner/core/solvers/insertion.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/stochastic/online_policies.h"
#include "object_search_planner/core/stochastic/simulate.h"
#include "stochastic_reference.h"

using namespace osp;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A random mission (grid-like: asymmetric, non-metric) with p drawn uniformly in [0.3, 0.95].
SearchProblem mission(int objects, int viewpoints, unsigned seed, bool metric) {
  RandomMissionSpec spec;
  spec.objects = objects;
  spec.viewpoints_per_object = viewpoints;
  spec.width_m = 10.0 * std::sqrt(static_cast<double>(objects));
  spec.grid_like = true;
  spec.unit_rewards = false;
  spec.seed = seed;
  SearchProblem p = makeRandomMission(spec);
  std::mt19937 rng(seed * 7919u + 13u);
  std::uniform_real_distribution<double> p_dist(0.3, 0.95);
  for (auto& o : p.objects)
    for (auto& v : o.viewpoints) v.p_success = p_dist(rng);
  if (metric) closeUnderShortestPaths(p);
  return p;
}

// A fraction of a greedy tour through every object's best viewpoint: not everything fits.
double budgetFor(const SearchProblem& p, double fraction) { return fraction * tourTime(p, greedyInsertion(p, 1e18)); }

bool hasSolver(const std::string& name) {
  for (const auto& n : solverNames())
    if (n == name) return true;
  return false;
}

const std::vector<std::string> kPolicies = {"replan", "replan-multi", "open-loop", "rollout"};

std::string arg(int argc, char** argv, const std::string& flag, const std::string& fallback) {
  for (int i = 2; i + 1 < argc; ++i)
    if (argv[i] == flag) return argv[i + 1];
  return fallback;
}

int small(int argc, char** argv) {
  const std::string csv_path = arg(argc, argv, "--csv", "bench/results/stochastic_small.csv");
  const int seeds = std::atoi(arg(argc, argv, "--seeds", "3").c_str());
  std::string exact = arg(argc, argv, "--exact", hasSolver("adaptive") ? "adaptive" : "bellman");
  const double fraction = std::atof(arg(argc, argv, "--budget-fraction", "0.8").c_str());
  const bool metric = arg(argc, argv, "--metric", "1") == "1";
  const std::size_t max_vp = std::strtoul(arg(argc, argv, "--max-viewpoints", "16").c_str(), nullptr, 10);
  std::ofstream csv(csv_path);
  csv << "objects,viewpoints,seed,budget,exact_method,exact_reward,exact_time_s";
  for (const auto& n : kPolicies) csv << "," << n << "_reward," << n << "_pct";
  csv << "\n";
  std::printf("| objects x viewpoints | seed | budget s | exact (%s) | time s |", exact.c_str());
  for (const auto& n : kPolicies) std::printf(" %s %% |", n.c_str());
  std::printf("\n|---|---|---|---|---|");
  for (std::size_t k = 0; k < kPolicies.size(); ++k) std::printf("---|");
  std::printf("\n");
  std::vector<double> pct_sum(kPolicies.size(), 0.0), pct_min(kPolicies.size(), 1e9);
  int instances = 0, violations = 0;
  const std::string only = arg(argc, argv, "--only", "");  // e.g. 8x4: that size alone
  for (int n : {4, 5, 6, 7, 8})
    for (int m : {2, 3, 4})
      for (int s = 1; s <= seeds; ++s) {
        if (!only.empty() && only != std::to_string(n) + "x" + std::to_string(m)) continue;
        const unsigned seed = static_cast<unsigned>(1000 * n + 10 * m + s);
        const SearchProblem p = mission(n, m, seed, metric);
        const double budget = budgetFor(p, fraction);
        const auto t0 = Clock::now();
        double exact_reward = 0.0;
        if (exact == "adaptive") {
          SolveOptions so;
          so.budget = budget;
          so.time_limit_s = std::atof(arg(argc, argv, "--exact-time-limit", "600").c_str());
          SolveResult r;
          try {
            r = makeSolver("adaptive")->solve(p, so);
          } catch (const ProblemTooLarge& e) {
            std::fprintf(stderr, "%dx%d seed %u: %s, skipped\n", n, m, seed, e.what());
            continue;
          }
          if (r.status != SolveStatus::Optimal || !r.policy) {
            std::fprintf(stderr, "%dx%d seed %u: adaptive not optimal (%s), skipped\n", n, m, seed, r.message.c_str());
            continue;
          }
          exact_reward = evaluatePolicy(p, *r.policy, budget).expected_reward;
        } else if (exact == "none") {  // the policies alone (their budget check)
          exact_reward = 0.0;
        } else {
          if (p.numViewpoints() > max_vp) continue;  // beyond the unmemoised recursion
          exact_reward = test::bellmanReference(p, budget).value.reward;
        }
        const double exact_time = since(t0);
        std::printf("| %dx%d | %u | %.1f | %.4f | %.2f |", n, m, seed, budget, exact_reward, exact_time);
        csv << n << "," << m << "," << seed << "," << budget << "," << exact << "," << exact_reward << ","
            << exact_time;
        for (std::size_t k = 0; k < kPolicies.size(); ++k) {
          OnlinePolicyOptions o;
          o.budget = budget;
          o.solver = "dp";  // exact and deterministic replans: the policies' own value, no solver gap
          o.time_limit_s = 60;
          auto policy = makeOnlinePolicy(kPolicies[k], p, o);
          const ExactOutcome ev = enumerateOutcomes(p, *policy, budget);
          violations += ev.over_budget_probability > 0;
          const double pct = exact_reward > 0 ? 100.0 * ev.expected_reward / exact_reward : 100.0;
          pct_sum[k] += pct;
          pct_min[k] = std::min(pct_min[k], pct);
          std::printf(" %.2f |", pct);
          csv << "," << ev.expected_reward << "," << pct;
        }
        std::printf("\n");
        std::fflush(stdout);
        csv << std::endl;  // flushed: a long run keeps what it measured
        ++instances;
      }
  std::printf("| **mean** (%d instances) | | | | |", instances);
  for (std::size_t k = 0; k < kPolicies.size(); ++k)
    std::printf(" **%.2f** |", instances ? pct_sum[k] / instances : 0.0);
  std::printf("\n| **min** | | | | |");
  for (std::size_t k = 0; k < kPolicies.size(); ++k) std::printf(instances ? " %.2f |" : " - |", pct_min[k]);
  std::printf("\n\nBranches over the budget: %d (of %d policy-instance pairs, every outcome branch enumerated).\n",
              violations, instances * static_cast<int>(kPolicies.size()));
  return 0;
}

std::vector<int> parseSizes(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::atoi(item.c_str()));
  return out;
}

int large(int argc, char** argv) {
  const std::string csv_path = arg(argc, argv, "--csv", "bench/results/stochastic_large.csv");
  const std::vector<int> runs_per_size = parseSizes(arg(argc, argv, "--runs", "100"));  // one, or one per size
  const double limit = std::atof(arg(argc, argv, "--time-limit", "1").c_str());
  const std::string solver = arg(argc, argv, "--solver", "heuristic");
  const int viewpoints = std::atoi(arg(argc, argv, "--viewpoints", "4").c_str());
  const double fraction = std::atof(arg(argc, argv, "--budget-fraction", "0.4").c_str());
  const bool metric = arg(argc, argv, "--metric", "1") == "1";
  std::ofstream csv(csv_path);
  csv << "objects,viewpoints,budget,policy,solver,runs,mean_reward,std_error,mean_mission_time,max_mission_time,"
         "budget_violations,identified_fraction,mean_looks,mean_decision_s,max_decision_s,wall_s,diff_vs_replan,diff_"
         "std_error\n";
  std::printf(
      "| objects x viewpoints | budget s | policy | runs | mean reward +- s.e. | - replan (paired) +- s.e. | "
      "identified %% | looks | mission s (max) | over budget | decision s mean (max) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  const std::vector<int> sizes = parseSizes(arg(argc, argv, "--sizes", "20,50,100"));
  std::vector<std::string> policies;  // replan first: the others are compared with it run by run
  {
    std::stringstream ss(arg(argc, argv, "--policies", "replan,replan-multi,open-loop,rollout"));
    for (std::string item; std::getline(ss, item, ',');) policies.push_back(item);
  }
  // rollout makes two plans per candidate per decision: fewer runs (the first ones, same draws)
  const std::vector<int> rollout_runs = parseSizes(arg(argc, argv, "--rollout-runs", arg(argc, argv, "--runs", "100")));
  for (std::size_t size_index = 0; size_index < sizes.size(); ++size_index) {
    const int n = sizes[size_index];
    const int policy_runs = runs_per_size[std::min(size_index, runs_per_size.size() - 1)];
    const SearchProblem p = mission(n, viewpoints, static_cast<unsigned>(100 * n + viewpoints), metric);
    const double budget = budgetFor(p, fraction);
    std::vector<double> replan_rewards;
    for (const auto& name : policies) {
      const int runs = name == "rollout"
                           ? std::min(policy_runs, rollout_runs[std::min(size_index, rollout_runs.size() - 1)])
                           : policy_runs;
      OnlinePolicyOptions o;
      o.budget = budget;
      o.solver = solver;
      o.time_limit_s = limit;
      auto policy = makeOnlinePolicy(name, p, o);
      SimulationOptions so;
      so.budget = budget;
      so.runs = runs;
      so.seed = 1;
      const auto t0 = Clock::now();
      const SimulationResult r = simulate(p, *policy, so);
      const double wall = since(t0);
      // Every policy sees the same draws (same seed): the per-run differences are paired.
      if (name == "replan") replan_rewards = r.run_rewards;
      double diff = 0.0, diff_sq = 0.0;
      for (int k = 0; k < runs && k < static_cast<int>(replan_rewards.size()); ++k) {
        const double d = r.run_rewards[k] - replan_rewards[k];
        diff += d;
        diff_sq += d * d;
      }
      diff /= runs;
      const double diff_se =
          runs > 1 ? std::sqrt(std::max(0.0, (diff_sq - runs * diff * diff) / (runs - 1)) / runs) : 0.0;
      std::printf(
          "| %dx%d | %.0f | %s | %d | %.3f +- %.3f | %+.3f +- %.3f | %.1f | %.1f | %.1f (%.1f) | %d | %.4f (%.3f) |\n",
          n, viewpoints, budget, name.c_str(), runs, r.mean_reward, r.std_error, diff, diff_se,
          100.0 * r.identified_fraction, r.mean_looks, r.mean_mission_time, r.max_mission_time, r.budget_violations,
          r.mean_decision_time_s, r.max_decision_time_s);
      std::fflush(stdout);
      csv << n << "," << viewpoints << "," << budget << "," << name << "," << solver << "," << runs << ","
          << r.mean_reward << "," << r.std_error << "," << r.mean_mission_time << "," << r.max_mission_time << ","
          << r.budget_violations << "," << r.identified_fraction << "," << r.mean_looks << "," << r.mean_decision_time_s
          << "," << r.max_decision_time_s << "," << wall << "," << diff << "," << diff_se << std::endl;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "small") return small(argc, argv);
  if (mode == "large") return large(argc, argv);
  std::fprintf(stderr, "usage: bench_stochastic small|large [options]\n");
  return 2;
}
