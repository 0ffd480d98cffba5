// Reads a team problem (doc/DESIGN.md section 4, "Teams") by file extension: .txt is a TOP file
// (Chao, Golden and Wasil), .yaml/.yml/.json a problem YAML (with `robots`, or a team of one).
#pragma once

#include <string>

#include "object_search_planner/core/team.h"

namespace osp {

TeamProblem readTeamProblemFile(const std::string& path);

/// True for the files that are teams by themselves: .txt (TOP) and a problem YAML with robots.
bool isTeamProblemFile(const std::string& path);

/// The STOP benchmark's team from a one-robot problem: `robots` identical robots at its start,
/// each with ceil(tmax / robots) (Nguyen et al. 2025). Throws InputError for robots < 1.
TeamProblem teamFromOneRobot(const SearchProblem& problem, int robots, double tmax);

}  // namespace osp
