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

GridPlanner::GridPlanner(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable, const GridPathOptions& o)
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
      free_[static_cast<std::size_t>(cy) * coarse_.width + cx] = traversable[static_cast<std::size_t>(fy) * grid.width + fx];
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
  const int r = static_cast<int>(std::ceil(snap_radius_ / res_));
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

void GridPlanner::dijkstra(int source, const std::vector<int>& targets, std::vector<double>& dist, std::vector<int>* parent) const {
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

std::vector<double> GridPlanner::distanceMatrix(const std::vector<Point2>& points) const {
  const std::size_t n = points.size();
  std::vector<int> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = cellOf(points[i]);
  // The search measures planning-cell centre to centre; the robot drives from its point to the
  // centre of its (snapped) cell, along the grid path, then from the far centre to the far
  // point. That length is achievable and, by the triangle inequality, never shorter than the
  // straight line (octile >= Euclidean between centres); within one unsnapped cell the straight
  // line itself is drivable.
  std::vector<double> offset(n, 0.0);
  std::vector<char> snapped(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (cells[i] < 0) continue;
    Point2 c;
    coarse_.cellCenter(cells[i] % coarse_.width, cells[i] / coarse_.width, c.x, c.y);
    offset[i] = std::hypot(points[i].x - c.x, points[i].y - c.y);
    Cell own;
    snapped[i] = !coarse_.worldToCell(points[i].x, points[i].y, own) || own.y * coarse_.width + own.x != cells[i];
  }
  auto leg = [&](std::size_t i, std::size_t j, double grid) {
    if (!std::isfinite(grid)) return grid;
    const double straight = std::hypot(points[i].x - points[j].x, points[i].y - points[j].y);
    if (cells[i] == cells[j] && !snapped[i] && !snapped[j]) return straight;
    return std::max(straight, grid + offset[i] + offset[j]);
  };
  std::vector<double> m(n * n, kInf);
  for (std::size_t i = 0; i < n; ++i)
    if (cells[i] >= 0) m[i * n + i] = 0.0;
  // The grid graph is undirected: source i only needs targets j > i.
  auto work = [&](unsigned tid) {
    std::vector<double> dist;
    for (std::size_t i = tid; i < n; i += threads_) {
      if (cells[i] < 0) continue;
      std::vector<int> targets;
      for (std::size_t j = i + 1; j < n; ++j)
        if (cells[j] >= 0) targets.push_back(cells[j]);
      if (targets.empty()) continue;
      dijkstra(cells[i], targets, dist, nullptr);
      for (std::size_t j = i + 1; j < n; ++j)
        if (cells[j] >= 0) m[i * n + j] = m[j * n + i] = leg(i, j, dist[cells[j]]);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads_; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  return m;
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
