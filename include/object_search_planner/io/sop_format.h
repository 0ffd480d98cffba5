// Set Orienteering Problem files (Archetti, Carrabs, Cerulli 2018; GTSPLIB-based), doc/DESIGN.md 4:
// set 0 holds the start node; every other set is an object (id = set id, reward = set profit)
// whose nodes are its viewpoints in listed order; TMAX is the budget; observation times are 0.
#pragma once

#include <map>
#include <string>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp {

/// Throws InputError ("source:line: what is wrong") for malformed files, and before the
/// travel-time matrix is allocated when it would not fit max_memory_mb (8 bytes per entry).
SearchProblem parseSop(const std::string& text, const std::string& source,
                       std::size_t max_memory_mb = kDefaultMaxMemoryMb);
SearchProblem readSop(const std::string& path, std::size_t max_memory_mb = kDefaultMaxMemoryMb);

/// One row of the benchmark's best_known.csv (file,best_known,bc_upper_bound,bc_time_s,proven_optimal).
struct BestKnown {
  double reward = 0.0;  ///< best known reward
  bool proven = false;  ///< proven optimal by the branch-and-cut of the benchmark's authors
};
/// Reads best_known.csv, keyed by file name; throws InputError ("path:line: ...") when it cannot
/// be read or a row is malformed.
std::map<std::string, BestKnown> parseBestKnownCsv(const std::string& text, const std::string& source);
std::map<std::string, BestKnown> readBestKnownCsv(const std::string& path);

}  // namespace osp
