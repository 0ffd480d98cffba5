// Reads a problem by file extension: .sop (SOP benchmark) or .yaml/.yml/.json (problem YAML).
#pragma once

#include <string>

#include "object_search_planner/core/problem.h"

namespace osp {

SearchProblem readProblemFile(const std::string& path);

}  // namespace osp
