// Reads a problem by file extension: .sop (SOP benchmark) or .yaml/.yml/.json (problem YAML).
#pragma once

#include <string>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp {

/// Refused before parsing when it would not load within max_memory_mb (readProblemYaml, readSop).
SearchProblem readProblemFile(const std::string& path, std::size_t max_memory_mb = kDefaultMaxMemoryMb);

}  // namespace osp
