// One interface and one result type for the team solvers (doc/DESIGN.md section 3a). A team of
// one robot is solved by the one-robot solver of the same name, so its results are today's.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/team.h"

namespace osp {

struct TeamSolveResult {
  SolveStatus status = SolveStatus::Infeasible;
  TeamPlan plan;
  double reward = 0.0;
  double mission_time = 0.0;               ///< sum over robots
  double makespan = 0.0;                   ///< latest return
  std::vector<double> robot_reward;        ///< per robot
  std::vector<double> robot_mission_time;  ///< per robot
  std::optional<double> bound;             ///< proven upper bound on the total reward, when known
  std::string solver;
  double solve_time_s = 0.0;
  std::string message;      ///< e.g. why the result is not proven optimal
  std::string auto_choice;  ///< set by auto: what it chose and why
  std::map<std::string, double> stats;
};

/// SolveOptions as for one robot, except that `budget` is ignored (each robot has its own),
/// and `initial_team_plan`, when set, is a known plan within every budget.
struct TeamSolveOptions {
  SolveOptions base;
  std::optional<TeamPlan> initial_team_plan;
  /// The team heuristic: stop after this many perturbation rounds (0: at the time limit only),
  /// so that tests and benchmarks do not depend on the clock.
  std::size_t max_iterations = 0;
};

class TeamSolver {
 public:
  virtual ~TeamSolver() = default;
  virtual std::string name() const = 0;
  /// Throws InputError for bad options, ProblemTooLarge when the method cannot handle the size.
  virtual TeamSolveResult solve(const TeamProblem& problem, const TeamSolveOptions& options) = 0;
};

/// Solvers that take teams of any size, in the order the CLI lists them.
std::vector<std::string> teamSolverNames();
/// Throws InputError("solver: 'x' plans for one robot only; for teams use ...") for the others.
std::unique_ptr<TeamSolver> makeTeamSolver(const std::string& name);

/// Fills reward, times and per-robot values from evaluateTeamPlan and checks the plan (no object
/// twice, every robot within its budget, min_reward); throws SolverError otherwise (a bug).
void finishTeamResult(const TeamProblem& problem, const TeamSolveOptions& options, TeamSolveResult& result);

/// A one-robot result as the team of one's result (robot 0's tour = its plan).
TeamSolveResult teamResultOfOne(const SolveResult& result);

}  // namespace osp
