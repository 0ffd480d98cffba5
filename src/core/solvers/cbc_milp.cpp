#include "core/solvers/cbc_milp.h"

#include <coin/CbcModel.hpp>
#include <coin/CbcSolver.hpp>
#include <coin/CoinTime.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/isolation.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp {

CbcFault cbcFault(const SolveOptions& o) {
  if (o.inject_cbc_fault.empty()) return CbcSettings::Fault::None;
  if (o.inject_cbc_fault == "abort") return CbcSettings::Fault::Abort;
  if (o.inject_cbc_fault == "segfault") return CbcSettings::Fault::Segfault;
  if (o.inject_cbc_fault == "hang") return CbcSettings::Fault::Hang;
  throw InputError("inject_cbc_fault: unknown fault '" + o.inject_cbc_fault + "' (abort, segfault, hang)");
}

void nameColumns(OsiClpSolverInterface& model) {
  model.setIntParam(OsiNameDiscipline, 2);
  for (int i = 0; i < model.getNumCols(); ++i) model.setColName(i, "x" + std::to_string(i));
}

namespace {

// Runs inside the isolated child: the whole CbcMain0/CbcMain1 solve.
CbcOutcome solveInProcess(const OsiClpSolverInterface& base, const CbcSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  switch (s.fault) {
    case CbcSettings::Fault::Abort: std::abort();
    case CbcSettings::Fault::Segfault: std::raise(SIGSEGV); break;
    case CbcSettings::Fault::Hang:
      for (;;) pause();
    case CbcSettings::Fault::None: break;
  }

  OsiClpSolverInterface solver(base);
  solver.messageHandler()->setLogLevel(s.verbose ? 1 : 0);
  solver.getModelPtr()->messageHandler()->setLogLevel(s.verbose ? 1 : 0);
  CbcModel model(solver);
  model.messageHandler()->setLogLevel(s.verbose ? 1 : 0);
  for (const auto& g : s.cut_generators) model.addCutGenerator(g.generator, 1, g.name.c_str(), true, g.at_solution);
  if (!s.start.empty()) {
    std::vector<std::pair<std::string, double>> start;
    start.reserve(s.start.size());
    for (std::size_t i = 0; i < s.start.size(); ++i)
      start.emplace_back(solver.getColName(static_cast<int>(i)), s.start[i]);
    model.setMIPStart(start);
  }
  // The CbcSolverUsefulData variant keeps the driver's state per call instead of in statics
  // (the static variant crashed in CLP on a later solve after a time-limit abort).
  CbcSolverUsefulData data;
  CbcMain0(model, data);
  const std::string secs = std::to_string(std::max(0.01, s.time_limit_s));
  std::vector<std::string> args = {"object_search_planner",
                                   "-log",
                                   s.verbose ? "1" : "0",
                                   "-timeMode",
                                   "elapsed",
                                   "-seconds",
                                   secs,
                                   "-ratioGap",
                                   "0",
                                   "-allowableGap",
                                   "1e-9"};
  if (!s.preprocess) args.insert(args.end(), {"-preprocess", "off"});
  // CLP's presolve inside CbcMain1 crashed (SIGSEGV in libClp) on a MILP.7 instance (7 objects x
  // 6 viewpoints, seed 7062, R_min 5) and leaks; without it that solve takes 1.6 s and others are
  // as fast or faster (measured). Off for every model.
  args.insert(args.end(), {"-presolve", "off"});
  for (const auto& a : s.extra_args) args.push_back(a);
  args.insert(args.end(), {"-solve", "-quit"});
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  CbcMain1(
      static_cast<int>(argv.size()), argv.data(), model, [](CbcModel*, int) { return 0; }, data);

  CbcOutcome out;
  out.nodes = model.getNodeCount();
  out.best_bound = model.getBestPossibleObjValue();
  const bool has_solution = model.bestSolution() != nullptr;
  if (has_solution) {
    out.x.assign(model.bestSolution(), model.bestSolution() + model.getNumCols());
    out.objective = model.getObjValue();
  }
  if (model.isProvenOptimal() && has_solution)
    out.status = CbcOutcome::Status::Optimal;
  else if (model.isProvenInfeasible() || (!has_solution && model.status() == 0))
    out.status = CbcOutcome::Status::Infeasible;
  else
    out.status = has_solution ? CbcOutcome::Status::Feasible : CbcOutcome::Status::NoSolution;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string encode(const CbcOutcome& o) {
  ByteWriter w;
  w.put(static_cast<int>(o.status));
  w.putVector(o.x);
  w.put(o.objective);
  w.put(o.best_bound);
  w.put(o.nodes);
  w.put(o.seconds);
  return w.take();
}

CbcOutcome decode(const std::string& bytes) {
  ByteReader r(bytes);
  CbcOutcome o;
  o.status = static_cast<CbcOutcome::Status>(r.get<int>());
  o.x = r.getVector<double>();
  o.objective = r.get<double>();
  o.best_bound = r.get<double>();
  o.nodes = r.get<int>();
  o.seconds = r.get<double>();
  return o;
}

}  // namespace

// CBC's own -seconds stops it; the child is killed this long after, should CBC not stop (a root
// LP or a heuristic that does not look at the clock).
constexpr double kCbcGraceSeconds = 0.5;

CbcOutcome solveWithCbc(const OsiClpSolverInterface& base, const CbcSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const IsolatedRun run = runIsolated([&] { return encode(solveInProcess(base, s)); },
                                      std::max(0.01, s.time_limit_s) + kCbcGraceSeconds, s.cancel, s.memory_limit_mb);
  CbcOutcome out;
  if (run.ok()) {
    try {
      out = decode(run.payload);
    } catch (const std::exception& e) {
      out = CbcOutcome{};
      out.failure = std::string("CBC's result was unreadable: ") + e.what();
    }
  } else {
    out.crashed = run.outcome != IsolatedRun::Outcome::Cancelled && run.outcome != IsolatedRun::Outcome::TimedOut;
    out.failure = run.outcome == IsolatedRun::Outcome::Cancelled  ? "CBC was cancelled"
                  : run.outcome == IsolatedRun::Outcome::TimedOut ? "CBC did not stop at its time limit and was killed"
                                                                  : "CBC failed (" + run.error + ")";
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace osp
