// Plan JSON of doc/DESIGN.md section 4 (the CLI's output and the node's plan dumps).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/solvers/team_solver.h"

namespace osp {

nlohmann::json planToJson(const SearchProblem& problem, const SolveOptions& options, const SolveResult& result);

/// Human-readable table of the plan (the demo's output).
std::string planToTable(const SearchProblem& problem, const SolveOptions& options, const SolveResult& result);

/// Team plan JSON (doc/DESIGN.md section 4): totals, then one entry per robot with its plan.
nlohmann::json teamPlanToJson(const TeamProblem& problem, const TeamSolveResult& result);
/// One block per robot, then the totals.
std::string teamPlanToTable(const TeamProblem& problem, const TeamSolveResult& result);

}  // namespace osp
