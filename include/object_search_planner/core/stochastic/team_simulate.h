// Monte-Carlo missions of a team under stochastic identification (doc/DESIGN.md section 6,
// "Teams"): every look from viewpoint v identifies its object with probability p_v. Open loop:
// each robot flies its tour of the first plan, whatever the outcomes. Replan: a miss by one robot
// replans every robot from where it is, each with its budget left (restartedTeam).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "object_search_planner/core/solvers/team_solver.h"

namespace osp {

/// Where each robot is when the team replans: `node` (0 = it has not left its start) and the
/// mission time it has used.
struct RobotState {
  int node = 0;
  double clock = 0.0;
};

/// The team problem from the robots' states: robot k starts at its node (its row of its profile;
/// its own start row while it is at node 0) with budget max(0, budget - clock), same home; only
/// the objects not in `done` remain, each with the viewpoints not in `used` (objects without any
/// left are dropped). `node_of` maps the new problem's nodes to the original's (0 -> 0).
struct RestartedTeam {
  TeamProblem problem;
  std::vector<int> node_of;
};
RestartedTeam restartedTeam(const TeamProblem& problem, const std::vector<RobotState>& robots,
                            const std::vector<char>& done_object, const std::vector<char>& used_node);

struct TeamSimulationOptions {
  bool replan = true;  ///< false: open loop
  int runs = 1000;
  std::uint64_t seed = 1;
  std::string solver = "auto";
  TeamSolveOptions solve;  ///< of the first plan and every replan
};

struct TeamSimulationResult {
  int runs = 0;
  double mean_reward = 0.0;
  double std_error = 0.0;
  double mean_mission_time = 0.0;  ///< summed over robots
  double mean_makespan = 0.0;
  double max_makespan = 0.0;
  int budget_violations = 0;  ///< runs in which a robot came home after its budget
  double identified_fraction = 0.0;
  double mean_looks = 0.0;
  std::size_t replans = 0;  ///< over all runs
};

/// Run r draws one uniform number per node from a std::mt19937_64 seeded with `seed` (r runs
/// in sequence: common random numbers for both policies). Events in time order: the earliest
/// look to finish is the next; on a miss (replan) the robot that missed starts from its node, each
/// other robot from the viewpoint its leg in progress leads to (that look is kept and its object
/// left out of the replan), and a robot that never left starts from its start at the miss's time.
/// Throws SolverError when a plan breaks the model.
TeamSimulationResult simulateTeam(const TeamProblem& problem, const TeamSimulationOptions& options);

}  // namespace osp
