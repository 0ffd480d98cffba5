// Reads a team problem (doc/DESIGN.md section 4, "Teams") by file extension: .txt is a TOP file
// (Chao, Golden and Wasil), .yaml/.yml/.json a problem YAML (with `robots`, or a team of one).
#pragma once

#include <string>

#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/team.h"

namespace osp {

/// Files that would not load within max_memory_mb are refused before parsing, naming it.
TeamProblem readTeamProblemFile(const std::string& path, std::size_t max_memory_mb = kDefaultMaxMemoryMb);

/// True for the files that are teams by themselves: .txt (TOP) and a problem YAML with robots.
/// (false for a YAML too large to look into within max_memory_mb: the reader then refuses it).
bool isTeamProblemFile(const std::string& path, std::size_t max_memory_mb = kDefaultMaxMemoryMb);

/// The STOP benchmark's team from a one-robot problem: `robots` identical robots at its start,
/// each with ceil(tmax / robots) (Nguyen et al. 2025). Throws InputError for robots < 1.
TeamProblem teamFromOneRobot(const SearchProblem& problem, int robots, double tmax);

}  // namespace osp
