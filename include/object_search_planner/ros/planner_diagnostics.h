// What the planner reports on /diagnostics (diagnostic_updater): the map and its age, the
// candidates, the last solve (time, status, gap, memory) and the solver faults so far.
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include <optional>
#include <string>

namespace osp {

/// The node's health, kept under its state lock and copied out for the report.
struct PlannerHealth {
  std::optional<double> map_received_s;  ///< wall clock (s) of the last accepted map
  std::string map_summary;               ///< "384x384 at 0.050 m"
  std::string map_error;                 ///< why the last map was rejected ("" = none)
  std::size_t candidates = 0;
  std::size_t dropped_candidates = 0;
  std::size_t calls = 0;          ///< plan calls answered
  std::size_t refused_calls = 0;  ///< answered success: false
  std::size_t solver_faults = 0;  ///< a CBC/CLP child that aborted, crashed or hung
  struct Solve {
    double at_s = 0.0;  ///< wall clock when answered
    std::string solver, status, message;
    double reward = 0.0;
    std::optional<double> bound;
    double solve_s = 0.0, call_s = 0.0;
  };
  std::optional<Solve> last_solve;
};

/// Fills `stat`: ERROR while no map was ever accepted, WARN after a rejected map, a refused last
/// call or a solver fault in the last solve, else OK; key-value pairs for every field, and the
/// process's peak resident memory (MB).
void reportHealth(const PlannerHealth& health, double now_s, diagnostic_updater::DiagnosticStatusWrapper& stat);

/// True when a solve's message says a third-party child process failed (core/isolation.h).
bool mentionsSolverFault(const std::string& message);

/// Peak resident set size of this process (MB), or of its largest finished child process
/// (`children`: the CBC/CLP children of core/isolation.h), from getrusage.
double peakRssMb(bool children = false);

}  // namespace osp
