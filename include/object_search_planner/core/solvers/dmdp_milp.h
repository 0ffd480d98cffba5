// MILP.7 of the paper: binary occupation measures x_{s,a} over the DMDP's state-action pairs,
//   minimise   sum C(s,a) x_{s,a}                         (the paper maximises sum C x with C < 0)
//   subject to sum_a x_{s',a} - sum_{s,a} x_{s,a} p(s,a,s') = alpha_{s'}   for every state s' but
//              the final one (alpha_{s0} = 1, else 0)      (flow conservation of LP.2, gamma = 1)
//              sum R(s,a) x_{s,a} >= R_min                 (Eq. 4)
//              sum C(s,a) x_{s,a} <= B                     (optional budget row)
//              x_{s,a} in {0, 1}
// and its LP relaxation (LP.2 + Eq. 4), whose optimum may be a stochastic policy (Eq. 3).
#pragma once

#include <memory>
#include <optional>

#include "object_search_planner/core/dmdp.h"
#include "object_search_planner/core/solvers/milp.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp {

class DmdpMilp {
 public:
  /// max_states 0: kDefaultDmdpMaxStates; max_memory_mb as in Dmdp.
  DmdpMilp(const SearchProblem& problem, std::size_t max_states, std::size_t max_memory_mb = kDefaultMaxMemoryMb);
  ~DmdpMilp();

  const Dmdp& dmdp() const { return dmdp_; }
  void setMinReward(double min_reward);  ///< Eq. 4 right-hand side (0 disables)
  void setBudgetRow(std::optional<double> budget);
  /// Objective sum (time_weight * C - reward_weight * R) x: (1, 0) is MILP.7's; (1, M) the
  /// weighted lexicographic form of the 'direct' strategy; (0, 1) maximises reward alone.
  void setObjectiveWeights(double time_weight, double reward_weight);

  struct Solution {
    MilpStatus status = MilpStatus::NoSolution;
    Plan plan;  ///< valid when status is Optimal or Feasible
    double objective = 0.0;
    double best_bound = 0.0;
    double seconds = 0.0;
    std::string failure;  ///< CBC's child crashed, hung or was cancelled (status NoSolution)
  };
  /// Solves MILP.7 with CBC; the plan is the unique path of Theorem 1 (SolverError if not).
  Solution solve(double time_limit_s, const std::vector<int>* start_nodes, bool verbose) const;
  /// Cancel flag, injected fault (tests) and expert CBC arguments passed to every CBC child of solve().
  void setRunControls(const std::atomic<bool>* cancel, CbcFault fault, std::vector<std::string> extra_args = {}) {
    cancel_ = cancel;
    fault_ = fault;
    extra_args_ = std::move(extra_args);
  }

  struct Relaxation {
    bool feasible = false;
    double objective = 0.0;
    std::vector<double> x;               ///< occupation measures
    int fractional_states = 0;           ///< states whose policy (Eq. 3) mixes actions
    std::vector<int> argmax_path_nodes;  ///< following the most probable action from s0
  };
  /// LP.2 + Eq. 4 (+ budget row) with CLP.
  Relaxation solveRelaxation() const;

  /// Theorem 1: the binary solution is one path s0 -> final; returns its viewpoint nodes.
  std::vector<int> pathOf(const std::vector<double>& x) const;
  /// The occupation-measure vector of a plan (feasible for every R_min up to its reward).
  std::vector<double> occupationOf(const std::vector<int>& nodes) const;

 private:
  const SearchProblem& problem_;
  Dmdp dmdp_;
  struct Model;  // the CLP model (dmdp_milp.cpp): no Coin type in this header
  std::unique_ptr<Model> model_;
  int reward_row_ = 0;
  int budget_row_ = 0;
  const std::atomic<bool>* cancel_ = nullptr;
  CbcFault fault_ = CbcFault::None;
  std::vector<std::string> extra_args_;
  std::size_t max_memory_mb_ = kDefaultMaxMemoryMb;  // each CBC child's (CbcSettings::memory_limit_mb)
};

/// `--solver dmdp-milp`: Alg. 1 over MILP.7 (strategy from SolveOptions::strategy).
class DmdpMilpSolver : public Solver {
 public:
  std::string name() const override { return "dmdp-milp"; }
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override;
};

/// `--solver dmdp-lp`: the LP relaxation as a diagnostic; its plan follows the argmax policy.
class DmdpLpSolver : public Solver {
 public:
  std::string name() const override { return "dmdp-lp"; }
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override;
};

}  // namespace osp
