// object_search_solve: solves a problem file and prints the plan JSON (doc/DESIGN.md section 4).
// Exit codes: 0 solved (including an infeasible min-reward query), 2 bad input, 1 internal error.
#include "cli_main.h"

#include <cmath>
#include <fstream>
#include <iostream>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/io/plan_json.h"
#include "object_search_planner/io/problem_file.h"
#include "object_search_planner/io/team_file.h"

int main(int argc, char** argv) {
  CLI::App app{"Plans the viewpoint order that identifies the most objects within a time budget."};
  std::string path, out_path, solver_name = "auto", format = "json";
  std::string budget_text, min_reward_text, time_limit_text = "60", max_looks_text;
  osp::SolveOptions opts;
  app.add_option("problem", path, "problem file (.yaml, .yml, .json or .sop; a team: .txt (TOP) or a YAML with robots)")
      ->required()
      ->check(osp::inputFile());
  int robots = 0;
  app.add_option("--robots", robots,
                 "a team of this many identical robots from a one-robot file, each with ceil(budget / robots)")
      ->check(osp::integerIn(1, 1000));
  app.add_option("--budget", budget_text, "mission-time budget in s (overrides the file's budget)");
  app.add_option("--min-reward", min_reward_text, "fastest plan with at least this reward (the CMDP query)");
  std::string solvers;
  for (const auto& n : osp::solverNames()) solvers += (solvers.empty() ? "" : "|") + n;
  app.add_option("--solver", solver_name, "solver: " + solvers)->capture_default_str();
  app.add_option("--strategy", opts.strategy, "Alg. 1 strategy for dmdp-milp (ascending|descending|bisect|direct)");
  app.add_option("--time-limit", time_limit_text, "wall-clock limit in s")->capture_default_str();
  app.add_option("--seed", opts.seed, "seed of randomised solvers")
      ->check(osp::integerIn(0, 4294967295LL))
      ->capture_default_str();
  app.add_option("--max-states", opts.max_states,
                 "size cap: DP labels (default: none but the memory limit), DMDP states (default 200k) or adaptive "
                 "value pieces (default 20M); 0: default")
      ->check(osp::integerIn(0, 1000000000000LL));
  opts.max_memory_mb = osp::kDefaultCliMaxMemoryMb;
  app.add_option(
         "--max-memory-mb", opts.max_memory_mb,
         "memory limit in MiB of what the solver stores (dp: labels; past it dp answers its best plan, not proven)")
      ->check(osp::integerIn(1, 1LL << 30))
      ->capture_default_str();
  app.add_option("--max-looks", max_looks_text,
                 "adaptive solvers: observations of one object at most (default: no cap)");
  app.add_option("--format", format, "output: json or table")
      ->check(CLI::IsMember({"json", "table"}))
      ->capture_default_str();
  app.add_option("--out", out_path, "write the output here instead of stdout");
  app.add_flag("--verbose", opts.verbose, "solver log on stderr");
  std::string time_constraint = "every-branch";
  app.add_option("--time-constraint", time_constraint,
                 "adaptive-milp: every outcome branch home within the budget (every-branch), or only the expected "
                 "mission time within it (expected: the paper's CMDP, some branches may overrun)")
      ->check(CLI::IsMember({"every-branch", "expected"}))
      ->each([&](const std::string& v) { opts.expected_time_constraint = v == "expected"; })
      ->capture_default_str();

  // Numbers are parsed here, not by CLI11, so that 'nan', 'inf' and garbage get one clear message.
  auto number = [](const std::string& text, const char* flag) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      throw osp::InputError(std::string(flag) + ": expected a number, got '" + text + "'");
    }
    if (used != text.size() || !std::isfinite(v))
      throw osp::InputError(std::string(flag) + ": expected a finite number, got '" + text + "'");
    return v;
  };

  // A team (doc/DESIGN.md section 3a): a TOP file, a problem YAML with robots, or --robots M.
  auto solveTeam = [&]() -> int {
    osp::TeamProblem team;
    if (osp::isTeamProblemFile(path, opts.max_memory_mb)) {
      if (app.count("--robots")) throw osp::InputError("--robots: " + path + " has its robots already");
      if (!budget_text.empty())
        throw osp::InputError("--budget: a team's budgets are per robot (robots[].budget, a TOP file's tmax)");
      team = osp::readTeamProblemFile(path, opts.max_memory_mb);
    } else {
      const osp::SearchProblem one = osp::readProblemFile(path, opts.max_memory_mb);
      double tmax = 0.0;
      if (!budget_text.empty()) {
        tmax = number(budget_text, "--budget");
        if (tmax < 0) throw osp::InputError("--budget: must be >= 0");
      } else if (one.budget) {
        tmax = *one.budget;
      } else {
        throw osp::InputError("budget: missing (give 'budget' in " + path + " or --budget)");
      }
      team = osp::teamFromOneRobot(one, robots, tmax);
    }
    for (const char* flag : {"--strategy", "--max-looks", "--max-states"})
      if (app.count(flag)) throw osp::InputError(std::string(flag) + ": not for teams");
    if (opts.expected_time_constraint) throw osp::InputError("--time-constraint: not for teams");
    osp::TeamSolveOptions to;
    to.base = opts;
    if (!min_reward_text.empty()) {
      to.base.min_reward = number(min_reward_text, "--min-reward");
      if (to.base.min_reward < 0) throw osp::InputError("--min-reward: must be >= 0");
    }
    to.base.time_limit_s = number(time_limit_text, "--time-limit");
    if (!(to.base.time_limit_s > 0)) throw osp::InputError("--time-limit: must be > 0");
    auto solver = osp::makeTeamSolver(solver_name);
    const osp::TeamSolveResult result = solver->solve(team, to);
    std::ofstream file;
    if (!out_path.empty()) {
      file.open(out_path);
      if (!file) throw osp::InputError(out_path + ": cannot open for writing");
    }
    std::ostream& out = out_path.empty() ? std::cout : file;
    if (format == "table")
      out << osp::teamPlanToTable(team, result);
    else
      out << osp::teamPlanToJson(team, result).dump(2) << "\n";
    if (!result.message.empty() && format == "json") std::cerr << "object_search_solve: " << result.message << "\n";
    return 0;
  };

  return osp::runCli("object_search_solve", app, argc, argv, [&]() -> int {
    if (app.count("--robots") || osp::isTeamProblemFile(path, opts.max_memory_mb)) return solveTeam();
    osp::SearchProblem problem = osp::readProblemFile(path, opts.max_memory_mb);
    if (!budget_text.empty()) {
      opts.budget = number(budget_text, "--budget");
      if (opts.budget < 0) throw osp::InputError("--budget: must be >= 0");
    } else if (problem.budget) {
      opts.budget = *problem.budget;
    } else {
      throw osp::InputError("budget: missing (give 'budget' in " + path + " or --budget)");
    }
    if (!min_reward_text.empty()) {
      opts.min_reward = number(min_reward_text, "--min-reward");
      if (opts.min_reward < 0) throw osp::InputError("--min-reward: must be >= 0");
    }
    opts.time_limit_s = number(time_limit_text, "--time-limit");
    if (!(opts.time_limit_s > 0)) throw osp::InputError("--time-limit: must be > 0");
    if (app.count("--max-looks")) {
      if (solver_name != "adaptive" && solver_name != "adaptive-milp")
        throw osp::InputError("--max-looks: only for the adaptive solvers (adaptive, adaptive-milp), not '" +
                              solver_name + "'");
      const bool digits = max_looks_text.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || max_looks_text.empty() || max_looks_text.size() > 9 || std::stoi(max_looks_text) < 1)
        throw osp::InputError("--max-looks: expected an integer in [1, 999999999], got '" + max_looks_text + "'");
      opts.max_looks = std::stoi(max_looks_text);
    }

    if (opts.expected_time_constraint && solver_name != "adaptive-milp")
      throw osp::InputError("--time-constraint: 'expected' is for --solver adaptive-milp only");
    auto solver = osp::makeSolver(solver_name);
    // Only Alg. 1 has strategies; any other solver would ignore the flag silently.
    if (!opts.strategy.empty() && solver_name != "dmdp-milp")
      throw osp::InputError("--strategy: only --solver dmdp-milp has strategies (not " + solver_name + ")");
    const osp::SolveResult result = solver->solve(problem, opts);

    std::ofstream file;
    if (!out_path.empty()) {
      file.open(out_path);
      if (!file) throw osp::InputError(out_path + ": cannot open for writing");
    }
    std::ostream& out = out_path.empty() ? std::cout : file;
    if (format == "table")
      out << osp::planToTable(problem, opts, result);
    else
      out << osp::planToJson(problem, opts, result).dump(2) << "\n";
    if (!result.message.empty() && format == "json") std::cerr << "object_search_solve: " << result.message << "\n";
    return 0;
  });
}
