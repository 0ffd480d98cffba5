#include "object_search_planner/core/solvers/solver.h"

#include <cmath>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/dmdp_milp.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/heuristic.h"

namespace osp {

std::string toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::Optimal: return "optimal";
    case SolveStatus::Feasible: return "feasible";
    case SolveStatus::Infeasible: return "infeasible";
  }
  return "unknown";
}

namespace {

// Picks a solver by problem size and says why in SolveResult::auto_choice.
class AutoSolver : public Solver {
 public:
  std::string name() const override { return "auto"; }
  SolveResult solve(const SearchProblem& problem, const SolveOptions& options) override {
    SolveResult r = DpSolver().solve(problem, options);
    r.auto_choice = "dp: the only exact solver built so far (" + std::to_string(problem.numObjects()) + " objects)";
    return r;
  }
};

}  // namespace

std::vector<std::string> solverNames() { return {"auto", "dp", "dmdp-milp", "dmdp-lp", "heuristic"}; }

std::unique_ptr<Solver> makeSolver(const std::string& name) {
  if (name == "auto") return std::make_unique<AutoSolver>();
  if (name == "dp") return std::make_unique<DpSolver>();
  if (name == "dmdp-milp") return std::make_unique<DmdpMilpSolver>();
  if (name == "dmdp-lp") return std::make_unique<DmdpLpSolver>();
  if (name == "heuristic") return std::make_unique<HeuristicSolver>();
  std::string known;
  for (const auto& n : solverNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("solver: unknown solver '" + name + "' (known: " + known + ")");
}

void validateOptions(const SolveOptions& o) {
  if (!std::isfinite(o.budget) || o.budget < 0) throw InputError("budget: must be a finite number >= 0");
  if (!std::isfinite(o.min_reward) || o.min_reward < 0) throw InputError("min_reward: must be a finite number >= 0");
  if (!std::isfinite(o.time_limit_s) || !(o.time_limit_s > 0)) throw InputError("time_limit: must be a finite number > 0");
}

void finishResult(const SearchProblem& p, const SolveOptions& o, SolveResult& r) {
  const PlanEvaluation ev = evaluatePlan(p, r.plan);
  if (!ev.valid) throw SolverError(r.solver + " returned an invalid plan: " + ev.error);
  r.reward = ev.reward;
  r.mission_time = ev.mission_time;
  if (r.status == SolveStatus::Infeasible) return;
  if (!fitsBudget(ev.mission_time, o.budget))
    throw SolverError(r.solver + " returned a plan over the budget");
  if (o.min_reward > 0 && !rewardReaches(ev.reward, o.min_reward))
    throw SolverError(r.solver + " returned a plan below min_reward");
}

}  // namespace osp
