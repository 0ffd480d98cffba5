#include "object_search_planner/mapping/grid_paths.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

GridPlanner::GridPlanner(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                         const GridPathOptions& o)
    : snap_radius_(o.snap_radius) {
  validateGrid(grid);
  if (traversable.size() != grid.data.size()) throw InputError("grid_paths: traversable mask does not match the map");
  if (o.planning_resolution > 0) {
    factor_ = std::max(1, static_cast<int>(std::lround(o.planning_resolution / grid.resolution)));
  } else {
    const double cells = static_cast<double>(grid.width) * grid.height;
    factor_ = std::max(1, static_cast<int>(std::ceil(std::sqrt(cells / static_cast<double>(o.max_planning_cells)))));
  }
  res_ = grid.resolution * factor_;
  coarse_.resolution = res_;
  coarse_.origin = grid.origin;
  coarse_.width = (grid.width + factor_ - 1) / factor_;
  coarse_.height = (grid.height + factor_ - 1) / factor_;
  free_.assign(static_cast<std::size_t>(coarse_.width) * coarse_.height, 0);
  for (int cy = 0; cy < coarse_.height; ++cy)
    for (int cx = 0; cx < coarse_.width; ++cx) {
      const int fx = std::min(grid.width - 1, cx * factor_ + factor_ / 2);
      const int fy = std::min(grid.height - 1, cy * factor_ + factor_ / 2);
      free_[static_cast<std::size_t>(cy) * coarse_.width + cx] =
          traversable[static_cast<std::size_t>(fy) * grid.width + fx];
    }
  coarse_.data.assign(free_.size(), 0);
  for (std::size_t i = 0; i < free_.size(); ++i) coarse_.data[i] = free_[i] ? 0 : 100;
  threads_ = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
}

int GridPlanner::cellOf(const Point2& p) const {
  Cell c;
  if (!coarse_.worldToCell(p.x, p.y, c)) return -1;
  const int idx = c.y * coarse_.width + c.x;
  if (free_[idx]) return idx;
  // Snap: the nearest free planning cell within snap_radius (the point was free on the map).
  // Never wider than the grid, whatever snap_radius / resolution says.
  const int r =
      static_cast<int>(std::min<double>(std::ceil(snap_radius_ / res_), std::max(coarse_.width, coarse_.height)));
  int best = -1;
  double best_d = kInf;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int x = c.x + dx, y = c.y + dy;
      if (!coarse_.inBounds(x, y) || !free_[y * coarse_.width + x]) continue;
      const double d = std::hypot(dx, dy) * res_;
      if (d <= snap_radius_ && d < best_d) best_d = d, best = y * coarse_.width + x;
    }
  return best;
}

void GridPlanner::dijkstra(int source, const std::vector<int>& targets, std::vector<double>& dist,
                           std::vector<int>* parent) const {
  const int w = coarse_.width, h = coarse_.height;
  dist.assign(free_.size(), kInf);
  if (parent) parent->assign(free_.size(), -1);
  std::vector<char> is_target(targets.empty() ? 0 : free_.size(), 0);
  std::size_t remaining = 0;
  for (int t : targets)
    if (t >= 0 && !is_target[t]) is_target[t] = 1, ++remaining;
  // Bucket queue of width res (Dinitz / Dial): every step costs at least res, so no cell of the
  // current bucket can improve another one of it and all of them settle in any order; pushes
  // and pops are O(1) (about 3x faster than a binary heap here, measured).
  const double inv_res = 1.0 / res_;
  std::vector<std::vector<int>> buckets(1);
  std::size_t cur = 0;
  auto push = [&](double d, int cell) {
    std::size_t b = static_cast<std::size_t>(d * inv_res);
    if (b < cur) b = cur;
    if (b >= buckets.size()) buckets.resize(b + 1);
    buckets[b].push_back(cell);
  };
  dist[source] = 0.0;
  push(0.0, source);
  const double diag = std::sqrt(2.0) * res_;
  static const int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  std::vector<char> done(free_.size(), 0);
  bool finished = false;
  for (; cur < buckets.size() && !finished; ++cur) {
    for (std::size_t i = 0; i < buckets[cur].size(); ++i) {
      const int u = buckets[cur][i];
      if (done[u]) continue;
      done[u] = 1;
      const double d = dist[u];
      if (!targets.empty() && is_target[u]) {
        is_target[u] = 0;
        if (--remaining == 0) {  // every target settled
          finished = true;
          break;
        }
      }
      const int ux = u % w, uy = u / w;
      for (int k = 0; k < 8; ++k) {
        const int vx = ux + dxs[k], vy = uy + dys[k];
        if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
        const int v = vy * w + vx;
        if (!free_[v] || done[v]) continue;
        // No corner cutting: a diagonal step needs both side cells free.
        if (k >= 4 && (!free_[uy * w + vx] || !free_[vy * w + ux])) continue;
        const double nd = d + (k >= 4 ? diag : res_);
        if (nd < dist[v]) {
          dist[v] = nd;
          if (parent) (*parent)[v] = u;
          push(nd, v);
        }
      }
    }
    std::vector<int>().swap(buckets[cur]);
  }
}

GridPlanner::PointDistances GridPlanner::pointDistances(const std::vector<Point2>& points,
                                                        CellDistanceCache& cache) const {
  const std::size_t n = points.size();
  PointDistances d;
  d.points_ = &points;
  d.cache_ = &cache;
  d.cells_.resize(n);
  for (std::size_t i = 0; i < n; ++i) d.cells_[i] = cellOf(points[i]);
  // The search measures planning-cell centre to centre; the robot drives from its point to the
  // centre of its (snapped) cell, along the grid path, then from the far centre to the far
  // point. That length is achievable and, by the triangle inequality, never shorter than the
  // straight line (octile >= Euclidean between centres); within one unsnapped cell the straight
  // line itself is drivable.
  d.offset_.assign(n, 0.0);
  d.snapped_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (d.cells_[i] < 0) continue;
    Point2 c;
    coarse_.cellCenter(d.cells_[i] % coarse_.width, d.cells_[i] / coarse_.width, c.x, c.y);
    d.offset_[i] = distance(points[i], c);
    Cell own;
    d.snapped_[i] = !coarse_.worldToCell(points[i].x, points[i].y, own) || own.y * coarse_.width + own.x != d.cells_[i];
  }
  fillCache(d.cells_, cache);
  d.lock_ = std::unique_lock<std::mutex>(cache.mutex_);
  d.slot_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (d.cells_[i] >= 0) d.slot_[i] = cache.slot_.at(d.cells_[i]);
  return d;
}

double GridPlanner::PointDistances::operator()(std::size_t i, std::size_t j) const {
  if (slot_[i] < 0 || slot_[j] < 0) return kInf;
  if (i == j) return 0.0;
  const int hi = std::max(slot_[i], slot_[j]), lo = std::min(slot_[i], slot_[j]);
  const double grid = hi == lo ? 0.0 : static_cast<double>(cache_->rows_[hi][lo]);
  if (!std::isfinite(grid)) return grid;
  const double straight = distance((*points_)[i], (*points_)[j]);
  if (cells_[i] == cells_[j] && !snapped_[i] && !snapped_[j]) return straight;
  return std::max(straight, grid + offset_[i] + offset_[j]);
}

std::vector<double> GridPlanner::distanceMatrix(const std::vector<Point2>& points, CellDistanceCache* cache) const {
  const std::size_t n = points.size();
  CellDistanceCache local;
  const PointDistances d = pointDistances(points, cache ? *cache : local);
  std::vector<double> m(n * n, kInf);
  for (std::size_t i = 0; i < n; ++i) {
    m[i * n + i] = d(i, i);
    for (std::size_t j = i + 1; j < n; ++j) m[i * n + j] = m[j * n + i] = d(i, j);
  }
  return m;
}

std::size_t GridPlanner::measure(const std::vector<Point2>& points, CellDistanceCache& cache,
                                 std::chrono::steady_clock::time_point deadline, std::size_t at_least) const {
  std::vector<int> cells(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) cells[i] = cellOf(points[i]);
  return fillCache(cells, cache, deadline, at_least);
}

std::size_t GridPlanner::fillCache(const std::vector<int>& cells, CellDistanceCache& cache,
                                   std::chrono::steady_clock::time_point deadline, std::size_t at_least) const {
  std::lock_guard<std::mutex> l(cache.mutex_);
  std::size_t fresh = 0;
  for (int c : cells) fresh += c >= 0 && !cache.slot_.count(c);
  if (cache.cells_.size() + fresh > cache.max_cells_) {  // start over: only what is asked for now
    cache.cells_.clear();
    cache.slot_.clear();
    cache.rows_.clear();
  }
  const std::size_t first_new = cache.cells_.size();
  // The slot that the first `at_least` points need, measured whatever the clock says.
  std::size_t forced = first_new;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int c = cells[i];
    if (c >= 0 && cache.slot_.emplace(c, static_cast<int>(cache.cells_.size())).second) cache.cells_.push_back(c);
    if (i + 1 == at_least) forced = cache.cells_.size();
  }
  const std::size_t total = cache.cells_.size();
  if (total > first_new) {
    cache.rows_.resize(total);
    std::vector<char> done(total, 1);
    for (std::size_t s = first_new; s < total; ++s) done[s] = 0;
    // Slot s needs the distances to slots 0..s-1 only (the grid graph is undirected).
    auto work = [&](unsigned tid) {
      std::vector<double> dist;
      for (std::size_t s = first_new + tid; s < total; s += threads_) {
        if (s >= forced && std::chrono::steady_clock::now() > deadline) return;
        std::vector<double>& row = cache.rows_[s];
        row.assign(s, kInf);
        if (s > 0) {
          dijkstra(cache.cells_[s],
                   std::vector<int>(cache.cells_.begin(), cache.cells_.begin() + static_cast<std::ptrdiff_t>(s)), dist,
                   nullptr);
          for (std::size_t t = 0; t < s; ++t) row[t] = dist[cache.cells_[t]];
        }
        done[s] = 1;
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads_; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& t : pool) t.join();
    // Keep the longest complete prefix of slots.
    std::size_t keep = first_new;
    while (keep < total && done[keep]) ++keep;
    for (std::size_t s = keep; s < total; ++s) cache.slot_.erase(cache.cells_[s]);
    cache.cells_.resize(keep);
    cache.rows_.resize(keep);
  }
  std::size_t covered = 0;
  while (covered < cells.size() && (cells[covered] < 0 || cache.slot_.count(cells[covered]))) ++covered;
  return covered;
}

std::vector<std::uint8_t> GridPlanner::reachableFrom(const Point2& from) const {
  std::vector<std::uint8_t> out(free_.size(), 0);
  const int a = cellOf(from);
  if (a < 0) return out;
  std::vector<double> dist;
  dijkstra(a, {}, dist, nullptr);
  for (std::size_t i = 0; i < dist.size(); ++i) out[i] = std::isfinite(dist[i]);
  return out;
}

std::vector<Point2> GridPlanner::path(const Point2& from, const Point2& to) const {
  const int a = cellOf(from), b = cellOf(to);
  if (a < 0 || b < 0) return {};
  if (a == b) return {from, to};
  std::vector<double> dist;
  std::vector<int> parent;
  dijkstra(a, {b}, dist, &parent);
  if (!std::isfinite(dist[b])) return {};
  std::vector<Point2> out;
  for (int c = b; c >= 0; c = c == a ? -1 : parent[c]) {
    Point2 p;
    coarse_.cellCenter(c % coarse_.width, c / coarse_.width, p.x, p.y);
    out.push_back(p);
  }
  std::reverse(out.begin(), out.end());
  out.front() = from;
  out.back() = to;
  return out;
}

}  // namespace osp
