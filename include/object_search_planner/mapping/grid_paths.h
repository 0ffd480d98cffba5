// Shortest paths on the traversable grid: 8-connected Dijkstra with octile costs, one search per
// source, each stopped once all its targets are settled, sources spread over the cores.
//
// Scale: searches run on a planning grid that may be coarser than the map. A planning cell is
// traversable when the map cell at its centre is; `planning_resolution` 0 picks the map's own
// resolution while the planning grid has at most `max_planning_cells` cells, and coarsens by an
// integer factor beyond (2000 x 2000 at 0.05 m -> 334 x 334 at 0.30 m by default).
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "object_search_planner/core/geometry.h"
#include "object_search_planner/mapping/occupancy_grid.h"

namespace osp {

struct GridPathOptions {
  double planning_resolution = 0.0;  ///< m; 0 = automatic (see above)
  std::size_t max_planning_cells = 150'000;
  double snap_radius = 0.5;  ///< m: a point in a blocked planning cell snaps to the nearest free one within this
  unsigned threads = 0;      ///< 0 = hardware concurrency
};

/// Grid distances between planning cells measured so far on one GridPlanner, kept across calls
/// (a replan after one observation measures only the robot's new cell). Lower-triangular rows of
/// doubles: 4 N^2 bytes for N cells; above `max_cells` it starts over with the cells asked for.
/// Thread-safe; belongs to one planner (one map).
class CellDistanceCache {
 public:
  explicit CellDistanceCache(std::size_t max_cells = 8000) : max_cells_(max_cells) {}
  std::size_t cells() const {
    std::lock_guard<std::mutex> l(mutex_);
    return cells_.size();
  }

 private:
  friend class GridPlanner;
  mutable std::mutex mutex_;
  std::vector<int> cells_;                 // slot -> planning cell
  std::unordered_map<int, int> slot_;      // planning cell -> slot
  std::vector<std::vector<double>> rows_;  // rows_[s][t], t < s: distance between slots s and t
  std::size_t max_cells_;
};

class GridPlanner {
 public:
  /// `traversable` is the map-resolution mask of traversableMask().
  GridPlanner(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
              const GridPathOptions& options = {});

  double planningResolution() const { return res_; }
  int factor() const { return factor_; }

  /// Planning cell of a map point (snapped to a free cell within snap_radius), or -1.
  int cellOf(const Point2& p) const;

  /// Path lengths (m) between all points, row-major n x n; +inf where unreachable. With a cache,
  /// only cells it has not seen are searched (one Dijkstra each, to every cell it holds).
  std::vector<double> distanceMatrix(const std::vector<Point2>& points, CellDistanceCache* cache = nullptr) const;

  /// distanceMatrix's entries one pair at a time, for assembling a matrix in any order (and
  /// stopping early): holds `cache`'s lock while it lives.
  class PointDistances {
   public:
    /// Path length between points i and j (0 for i == j in the grid), +inf when unreachable or
    /// either is outside the grid.
    double operator()(std::size_t i, std::size_t j) const;

   private:
    friend class GridPlanner;
    const std::vector<Point2>* points_ = nullptr;
    const CellDistanceCache* cache_ = nullptr;
    std::vector<int> cells_, slot_;
    std::vector<double> offset_;
    std::vector<char> snapped_;
    std::unique_lock<std::mutex> lock_;
  };
  /// The path lengths between `points` (kept by reference: they must outlive the result); the
  /// cells `cache` lacks are searched first, without a deadline (measure() them before).
  PointDistances pointDistances(const std::vector<Point2>& points, CellDistanceCache& cache) const;

  /// Searches from the cells of `points` in their order, into `cache`, until `deadline`; returns
  /// how many leading points have every distance among them measured (points outside the grid
  /// count as measured). The first `at_least` points are measured whatever the clock says.
  std::size_t measure(const std::vector<Point2>& points, CellDistanceCache& cache,
                      std::chrono::steady_clock::time_point deadline, std::size_t at_least) const;

  /// Per planning cell: reachable from `from` (all false when `from` has no free cell).
  std::vector<std::uint8_t> reachableFrom(const Point2& from) const;
  bool isReachable(const std::vector<std::uint8_t>& reachable, const Point2& p) const {
    const int c = cellOf(p);
    return c >= 0 && reachable[c];
  }

  /// Cell-centre polyline of a shortest path (map frame), empty when unreachable.
  std::vector<Point2> path(const Point2& from, const Point2& to) const;

 private:
  /// Adds the cells the cache lacks, in order; with a deadline, stops and keeps the longest
  /// complete prefix. Returns how many of `cells` (in order) are in the cache afterwards.
  std::size_t fillCache(const std::vector<int>& cells, CellDistanceCache& cache,
                        std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
                        std::size_t at_least = 0) const;
  void dijkstra(int source, const std::vector<int>& targets, std::vector<double>& dist_out,
                std::vector<int>* parent) const;

  OccupancyGrid coarse_;  // the planning grid (data: 0 traversable, 100 blocked)
  std::vector<std::uint8_t> free_;
  int factor_ = 1;
  double res_ = 0.0;
  double snap_radius_ = 0.5;
  unsigned threads_ = 1;
};

}  // namespace osp
