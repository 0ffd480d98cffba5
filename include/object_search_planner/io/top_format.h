// Team Orienteering Problem files of Chao, Golden and Wasil (1996), doc/DESIGN.md section 4:
// `n N`, `m M`, `tmax T`, then N lines `x y score`; the first point is every robot's start, the
// last its home, the others objects with one viewpoint each (reward = score; points of score 0
// are left out, they add nothing); Euclidean distances, not rounded; M robots with budget T.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/team.h"

namespace osp {

/// Throws InputError ("source:line: what is wrong") for malformed files, e.g. a point count
/// that disagrees with n, or n whose travel times (8 n^2 bytes) would not fit max_memory_mb.
TeamProblem parseTop(const std::string& text, const std::string& source,
                     std::size_t max_memory_mb = kDefaultMaxMemoryMb);
TeamProblem readTop(const std::string& path, std::size_t max_memory_mb = kDefaultMaxMemoryMb);

/// One row of shared/benchmarks/top/best_known.csv (instance,best,proven,chao1996).
struct TopBestKnown {
  std::optional<double> best;  ///< the optimum when proven
  bool proven = false;
  double chao1996 = 0.0;  ///< the value of the heuristic of the paper that introduced the set
};
std::map<std::string, TopBestKnown> parseTopBestKnownCsv(const std::string& text, const std::string& source);
std::map<std::string, TopBestKnown> readTopBestKnownCsv(const std::string& path);

}  // namespace osp
