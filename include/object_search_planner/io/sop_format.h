// Set Orienteering Problem files (Archetti, Carrabs, Cerulli 2018; GTSPLIB-based), DESIGN.md 4:
// set 0 holds the start node; every other set is an object (id = set id, reward = set profit)
// whose nodes are its viewpoints in listed order; TMAX is the budget; observation times are 0.
#pragma once

#include <string>

#include "object_search_planner/core/problem.h"

namespace osp {

/// Throws InputError ("source:line: what is wrong") for malformed files.
SearchProblem parseSop(const std::string& text, const std::string& source);
SearchProblem readSop(const std::string& path);

}  // namespace osp
