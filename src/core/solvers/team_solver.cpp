#include "object_search_planner/core/solvers/team_solver.h"

#include <functional>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/team_auto.h"
#include "object_search_planner/core/solvers/team_heuristic.h"
#include "object_search_planner/core/solvers/team_branch_price.h"

namespace osp {

namespace {

struct TeamSolverEntry {
  const char* name;
  const char* description;
  std::function<std::unique_ptr<TeamSolver>()> make;
};

// One row per team solver (doc/DESIGN.md section 7): the CLIs, the node and the property tests
// pick them up by name.
const std::vector<TeamSolverEntry>& teamSolverTable() {
  static const std::vector<TeamSolverEntry> table = {
      {"auto", "the heuristic's incumbent, then branch-price when registered (a team of one: the one-robot auto)",
       [] { return std::make_unique<TeamAutoSolver>(); }},
      {"heuristic", "tours built and improved together: insertion, relocation, exchange, 2-opt*, per-tour VNS moves",
       [] { return std::make_unique<TeamHeuristicSolver>(); }},
      {"branch-price",
       "exact: branch-and-price over single-robot tours (CLP master, ESPPRC pricing, CBC restricted master); bound at "
       "any time",
       [] { return std::make_unique<TeamBranchPriceSolver>(); }},
  };
  return table;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

}  // namespace

std::vector<std::string> teamSolverNames() {
  std::vector<std::string> names;
  for (const auto& e : teamSolverTable()) names.push_back(e.name);
  return names;
}

std::unique_ptr<TeamSolver> makeTeamSolver(const std::string& name) {
  for (const auto& e : teamSolverTable())
    if (name == e.name) return e.make();
  const std::vector<std::string> single = solverNames();
  if (std::find(single.begin(), single.end(), name) != single.end())
    throw InputError("solver: '" + name + "' plans for one robot only; for teams use " + joined(teamSolverNames()));
  throw InputError("solver: unknown solver '" + name + "' (teams: " + joined(teamSolverNames()) + ")");
}

void finishTeamResult(const TeamProblem& p, const TeamSolveOptions& o, TeamSolveResult& r) {
  // An unreachable min_reward is answered with empty tours, as for one robot (doc/tools.md).
  if (r.status == SolveStatus::Infeasible && o.base.min_reward > 0)
    for (Plan& tour : r.plan.tours) tour.steps.clear();
  const TeamPlanEvaluation ev = evaluateTeamPlan(p, r.plan);
  if (!ev.valid) throw SolverError(r.solver + " returned an invalid team plan: " + ev.error);
  r.reward = ev.reward;
  r.mission_time = ev.mission_time;
  r.makespan = ev.makespan;
  r.robot_reward.clear();
  r.robot_mission_time.clear();
  for (const PlanEvaluation& e : ev.robots) {
    r.robot_reward.push_back(e.reward);
    r.robot_mission_time.push_back(e.mission_time);
  }
  if (r.status == SolveStatus::Infeasible) return;
  for (std::size_t k = 0; k < ev.within_budget.size(); ++k)
    if (!ev.within_budget[k])
      throw SolverError(r.solver + " returned a plan over robot '" + p.robots[k].id + "''s budget");
  if (o.base.min_reward > 0 && !rewardReaches(ev.reward, o.base.min_reward))
    throw SolverError(r.solver + " returned a team plan below min_reward");
  if (r.bound && r.bound < r.reward) r.bound = r.reward;  // a bound below a plan is rounding
}

TeamSolveResult teamResultOfOne(const SolveResult& one) {
  TeamSolveResult r;
  r.status = one.status;
  r.plan.tours = {one.plan};
  r.reward = one.reward;
  r.mission_time = one.mission_time;
  r.makespan = one.mission_time;
  r.robot_reward = {one.reward};
  r.robot_mission_time = {one.mission_time};
  r.bound = one.bound;
  r.solver = one.solver;
  r.solve_time_s = one.solve_time_s;
  r.message = one.message;
  r.auto_choice = one.auto_choice;
  r.stats = one.stats;
  return r;
}

}  // namespace osp
