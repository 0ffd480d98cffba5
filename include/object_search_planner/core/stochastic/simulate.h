// Executes an OnlinePolicy against drawn (Monte Carlo) or enumerated (exact) outcomes of the
// stochastic identification model of policy.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "object_search_planner/core/stochastic/online_policies.h"

namespace osp {

struct SimulationOptions {
  double budget = 0.0;
  int max_looks = kUnlimitedLooks;
  int runs = 1000;
  std::uint64_t seed = 1;
  /// false: statistics only, in constant memory (the CLI's --runs 1e8 grew to 1.1 GB with them)
  bool keep_run_rewards = true;
};

struct SimulationResult {
  int runs = 0;
  double mean_reward = 0.0;
  double std_error = 0.0;  ///< of mean_reward (sample standard deviation / sqrt(runs))
  double mean_mission_time = 0.0;
  double max_mission_time = 0.0;
  int budget_violations = 0;         ///< runs back home after the budget
  double identified_fraction = 0.0;  ///< objects identified / objects, averaged over runs
  double mean_looks = 0.0;           ///< observations per run
  std::size_t decisions = 0;         ///< calls of OnlinePolicy::next over all runs
  double mean_decision_time_s = 0.0;
  double max_decision_time_s = 0.0;
  std::vector<double> run_rewards;  ///< per run, in run order (for paired comparisons); empty unless keep_run_rewards
};

/// Runs `runs` missions. Run k draws one uniform number per node from a std::mt19937_64 seeded
/// with `seed` (the same numbers for every policy: common random numbers); a look from node v
/// identifies its object when that number is below p_v. Throws SolverError when the policy makes
/// a move the model forbids (a used viewpoint, an identified object, too many looks).
SimulationResult simulate(const SearchProblem& problem, OnlinePolicy& policy, const SimulationOptions& options);

/// Exact expectations of a deterministic policy by enumerating every outcome branch (a copy of
/// the policy, OnlinePolicy::clone, follows each found branch; for small problems and tests).
/// Throws InputError above `max_branches` branches.
struct ExactOutcome {
  double expected_reward = 0.0;
  double expected_mission_time = 0.0;
  double worst_mission_time = 0.0;  ///< over branches with probability > 0
  double over_budget_probability = 0.0;
  std::size_t branches = 0;
};
ExactOutcome enumerateOutcomes(const SearchProblem& problem, OnlinePolicy& policy, double budget,
                               int max_looks = kUnlimitedLooks, std::size_t max_branches = 1u << 20);

}  // namespace osp
