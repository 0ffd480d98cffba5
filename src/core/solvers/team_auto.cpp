#include "object_search_planner/core/solvers/team_auto.h"

#include <algorithm>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/team_branch_price.h"

namespace osp {

namespace {

// The heuristic's share of the time when an exact team solver follows: on TOP set 4 it reaches
// its final reward within a few seconds, and the exact solver wants the rest.
constexpr double kHeuristicShare = 0.25;
constexpr const char* kExactTeamSolver = "branch-price";

}  // namespace

TeamSolveResult TeamAutoSolver::solve(const TeamProblem& problem, const TeamSolveOptions& options) {
  validateTeamProblem(problem);
  if (problem.numRobots() == 1) {
    SolveOptions one = options.base;
    one.budget = problem.robots[0].budget;
    if (options.initial_team_plan && options.initial_team_plan->tours.size() == 1)
      one.initial_plan = options.initial_team_plan->tours[0];
    TeamSolveResult r = teamResultOfOne(makeSolver("auto")->solve(problem.robotProblem(0), one));
    finishTeamResult(problem, options, r);
    return r;
  }
  const Deadline deadline(options.base.time_limit_s);
  const std::vector<std::string> names = teamSolverNames();
  // branch-price maximises the reward: the least-time query (min_reward) is the heuristic's alone.
  // Above branch-price's size it would refuse: the heuristic keeps the whole limit.
  const bool too_large = problem.numObjects() > BranchPriceLimits{}.max_objects;
  const bool exact = options.base.min_reward <= 0 && !too_large &&
                     std::find(names.begin(), names.end(), kExactTeamSolver) != names.end();
  TeamSolveOptions h = options;
  if (exact) {
    h.base.time_limit_s = options.base.time_limit_s * kHeuristicShare;
    h.base.stop_on_stagnation = true;
  }
  TeamSolveResult best = makeTeamSolver("heuristic")->solve(problem, h);
  best.auto_choice =
      "heuristic (" + std::to_string(problem.numRobots()) + " robots, " + std::to_string(problem.numObjects()) +
      " objects" +
      (exact                         ? ""
       : options.base.min_reward > 0 ? "; a min_reward query"
       : too_large ? "; above branch-price's " + std::to_string(BranchPriceLimits{}.max_objects) + " objects"
                   : "; no exact team solver registered") +
      ")";
  const double left = deadline.secondsLeft();  // read once: the exact solve needs a limit > 0
  if (exact && left > 0 && !cancelled(options.base)) {
    TeamSolveOptions e = options;
    e.base.time_limit_s = left;
    if (best.status != SolveStatus::Infeasible) e.initial_team_plan = best.plan;
    try {
      TeamSolveResult r = makeTeamSolver(kExactTeamSolver)->solve(problem, e);
      const bool take = r.status != SolveStatus::Infeasible &&
                        (best.status == SolveStatus::Infeasible || r.status == SolveStatus::Optimal ||
                         lexBetter(r.reward, r.mission_time, best.reward, best.mission_time));
      const std::optional<double> bound = r.bound;
      if (take || (r.status == SolveStatus::Infeasible && best.status == SolveStatus::Infeasible)) {
        r.auto_choice = std::string(kExactTeamSolver) + " (after the heuristic's " + std::to_string(best.reward) + ")";
        best = std::move(r);
      } else {
        best.auto_choice += "; " + std::string(kExactTeamSolver) + " found no better plan";
      }
      best.bound = bound ? std::optional<double>(std::max(*bound, best.reward)) : best.bound;
    } catch (const ProblemTooLarge& refused) {
      best.auto_choice += std::string("; ") + kExactTeamSolver + " refused: " + refused.what();
    }
  }
  best.solver = name();
  best.solve_time_s = deadline.elapsed();
  finishTeamResult(problem, options, best);
  return best;
}

}  // namespace osp
