// One interface and one result type for every planner solver (doc/DESIGN.md section 5).
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/stochastic/policy.h"

namespace osp {

enum class SolveStatus { Optimal, Feasible, Infeasible };
std::string toString(SolveStatus status);

/// What a solve has so far, for feedback (action, log) during long solves.
struct SolveProgress {
  std::string solver;           ///< the stage running: heuristic, dp, compact-milp, lp-bound, ...
  double elapsed_s = 0.0;       ///< since the solve started
  double reward = 0.0;          ///< the best plan's reward so far (0 before any plan)
  std::optional<double> bound;  ///< proven upper bound on the reward, when known
};

// The memory limit of one solve when nothing else sets it (see kDefaultCliMaxMemoryMb).
constexpr std::size_t kDefaultMaxMemoryMb = 1024;

struct SolveOptions {
  double budget = 0.0;         ///< mission-time budget B (s), >= 0
  double min_reward = 0.0;     ///< > 0: fastest plan with reward >= min_reward (the CMDP query)
  double time_limit_s = 60.0;  ///< wall-clock limit for the whole solve
  unsigned seed = 1;           ///< for randomised solvers
  std::string strategy;        ///< Alg. 1 strategy for the iterative MILP ("" = solver default)
  /// Size cap, above which solvers throw ProblemTooLarge: DP labels, DMDP states (0 = defaults).
  std::size_t max_states = 0;
  /// Memory limit in MiB (>= 1) for what the solver stores: the DP's labels and walk-bound table
  /// (dp.h: dpMemorySplit); past it the DP stops with the best plan it has and says so.
  std::size_t max_memory_mb = kDefaultMaxMemoryMb;
  bool verbose = false;
  std::optional<Plan> initial_plan;  ///< a known plan within the budget (incumbent / MIP start)
  bool stop_on_stagnation = false;   ///< heuristic: stop when it stops improving, not at the time limit
  /// Set by another thread to stop early: the solver returns the best plan it has (Feasible).
  const std::atomic<bool>* cancel = nullptr;
  /// Called from the solving thread when the incumbent or the bound changes, and between stages.
  std::function<void(const SolveProgress&)> on_progress;
  /// For tests of the fault isolation: "abort", "segfault" or "hang" makes every CBC child
  /// process do that instead of solving.
  std::string inject_cbc_fault;
  /// Expert: more CbcMain1 arguments for every CBC solve of compact-milp and dmdp-milp (e.g.
  /// {"-maxNodes", "0"} stops at the root), after the planner's own and before -solve. For
  /// experiments and tests; results are then whatever those arguments make CBC return.
  std::vector<std::string> cbc_extra_args;
  /// Stochastic solvers (adaptive, adaptive-milp): observations of one object at most.
  int max_looks = kUnlimitedLooks;
  /// adaptive-milp only: bound the EXPECTED mission time by the budget (the paper's CMDP) instead
  /// of every outcome branch; some branches may then overrun.
  bool expected_time_constraint = false;
};

inline bool cancelled(const SolveOptions& o) { return o.cancel && o.cancel->load(); }

/// One MILP (or DP pass) solved inside Alg. 1.
struct IterationRecord {
  double min_reward = 0.0;
  /// false: a time limit, a cancel or a CBC fault stopped this MILP before it found a plan or
  /// proved there is none (status is then Infeasible, but nothing was proven).
  bool solved = true;
  SolveStatus status = SolveStatus::Infeasible;
  double mission_time = 0.0;
  double solve_time_s = 0.0;
};

struct SolveResult {
  SolveStatus status = SolveStatus::Infeasible;
  Plan plan;
  double reward = 0.0;
  double mission_time = 0.0;
  std::optional<double> bound;  ///< proven upper bound on reward, when known
  std::string solver;
  std::string strategy;
  double solve_time_s = 0.0;
  std::vector<IterationRecord> iterations;
  std::string message;                  ///< e.g. why the result is not proven optimal
  std::string auto_choice;              ///< set by the auto solver: what it chose and why
  std::map<std::string, double> stats;  ///< solver-specific counters (labels, nodes, cuts, ...)
  /// Adaptive solvers: the whole policy; `plan` is then its all-success branch.
  std::shared_ptr<const Policy> policy;
  /// Adaptive solvers: the policy's exact expectations and size (set with `policy`); `reward`
  /// and `mission_time` are the all-success plan's.
  std::optional<PolicySummary> policy_summary;
};

// SolveOptions::max_memory_mb: kDefaultMaxMemoryMb (above) is what a robot can afford beside
// its navigation stack (the node's default); the CLIs default to kDefaultCliMaxMemoryMb.
constexpr std::size_t kDefaultCliMaxMemoryMb = 2048;
constexpr std::size_t kDefaultDmdpMaxStates = 200'000;  // MILP.7 columns grow ~ states x viewpoints

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  /// Throws InputError for bad options, ProblemTooLarge when the method cannot handle the size.
  virtual SolveResult solve(const SearchProblem& problem, const SolveOptions& options) = 0;
};

/// Names accepted by makeSolver, in the order the CLI lists them.
std::vector<std::string> solverNames();
/// The one-line description of a solver in solverNames() ("" for other names).
std::string solverDescription(const std::string& name);
/// Throws InputError("solver: unknown ...") for names not in solverNames().
std::unique_ptr<Solver> makeSolver(const std::string& name);

/// Checks the options against the problem (budget, min_reward, time limit); throws InputError.
void validateOptions(const SolveOptions& options);
/// The longest time limit accepted (11.6 days): steady_clock::now() + 1e10 s overflowed into a
/// deadline in the past, and an empty plan "time limit reached" in 0.04 s.
constexpr double kMaxTimeLimitS = 1e6;

/// Fills reward, mission_time from evaluatePlan and checks the plan against the options; throws
/// SolverError if a solver produced an invalid or over-budget plan (a bug, never silent).
void finishResult(const SearchProblem& problem, const SolveOptions& options, SolveResult& result);

}  // namespace osp
