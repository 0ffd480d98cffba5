// object_search_evaluate: runs a policy for stochastic identification on a problem file many times
// (Monte Carlo, drawn outcomes) and prints the statistics as JSON; for a policy tree (adaptive)
// also its exact expectation. Exit codes: 0 done, 2 bad input, 1 internal error.
#include "cli_main.h"

#include <cfloat>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/stochastic/online_policies.h"
#include "object_search_planner/core/stochastic/simulate.h"
#include "object_search_planner/core/stochastic/team_simulate.h"
#include "object_search_planner/io/problem_file.h"
#include "object_search_planner/io/team_file.h"

int main(int argc, char** argv) {
  CLI::App app{"Monte-Carlo evaluation of a search policy when identification succeeds with probability p."};
  std::string path, policy_name, solver_name;
  double budget = -1.0, time_limit = 0.0;
  int runs = 1000, max_looks = osp::kUnlimitedLooks;
  std::uint64_t seed = 1;
  std::string policies;
  for (const auto& n : osp::onlinePolicyNames()) policies += (policies.empty() ? "" : "|") + n;
  app.add_option("problem", path, "problem file (.yaml, .yml, .json or .sop)")->required()->check(osp::inputFile());
  app.add_option("--policy", policy_name, "policy: " + policies)->required();
  app.add_option("--solver", solver_name,
                 "adaptive: the solver whose policy tree is run (default adaptive; a deterministic solver's plan "
                 "runs as a tree that ignores outcomes); others: the solver of every (re)plan (default auto)");
  app.add_option("--runs", runs, "Monte-Carlo missions")->check(osp::integerIn(1, 1000000000))->capture_default_str();
  app.add_option("--seed", seed, "seed of the outcome draws")
      ->check(osp::integerIn(0, 9223372036854775807LL))
      ->capture_default_str();
  app.add_option("--budget", budget, "mission-time budget in s (overrides the file's budget)")
      ->check(osp::finiteIn(0, DBL_MAX));
  app.add_option("--time-limit", time_limit,
                 "wall-clock limit in s: of the adaptive solve (default 60) or of each plan (default 1)")
      ->check(osp::finiteIn(0, 1e9, true));
  app.add_option("--max-looks", max_looks, "observations of one object at most (default: unlimited)")
      ->check(osp::integerIn(1, 1000000));
  std::size_t max_memory_mb = osp::kDefaultCliMaxMemoryMb;
  app.add_option("--max-memory-mb", max_memory_mb, "memory limit in MiB of each solve (SolveOptions::max_memory_mb)")
      ->check(osp::integerIn(1, 1LL << 30))
      ->capture_default_str();
  int robots = 0;
  app.add_option("--robots", robots,
                 "a team of this many identical robots from a one-robot file, each with ceil(budget / robots)")
      ->check(osp::integerIn(1, 1000));

  // A team (a TOP file, a YAML with robots, or --robots): replan or open-loop, team_simulate.h.
  auto evaluateTeam = [&]() -> int {
    if (policy_name != "replan" && policy_name != "open-loop")
      throw osp::InputError("--policy: a team takes replan or open-loop, not '" + policy_name + "'");
    if (app.count("--max-looks")) throw osp::InputError("--max-looks: not for teams");
    osp::TeamProblem team;
    if (osp::isTeamProblemFile(path, max_memory_mb)) {
      if (app.count("--robots")) throw osp::InputError("--robots: " + path + " has its robots already");
      if (app.count("--budget"))
        throw osp::InputError("--budget: a team's budgets are per robot (robots[].budget, a TOP file's tmax)");
      team = osp::readTeamProblemFile(path, max_memory_mb);
    } else {
      const osp::SearchProblem one = osp::readProblemFile(path, max_memory_mb);
      if (budget < 0) {
        if (!one.budget) throw osp::InputError("budget: missing (give 'budget' in " + path + " or --budget)");
        budget = *one.budget;
      }
      team = osp::teamFromOneRobot(one, robots, budget);
    }
    osp::TeamSimulationOptions to;
    to.replan = policy_name == "replan";
    to.runs = runs;
    to.seed = seed;
    to.solver = solver_name.empty() ? "auto" : solver_name;
    to.solve.base.time_limit_s = time_limit > 0 ? time_limit : 1.0;
    to.solve.base.seed = static_cast<unsigned>(seed);
    to.solve.base.max_memory_mb = max_memory_mb;
    const osp::TeamSimulationResult r = osp::simulateTeam(team, to);
    nlohmann::json j;
    j["name"] = team.name;
    j["policy"] = policy_name;
    j["solver"] = to.solver;
    j["robots"] = team.numRobots();
    j["runs"] = runs;
    j["seed"] = seed;
    j["mean_reward"] = r.mean_reward;
    j["std_error"] = r.std_error;
    j["mean_mission_time"] = r.mean_mission_time;
    j["mean_makespan"] = r.mean_makespan;
    j["max_makespan"] = r.max_makespan;
    j["budget_violations"] = r.budget_violations;
    j["identified_fraction"] = r.identified_fraction;
    j["mean_looks"] = r.mean_looks;
    j["replans"] = r.replans;
    std::cout << j.dump(2) << "\n";
    return 0;
  };

  return osp::runCli("object_search_evaluate", app, argc, argv, [&]() -> int {
    bool known = false;
    for (const auto& n : osp::onlinePolicyNames()) known = known || n == policy_name;
    if (!known) throw osp::InputError("--policy: unknown policy '" + policy_name + "' (known: " + policies + ")");
    if (app.count("--robots") || osp::isTeamProblemFile(path, max_memory_mb)) return evaluateTeam();
    const bool adaptive = policy_name == "adaptive";
    if (solver_name.empty()) solver_name = adaptive ? "adaptive" : "auto";
    if (!(time_limit > 0)) time_limit = adaptive ? 60.0 : 1.0;
    osp::SearchProblem problem = osp::readProblemFile(path, max_memory_mb);
    if (budget < 0) {
      if (!problem.budget) throw osp::InputError("budget: missing (give 'budget' in " + path + " or --budget)");
      budget = *problem.budget;
    }

    nlohmann::json j;
    j["name"] = problem.name;
    j["policy"] = policy_name;
    j["solver"] = solver_name;
    j["budget"] = budget;
    j["max_looks"] = max_looks == osp::kUnlimitedLooks ? nlohmann::json(nullptr) : nlohmann::json(max_looks);
    j["runs"] = runs;
    j["seed"] = seed;

    osp::OnlinePolicyOptions po;
    po.budget = budget;
    po.max_looks = max_looks;
    po.solver = solver_name;
    po.time_limit_s = time_limit;
    po.max_memory_mb = max_memory_mb;
    std::shared_ptr<const osp::Policy> tree;
    if (adaptive) {
      osp::SolveOptions so;
      so.budget = budget;
      so.max_looks = max_looks;
      so.time_limit_s = time_limit;
      so.max_memory_mb = max_memory_mb;
      const osp::SolveResult res = osp::makeSolver(solver_name)->solve(problem, so);
      tree = res.policy ? res.policy : std::make_shared<const osp::Policy>(osp::policyFromPlan(problem, res.plan));
      const osp::PolicyEvaluation ev = osp::evaluatePolicy(problem, *tree, budget, max_looks);
      if (!ev.valid) throw osp::SolverError(solver_name + " returned an invalid policy: " + ev.error);
      j["tree"] = res.policy ? "the solver's policy" : "the solver's plan, whatever the outcomes";
      j["solve_status"] = osp::toString(res.status);
      j["solve_time_s"] = res.solve_time_s;
      j["exact"] = {{"expected_reward", ev.expected_reward},
                    {"expected_mission_time", ev.expected_mission_time},
                    {"worst_mission_time", ev.worst_mission_time},
                    {"expected_looks", ev.expected_looks},
                    {"policy_nodes", tree->nodes.size()}};
    }
    auto policy = osp::makeOnlinePolicy(policy_name, problem, po, tree.get());
    osp::SimulationOptions sim;
    sim.budget = budget;
    sim.max_looks = max_looks;
    sim.runs = runs;
    sim.seed = seed;
    sim.keep_run_rewards = false;  // constant memory whatever --runs
    const osp::SimulationResult r = osp::simulate(problem, *policy, sim);
    j["mean_reward"] = r.mean_reward;
    j["std_error"] = r.std_error;
    j["mean_mission_time"] = r.mean_mission_time;
    j["max_mission_time"] = r.max_mission_time;
    j["budget_violations"] = r.budget_violations;
    j["identified_fraction"] = r.identified_fraction;
    j["mean_looks"] = r.mean_looks;
    j["decisions"] = r.decisions;
    j["decision_time_s"] = {{"mean", r.mean_decision_time_s}, {"max", r.max_decision_time_s}};
    std::cout << j.dump(2) << "\n";
    return 0;
  });
}
