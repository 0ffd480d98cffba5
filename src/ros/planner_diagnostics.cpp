#include "object_search_planner/ros/planner_diagnostics.h"

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <sys/resource.h>

#include <cstdio>

namespace osp {

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

bool mentionsSolverFault(const std::string& message) {
  return message.find("CBC failed") != std::string::npos || message.find("killed by signal") != std::string::npos ||
         message.find("was killed") != std::string::npos;
}

double peakRssMb(bool children) {
  rusage u{};
  getrusage(children ? RUSAGE_CHILDREN : RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void reportHealth(const PlannerHealth& h, double now_s, diagnostic_updater::DiagnosticStatusWrapper& stat) {
  using Status = diagnostic_msgs::DiagnosticStatus;
  unsigned char level = Status::OK;
  std::string summary = "ready";
  auto raise = [&](unsigned char l, const std::string& why) {
    if (l > level) level = l, summary = why;
  };
  if (h.map_received_s) {
    stat.add("map", h.map_summary);
    stat.add("map age [s]", fixed(now_s - *h.map_received_s, 1));
  } else {
    stat.add("map", "none yet");
    raise(Status::ERROR, "no map received yet");
  }
  if (!h.map_error.empty()) {
    stat.add("map error", h.map_error);
    raise(Status::WARN, "the last map was rejected");
  }
  stat.add("candidates", std::to_string(h.candidates));
  stat.add("candidates dropped (last message)", std::to_string(h.dropped_candidates));
  stat.add("calls answered", std::to_string(h.calls));
  stat.add("calls refused", std::to_string(h.refused_calls));
  stat.add("solver faults", std::to_string(h.solver_faults));
  if (h.last_solve) {
    const PlannerHealth::Solve& s = *h.last_solve;
    stat.add("last solve: solver", s.solver);
    stat.add("last solve: status", s.status);
    stat.add("last solve: age [s]", fixed(now_s - s.at_s, 1));
    stat.add("last solve: reward", fixed(s.reward, 3));
    stat.add("last solve: bound", s.bound ? fixed(*s.bound, 3) : "unknown");
    const double gap = s.bound && *s.bound > 0 ? (*s.bound - s.reward) / *s.bound : 0.0;
    stat.add("last solve: gap [%]", s.bound ? fixed(100.0 * gap, 2) : "unknown");
    stat.add("last solve: solve time [s]", fixed(s.solve_s, 3));
    stat.add("last solve: call time [s]", fixed(s.call_s, 3));
    stat.add("last solve: message", s.message);
    if (mentionsSolverFault(s.message))
      raise(Status::WARN, "the last solve had a solver fault (the answer is the best plan known)");
    if (s.status == "refused") raise(Status::WARN, "the last call was refused: " + s.message);
  }
  stat.add("peak memory [MB]", fixed(peakRssMb(), 1));
  // The largest finished solver child (CBC, CLP): each is held to max_memory_mb.
  stat.add("peak memory of a solver child [MB]", fixed(peakRssMb(true), 1));
  stat.summary(level, summary);
}

}  // namespace osp
