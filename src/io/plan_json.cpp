#include "object_search_planner/io/plan_json.h"

#include <cstdio>
#include <sstream>

namespace osp {

nlohmann::json planToJson(const SearchProblem& p, const SolveOptions& o, const SolveResult& r) {
  using nlohmann::json;
  const PlanEvaluation ev = evaluatePlan(p, r.plan);
  json j;
  if (!p.name.empty()) j["name"] = p.name;
  j["status"] = toString(r.status);
  j["reward"] = r.reward;
  j["objects"] = r.plan.steps.size();
  j["mission_time"] = r.mission_time;
  j["budget"] = o.budget;
  if (o.min_reward > 0) j["min_reward"] = o.min_reward;
  json steps = json::array();
  for (std::size_t k = 0; k < r.plan.steps.size(); ++k) {
    const PlanStep& s = r.plan.steps[k];
    const Viewpoint& v = p.objects[s.object].viewpoints[s.viewpoint];
    steps.push_back({{"object", p.objects[s.object].id},
                     {"viewpoint", s.viewpoint},
                     {"x", v.pose.x},
                     {"y", v.pose.y},
                     {"yaw", v.pose.yaw},
                     {"p_success", v.p_success},
                     {"arrival", ev.arrival.at(k)},
                     {"departure", ev.departure.at(k)}});
  }
  j["plan"] = steps;
  j["solver"] = r.solver;
  if (!r.strategy.empty()) j["strategy"] = r.strategy;
  if (!r.auto_choice.empty()) j["auto"] = r.auto_choice;
  j["solve_time_s"] = r.solve_time_s;
  if (r.bound) j["bound"] = *r.bound;
  if (!r.message.empty()) j["message"] = r.message;
  if (!r.iterations.empty()) {
    json its = json::array();
    for (const auto& it : r.iterations)
      its.push_back({{"min_reward", it.min_reward},
                     {"status", it.solved ? toString(it.status) : std::string("not solved")},
                     {"mission_time", it.mission_time},
                     {"solve_time_s", it.solve_time_s}});
    j["iterations"] = its;
  }
  if (!r.stats.empty()) j["stats"] = r.stats;
  return j;
}

std::string planToTable(const SearchProblem& p, const SolveOptions& o, const SolveResult& r) {
  const PlanEvaluation ev = evaluatePlan(p, r.plan);
  std::ostringstream os;
  char buf[256];
  os << "problem " << (p.name.empty() ? "(unnamed)" : p.name) << ": " << p.numObjects() << " objects, "
     << p.numViewpoints() << " viewpoints, budget " << o.budget << " s\n";
  std::snprintf(buf, sizeof buf, "%-4s %-16s %-4s %9s %9s %9s %6s %10s %10s\n", "#", "object", "vp", "x", "y", "yaw",
                "p", "arrive_s", "leave_s");
  os << buf;
  for (std::size_t k = 0; k < r.plan.steps.size(); ++k) {
    const PlanStep& s = r.plan.steps[k];
    const Viewpoint& v = p.objects[s.object].viewpoints[s.viewpoint];
    std::snprintf(buf, sizeof buf, "%-4zu %-16s %-4d %9.2f %9.2f %9.2f %6.2f %10.2f %10.2f\n", k + 1,
                  p.objects[s.object].id.c_str(), s.viewpoint, v.pose.x, v.pose.y, v.pose.yaw, v.p_success,
                  ev.arrival[k], ev.departure[k]);
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "status %s | reward %.4g | %zu of %zu objects | mission %.2f / %.2f s | %s in %.3f s\n",
                toString(r.status).c_str(), r.reward, r.plan.steps.size(), p.numObjects(), r.mission_time, o.budget,
                r.solver.c_str(), r.solve_time_s);
  os << buf;
  if (!r.message.empty()) os << "note: " << r.message << "\n";
  return os.str();
}

}  // namespace osp
