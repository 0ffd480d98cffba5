// The one place that talks to CBC: solves a MILP held in an OsiClpSolverInterface through the
// stand-alone solver's driver (CbcMain0/CbcMain1: its presolve, cuts and heuristics) with a
// wall-clock limit, an optional MIP start and optional extra cut generators. CBC runs in a forked
// child (core/isolation.h): an assert, a crash or a hang inside it ends that child only, and the
// caller gets Status::NoSolution with `failure` saying what happened.
// Internal to the solvers library (not installed): its users are the solvers' sources, and no
// public header names a Coin type (doc/DESIGN.md section 2).
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "object_search_planner/core/solvers/milp.h"

class OsiClpSolverInterface;
class CglCutGenerator;

namespace osp {

struct CbcCutGeneratorSpec {
  CglCutGenerator* generator = nullptr;  ///< not owned
  std::string name;
  bool at_solution = true;  ///< also called on integer solutions (lazy constraints)
};

struct CbcSettings {
  double time_limit_s = 60.0;
  bool verbose = false;
  std::vector<double> start;  ///< full column vector of a feasible solution (MIP start), or empty
  std::vector<CbcCutGeneratorSpec> cut_generators;
  bool preprocess = true;                     ///< CBC preprocessing; off when lazy cuts complete the model
  std::vector<std::string> extra_args;        ///< more CbcMain1 arguments (before -solve)
  const std::atomic<bool>* cancel = nullptr;  ///< set: the child is killed, NoSolution
  /// The child's memory beyond the caller's (SolveOptions::max_memory_mb; past it CBC fails and
  /// the solver answers with the best plan it knows).
  std::size_t memory_limit_mb = 1024;
  using Fault = CbcFault;  ///< tests: the child aborts, raises SIGSEGV or hangs before solving
  Fault fault = Fault::None;
};

struct CbcOutcome {
  using Status = MilpStatus;
  Status status = Status::NoSolution;  ///< Feasible / NoSolution: a limit stopped the search
  std::vector<double> x;
  double objective = 0.0;
  double best_bound = 0.0;  ///< proven lower bound on the (minimised) objective
  int nodes = 0;
  double seconds = 0.0;
  std::string failure;   ///< non-empty when CBC's child crashed, hung or was cancelled
  bool crashed = false;  ///< the child died of a signal or an exit (an assert), not a limit or a cancel
};

/// Names every column "x<i>" (needed for MIP starts); call before solveWithCbc.
void nameColumns(OsiClpSolverInterface& model);

/// Minimises the model's objective in a child process. The model is copied, not changed; cut
/// generators run in the child, so state they gather there does not come back.
CbcOutcome solveWithCbc(const OsiClpSolverInterface& model, const CbcSettings& settings);

}  // namespace osp
