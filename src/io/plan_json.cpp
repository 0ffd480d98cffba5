#include "object_search_planner/io/plan_json.h"

#include <cstdio>
#include <map>
#include <sstream>

namespace osp {

namespace {

// Policies are DAGs whose unfolded tree doubles per level; printing stops at the deepest level
// whose unfolded tree has at most this many nodes.
constexpr std::size_t kMaxPrintedPolicyNodes = 5000;

// A look that cannot fail (p = 1) has no missed branch to print (its stored one is unreachable).
int missedBranch(const SearchProblem& p, const PolicyNode& n) {
  return p.objects[n.object].viewpoints[n.viewpoint].p_success >= 1.0 ? -1 : n.on_failure;
}

// Nodes of the unfolded tree per depth (saturating), and the deepest depth that fits `cap`
// nodes in total (-1: the whole tree fits).
int printedDepth(const SearchProblem& p, const Policy& pol, std::size_t cap, std::size_t& printed,
                 std::size_t& unfolded) {
  std::map<int, double> level;  // DAG node -> paths into it at this depth
  if (pol.root >= 0) level[pol.root] = 1.0;
  double total = 0.0, kept = 0.0;
  int depth = -1;
  for (int d = 0; !level.empty(); ++d) {
    double here = 0.0;
    std::map<int, double> next;
    for (const auto& [i, paths] : level) {
      here += paths;
      for (int c : {pol.nodes[i].on_success, missedBranch(p, pol.nodes[i])})
        if (c >= 0) next[c] += paths;
    }
    total += here;
    if (depth < 0 && total > static_cast<double>(cap)) depth = d - 1;
    if (depth < 0) kept = total;
    level.swap(next);
  }
  printed = static_cast<std::size_t>(kept);
  unfolded = total > 1e18 ? static_cast<std::size_t>(1e18) : static_cast<std::size_t>(total);
  return depth;
}

nlohmann::json policyNodeJson(const SearchProblem& p, const Policy& pol, int index, int depth, int max_depth) {
  if (index < 0) return nullptr;  // go home
  if (max_depth >= 0 && depth > max_depth) return {{"truncated", true}};
  const PolicyNode& n = pol.nodes[index];
  const Viewpoint& v = p.objects[n.object].viewpoints[n.viewpoint];
  return {{"object", p.objects[n.object].id},
          {"viewpoint", n.viewpoint},
          {"x", v.pose.x},
          {"y", v.pose.y},
          {"yaw", v.pose.yaw},
          {"p_success", v.p_success},
          {"arrival", n.arrival},
          {"on_success", policyNodeJson(p, pol, n.on_success, depth + 1, max_depth)},
          {"on_failure", policyNodeJson(p, pol, missedBranch(p, n), depth + 1, max_depth)}};
}

// The "stats" object: the solver's counters and, for a policy, its summary under the names the
// JSON has always had (numbers as doubles, as the counters are).
nlohmann::json statsJson(const SolveResult& r) {
  nlohmann::json s = r.stats;
  if (const auto& ps = r.policy_summary) {
    s["expected_reward"] = ps->expected_reward;
    s["expected_mission_time"] = ps->expected_mission_time;
    s["worst_mission_time"] = ps->worst_mission_time;
    s["expected_looks"] = ps->expected_looks;
    s["policy_nodes"] = static_cast<double>(ps->policy_nodes);
    s["branches"] = static_cast<double>(ps->branches);
    if (ps->expected_reward_bound) s["expected_reward_bound"] = *ps->expected_reward_bound;
  }
  return s;
}

void policyLines(const SearchProblem& p, const Policy& pol, int index, int depth, int max_depth,
                 const std::string& label, std::ostringstream& os) {
  const std::string indent(2 * static_cast<std::size_t>(depth), ' ');
  if (index < 0) {
    os << indent << label << "home\n";
    return;
  }
  if (max_depth >= 0 && depth > max_depth) {
    os << indent << label << "...\n";
    return;
  }
  const PolicyNode& n = pol.nodes[index];
  const Viewpoint& v = p.objects[n.object].viewpoints[n.viewpoint];
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s[%d] at %.2f s (p %.2f, x %.2f y %.2f yaw %.2f)", p.objects[n.object].id.c_str(),
                n.viewpoint, n.arrival, v.p_success, v.pose.x, v.pose.y, v.pose.yaw);
  os << indent << label << buf << "\n";
  policyLines(p, pol, n.on_success, depth + 1, max_depth, "found -> ", os);
  policyLines(p, pol, missedBranch(p, n), depth + 1, max_depth, "missed -> ", os);
}

}  // namespace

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
  if (!r.stats.empty() || r.policy_summary) j["stats"] = statsJson(r);
  if (r.policy) {
    const PolicySummary s = r.policy_summary.value_or(PolicySummary{});
    j["expected_reward"] = s.expected_reward;
    j["expected_mission_time"] = s.expected_mission_time;
    j["worst_mission_time"] = s.worst_mission_time;
    j["expected_looks"] = s.expected_looks;
    if (o.max_looks != kUnlimitedLooks) j["max_looks"] = o.max_looks;
    std::size_t printed = 0, unfolded = 0;
    const int max_depth = printedDepth(p, *r.policy, kMaxPrintedPolicyNodes, printed, unfolded);
    j["policy"] = policyNodeJson(p, *r.policy, r.policy->root, 0, max_depth);
    j["policy_nodes"] = unfolded;  // of the unfolded tree
    if (max_depth >= 0) {
      j["policy_truncated"] = "printed to depth " + std::to_string(max_depth) + " (" + std::to_string(printed) +
                              " of " + std::to_string(unfolded) + " nodes); deeper decisions are {\"truncated\": true}";
    }
  }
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
  std::snprintf(buf, sizeof buf,
                "status %s | reward %.4g | %zu of %zu objects | mission %.2f / %.2f s | %s in %.3f s\n",
                toString(r.status).c_str(), r.reward, r.plan.steps.size(), p.numObjects(), r.mission_time, o.budget,
                r.solver.c_str(), r.solve_time_s);
  os << buf;
  if (r.policy) {
    const PolicySummary s = r.policy_summary.value_or(PolicySummary{});
    std::snprintf(buf, sizeof buf,
                  "policy: expected reward %.4g | expected mission %.2f s | worst branch %.2f / %.2f s | %.2f looks\n",
                  s.expected_reward, s.expected_mission_time, s.worst_mission_time, o.budget, s.expected_looks);
    os << buf;
    std::size_t printed = 0, unfolded = 0;
    const int max_depth = printedDepth(p, *r.policy, kMaxPrintedPolicyNodes / 10, printed, unfolded);
    policyLines(p, *r.policy, r.policy->root, 0, max_depth, "", os);
    if (max_depth >= 0)
      os << "(policy printed to depth " << max_depth << ": " << printed << " of " << unfolded << " decisions)\n";
  }
  if (!r.message.empty()) os << "note: " << r.message << "\n";
  return os.str();
}

nlohmann::json teamPlanToJson(const TeamProblem& p, const TeamSolveResult& r) {
  using nlohmann::json;
  const TeamPlanEvaluation ev = evaluateTeamPlan(p, r.plan);
  json j;
  j["problem"] = p.name;
  j["status"] = toString(r.status);
  j["reward"] = r.reward;
  j["mission_time"] = r.mission_time;
  j["makespan"] = r.makespan;
  if (r.bound) j["bound"] = *r.bound;
  j["solver"] = r.solver;
  if (!r.auto_choice.empty()) j["auto"] = r.auto_choice;
  j["solve_time_s"] = r.solve_time_s;
  if (!r.message.empty()) j["message"] = r.message;
  json robots = json::array();
  for (std::size_t k = 0; k < p.numRobots() && k < r.plan.tours.size(); ++k) {
    json steps = json::array();
    const Plan& tour = r.plan.tours[k];
    for (std::size_t i = 0; i < tour.steps.size(); ++i) {
      const PlanStep& s = tour.steps[i];
      const Viewpoint& v = p.objects[s.object].viewpoints[s.viewpoint];
      steps.push_back({{"object", p.objects[s.object].id},
                       {"viewpoint", s.viewpoint},
                       {"x", v.pose.x},
                       {"y", v.pose.y},
                       {"yaw", v.pose.yaw},
                       {"p_success", v.p_success},
                       {"arrival", ev.robots.at(k).arrival.at(i)},
                       {"departure", ev.robots.at(k).departure.at(i)}});
    }
    robots.push_back({{"id", p.robots[k].id},
                      {"budget", p.robots[k].budget},
                      {"mission_time", ev.robots.at(k).mission_time},
                      {"reward", ev.robots.at(k).reward},
                      {"plan", steps}});
  }
  j["robots"] = robots;
  if (!r.stats.empty()) j["stats"] = r.stats;
  return j;
}

std::string teamPlanToTable(const TeamProblem& p, const TeamSolveResult& r) {
  const TeamPlanEvaluation ev = evaluateTeamPlan(p, r.plan);
  std::ostringstream os;
  char buf[256];
  os << "problem " << (p.name.empty() ? "(unnamed)" : p.name) << ": " << p.numObjects() << " objects, "
     << p.numViewpoints() << " viewpoints, " << p.numRobots() << " robots\n";
  for (std::size_t k = 0; k < p.numRobots() && k < r.plan.tours.size(); ++k) {
    const Plan& tour = r.plan.tours[k];
    std::snprintf(buf, sizeof buf, "robot %s: reward %.4g | %zu objects | mission %.2f / %.2f s\n",
                  p.robots[k].id.c_str(), ev.robots.at(k).reward, tour.steps.size(), ev.robots.at(k).mission_time,
                  p.robots[k].budget);
    os << buf;
    std::snprintf(buf, sizeof buf, "  %-4s %-16s %-4s %9s %9s %9s %6s %10s %10s\n", "#", "object", "vp", "x", "y",
                  "yaw", "p", "arrive_s", "leave_s");
    os << buf;
    for (std::size_t i = 0; i < tour.steps.size(); ++i) {
      const PlanStep& s = tour.steps[i];
      const Viewpoint& v = p.objects[s.object].viewpoints[s.viewpoint];
      std::snprintf(buf, sizeof buf, "  %-4zu %-16s %-4d %9.2f %9.2f %9.2f %6.2f %10.2f %10.2f\n", i + 1,
                    p.objects[s.object].id.c_str(), s.viewpoint, v.pose.x, v.pose.y, v.pose.yaw, v.p_success,
                    ev.robots.at(k).arrival[i], ev.robots.at(k).departure[i]);
      os << buf;
    }
  }
  std::snprintf(buf, sizeof buf, "status %s | reward %.4g | mission %.2f s summed, makespan %.2f s | %s in %.3f s\n",
                toString(r.status).c_str(), r.reward, r.mission_time, r.makespan, r.solver.c_str(), r.solve_time_s);
  os << buf;
  if (r.bound) {
    std::snprintf(buf, sizeof buf, "bound %.4g\n", *r.bound);
    os << buf;
  }
  if (!r.message.empty()) os << "note: " << r.message << "\n";
  return os.str();
}

}  // namespace osp
