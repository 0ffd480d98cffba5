#include "object_search_planner/mapping/viewpoint_generator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

namespace {
// |a - b| wrapped to [0, pi] for angles already in [-pi, pi] (a few ns; std::remainder is ~10x
// slower, and a 4000-viewpoint matrix computes 32M of these).
double wrappedDiff(double a, double b) {
  double d = a - b;
  if (d > M_PI) d -= 2 * M_PI;
  else if (d < -M_PI) d += 2 * M_PI;
  return std::abs(d);
}
double normalized(double a) { return a >= -M_PI && a <= M_PI ? a : std::remainder(a, 2 * M_PI); }
}  // namespace

double turnAngle(const Point2& from, double from_yaw, const Point2& to, std::optional<double> to_yaw) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  from_yaw = normalized(from_yaw);
  if (dx * dx + dy * dy < 1e-18) return to_yaw ? wrappedDiff(from_yaw, normalized(*to_yaw)) : 0.0;
  const double heading = std::atan2(dy, dx);
  return wrappedDiff(from_yaw, heading) + (to_yaw ? wrappedDiff(heading, normalized(*to_yaw)) : 0.0);
}

std::shared_ptr<const IdentificationModel> identificationModel(const ViewpointParams& p) {
  if (p.identification) return p.identification;
  return std::make_shared<RangeElevationModel>(
      RangeElevationModel::Params{p.p_max, p.optimal_range, p.range_sigma, p.use_detection_score});
}

std::vector<PoseSample> sampleViewPoses(double cx, double cy, const ViewpointParams& P) {
  std::vector<PoseSample> out;
  for (double r = std::max(P.min_range, 1e-3); r <= P.max_range + 1e-9; r += P.range_step)
    for (double a = 0; a < 360.0 - 1e-9; a += P.angle_step_deg) {
      const double th = a * M_PI / 180.0;
      out.push_back({cx + r * std::cos(th), cy + r * std::sin(th), th, r});
    }
  return out;
}

bool isVisible(const OctomapWorld& world, const ViewGeometry& view, const ViewpointParams& P) {
  const double max_elev = P.max_elevation_deg * M_PI / 180.0;
  return view.elevation <= max_elev && world.lineOfSight(view.eye, view.target, P.object_radius, P.ignore_unknown);
}

void validateBuildOptions(const ProblemBuildOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0)) throw InputError(std::string(name) + ": must be a finite number > 0");
  };
  const ViewpointParams& v = o.viewpoints;
  positive(o.speed, "speed");
  positive(o.angular_speed, "angular_speed");
  positive(o.obstacle_height, "obstacle_height");
  positive(o.octomap_resolution, "octomap_resolution");
  positive(v.max_range, "max_range");
  positive(v.range_step, "range_step");
  positive(v.angle_step_deg, "angle_step");
  positive(v.range_sigma, "range_sigma");
  if (!std::isfinite(v.min_range) || v.min_range < 0 || v.min_range > v.max_range)
    throw InputError("min_range: must be in [0, max_range]");
  if (!std::isfinite(v.sensor_height)) throw InputError("sensor_height: must be finite");
  if (!std::isfinite(v.object_radius) || v.object_radius < 0) throw InputError("object_radius: must be >= 0");
  if (!(v.p_max > 0 && v.p_max <= 1)) throw InputError("p_max: must be in (0, 1]");
  if (!(v.min_p_success >= 0 && v.min_p_success <= 1)) throw InputError("min_p_success: must be in [0, 1]");
  if (!std::isfinite(v.observe_time) || v.observe_time < 0) throw InputError("observe_time: must be >= 0");
  if (v.max_viewpoints_per_object < 1) throw InputError("max_viewpoints_per_object: must be >= 1");
  if (v.max_viewpoints_total < 1) throw InputError("max_viewpoints_total: must be >= 1");
  if (!std::isfinite(v.min_separation_deg) || v.min_separation_deg < 0) throw InputError("min_separation: must be >= 0");
  if (!std::isfinite(v.max_elevation_deg) || v.max_elevation_deg <= 0 || v.max_elevation_deg > 90)
    throw InputError("max_elevation: must be in (0, 90]");
}

ProblemBuilder::ProblemBuilder(const OccupancyGrid& grid, std::shared_ptr<const OctomapWorld> world,
                               const ProblemBuildOptions& options)
    : shared_(std::make_shared<Shared>()),
      world_(std::move(world)),
      identification_(identificationModel(options.viewpoints)),
      poses_(std::make_shared<PoseCache>()),
      options_(options) {
  validateBuildOptions(options_);
  if (!world_) throw InputError("problem builder: no OcTree");
  auto t0 = Clock::now();
  shared_->grid = grid;
  shared_->traversable = traversableMask(grid, options_.traversability);
  shared_->inflation_s = seconds(t0);
  t0 = Clock::now();
  shared_->planner = std::make_unique<GridPlanner>(shared_->grid, shared_->traversable, options_.paths);
  shared_->planning_grid_s = seconds(t0);
}

ProblemBuilder ProblemBuilder::withWorld(std::shared_ptr<const OctomapWorld> world) const {
  ProblemBuilder b(*this);
  if (!world) throw InputError("problem builder: no OcTree");
  b.world_ = std::move(world);
  b.poses_ = std::make_shared<PoseCache>();
  return b;
}

// Every pose of a candidate that is free, in line of sight and likely enough, best first;
// independent of the start (reachability is checked per build).
std::shared_ptr<const ProblemBuilder::Poses> ProblemBuilder::posesOf(const Candidate& c, bool& cached) const {
  char key[160];
  std::snprintf(key, sizeof key, "%a %a %a %a ", c.x, c.y, c.z, c.score);
  const std::string k = key + c.label;
  {
    std::lock_guard<std::mutex> l(poses_->mutex);
    const auto it = poses_->by_candidate.find(k);
    cached = it != poses_->by_candidate.end();
    if (cached) return it->second;
  }
  auto out = std::make_shared<Poses>();
  const OccupancyGrid& grid = shared_->grid;
  const ViewpointParams& P = options_.viewpoints;
  Cell cell;
  if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) {
    out->skip = "non-finite position";
  } else if (!grid.worldToCell(c.x, c.y, cell)) {
    out->skip = "outside the map";
  } else if (P.skip_candidates_in_obstacles && grid.at(cell.x, cell.y) >= options_.traversability.occupied_value) {
    out->skip = "inside an obstacle of the map";
  } else {
    for (const PoseSample& s : sampleViewPoses(c.x, c.y, P)) {
      const double x = s.x, y = s.y;
      ++out->sampled;
      Cell pc;
      if (!grid.worldToCell(x, y, pc) || !shared_->traversable[static_cast<std::size_t>(pc.y) * grid.width + pc.x]) {
        ++out->blocked;
        continue;
      }
      const int planning_cell = shared_->planner->cellOf({x, y});
      if (planning_cell < 0) {
        ++out->blocked;
        continue;
      }
      ViewGeometry view = viewGeometry({x, y, P.sensor_height}, {c.x, c.y, c.z}, s.ring, s.bearing);
      view.detection_score = c.score;
      view.label = c.label;
      if (!isVisible(*world_, view, P)) {
        ++out->occluded;
        continue;
      }
      const double p = identification_->successProbability(view);
      if (p < P.min_p_success || !(p > 0)) continue;
      ScoredPose sp;
      sp.viewpoint.pose = {x, y, std::atan2(c.y - y, c.x - x)};
      sp.viewpoint.observe_time = P.observe_time;
      sp.viewpoint.p_success = std::min(1.0, p);
      sp.bearing = s.bearing;
      sp.eye = view.eye;
      sp.cell = planning_cell;
      out->valid.push_back(sp);
    }
    std::stable_sort(out->valid.begin(), out->valid.end(),
                     [](const ScoredPose& a, const ScoredPose& b) { return a.viewpoint.p_success > b.viewpoint.p_success; });
  }
  std::lock_guard<std::mutex> l(poses_->mutex);
  return poses_->by_candidate.emplace(k, std::move(out)).first->second;
}

SearchProblem ProblemBuilder::build(const Pose2D& start, const std::vector<Candidate>& candidates,
                                    const std::optional<Point2>& home, ProblemBuildReport& report,
                                    std::vector<GeneratedViewpoint>* generated, Deadline deadline) const {
  const OccupancyGrid& grid = shared_->grid;
  const GridPlanner& planner = *shared_->planner;
  const ViewpointParams& P = options_.viewpoints;
  report.seconds["inflation"] = shared_->inflation_s;
  report.seconds["planning_grid"] = shared_->planning_grid_s;
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
    throw InputError("start: must be finite");
  Cell sc;
  if (!grid.worldToCell(start.x, start.y, sc))
    throw InputError("start: (" + std::to_string(start.x) + ", " + std::to_string(start.y) + ") is outside the map");
  if (grid.at(sc.x, sc.y) >= options_.traversability.occupied_value || planner.cellOf({start.x, start.y}) < 0)
    throw InputError("start: (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                     ") is in an obstacle or closer than robot_radius to one");
  auto t0 = Clock::now();
  const std::vector<std::uint8_t> reachable = planner.reachableFrom({start.x, start.y});
  // Per candidate: the reachable poses, best first, spread out in bearing around it.
  std::vector<std::vector<const ScoredPose*>> kept(candidates.size());
  std::vector<std::shared_ptr<const Poses>> poses(candidates.size());
  const double sep = P.min_separation_deg * M_PI / 180.0;
  std::size_t total = 0;
  std::size_t late = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i > 0 && Clock::now() > deadline) {
      report.skipped.push_back({candidates[i].id, "not sampled before the planning deadline"});
      ++late;
      continue;
    }
    bool cached = false;
    poses[i] = posesOf(candidates[i], cached);
    report.candidates_cached += cached;
    const Poses& ps = *poses[i];
    report.poses_sampled += ps.sampled;
    report.poses_blocked += ps.blocked;
    report.poses_occluded += ps.occluded;
    if (!ps.skip.empty()) {
      report.skipped.push_back({candidates[i].id, ps.skip});
      continue;
    }
    for (const ScoredPose& v : ps.valid) {
      if (!reachable[v.cell]) {
        ++report.poses_unreachable;
        continue;
      }
      if (static_cast<int>(kept[i].size()) >= P.max_viewpoints_per_object) break;
      bool far = true;
      for (const ScoredPose* k : kept[i]) far = far && angleDistance(k->bearing, v.bearing) >= sep - 1e-9;
      if (far) kept[i].push_back(&v);
    }
    if (kept[i].empty()) report.skipped.push_back({candidates[i].id, "no valid viewpoint (free, reachable, in line of sight)"});
    total += kept[i].size();
  }
  // Too many: every object keeps its best, then its second best, ... up to the cap.
  if (total > static_cast<std::size_t>(P.max_viewpoints_total)) {
    std::size_t budget = static_cast<std::size_t>(P.max_viewpoints_total), rank = 0;
    std::vector<std::size_t> keep(candidates.size(), 0);
    while (budget > 0) {
      bool any = false;
      for (std::size_t i = 0; i < candidates.size() && budget > 0; ++i)
        if (kept[i].size() > rank) keep[i] = rank + 1, --budget, any = true;
      if (!any) break;
      ++rank;
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (kept[i].size() > keep[i]) report.viewpoints_dropped += kept[i].size() - keep[i];
      kept[i].resize(keep[i]);
    }
    report.warnings.push_back("kept " + std::to_string(P.max_viewpoints_total) + " of " + std::to_string(total) +
                              " viewpoints (max_viewpoints_total): each object its best ones first");
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (kept[i].empty() && poses[i] && poses[i]->skip.empty() && !poses[i]->valid.empty())
        report.skipped.push_back({candidates[i].id, "no viewpoint left within max_viewpoints_total"});
  }
  if (late > 0) report.cut_by_deadline = true;
  if (late > 0)
    report.warnings.push_back(std::to_string(late) + " of " + std::to_string(candidates.size()) +
                              " candidates not sampled before the planning deadline");
  report.seconds["viewpoints"] = seconds(t0);
  if (home && (!std::isfinite(home->x) || !std::isfinite(home->y))) throw InputError("home: must be finite");
  Cell hc;
  if (home && (!grid.worldToCell(home->x, home->y, hc) || grid.at(hc.x, hc.y) >= options_.traversability.occupied_value))
    throw InputError("home: (" + std::to_string(home->x) + ", " + std::to_string(home->y) +
                     ") is outside the map or in an obstacle");
  if (home && (planner.cellOf(*home) < 0 || !planner.isReachable(reachable, *home)))
    throw InputError("home: (" + std::to_string(home->x) + ", " + std::to_string(home->y) + ") is not reachable from the start");
  // Grid searches in order of worth: start, home, every object's best viewpoint, then every
  // object's second best, ...; with a deadline, the viewpoints not measured by then are dropped.
  {
    t0 = Clock::now();
    std::vector<Point2> order{{start.x, start.y}};
    if (home) order.push_back(*home);
    const std::size_t fixed = order.size();
    std::vector<std::pair<std::size_t, std::size_t>> rank_of;  // (candidate, rank) per ordered viewpoint
    for (std::size_t r = 0;; ++r) {
      bool any = false;
      for (std::size_t i = 0; i < candidates.size(); ++i)
        if (kept[i].size() > r) {
          order.push_back({kept[i][r]->viewpoint.pose.x, kept[i][r]->viewpoint.pose.y});
          rank_of.push_back({i, r});
          any = true;
        }
      if (!any) break;
    }
    const std::size_t cells_before = shared_->distances.cells();
    const std::size_t covered = planner.measure(order, shared_->distances, deadline, fixed + 1);
    report.cells_searched = shared_->distances.cells() - cells_before;
    if (covered < order.size()) {
      std::vector<std::size_t> keep(candidates.size(), 0);
      for (std::size_t k = 0; k + fixed < covered; ++k) keep[rank_of[k].first] = rank_of[k].second + 1;
      std::size_t dropped = 0;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        dropped += kept[i].size() - keep[i];
        if (keep[i] == 0 && !kept[i].empty())
          report.skipped.push_back({candidates[i].id, "travel times not measured before the planning deadline"});
        kept[i].resize(keep[i]);
      }
      report.viewpoints_dropped += dropped;
      report.cut_by_deadline = true;
      report.warnings.push_back("travel times for " + std::to_string(covered > fixed ? covered - fixed : 0) + " of " +
                                std::to_string(order.size() - fixed) +
                                " viewpoints measured before the planning deadline (every object's best first)");
    }
    report.seconds["grid_searches"] = seconds(t0);
  }

  SearchProblem p;
  p.start = start;
  std::vector<GeneratedViewpoint> vps;
  std::vector<Point2> points{{start.x, start.y}};
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (kept[i].empty()) continue;
    const Candidate& c = candidates[i];
    p.objects.push_back({c.id, c.reward > 0 && std::isfinite(c.reward) ? c.reward : 1.0, {}});
    for (const ScoredPose* k : kept[i]) {
      p.objects.back().viewpoints.push_back(k->viewpoint);
      points.push_back({k->viewpoint.pose.x, k->viewpoint.pose.y});
      vps.push_back({static_cast<int>(i), k->viewpoint, k->eye, {c.x, c.y, c.z}});
    }
  }
  const std::size_t n = points.size();
  if (home) points.push_back(*home);
  t0 = Clock::now();
  std::vector<double> dist = planner.distanceMatrix(points, &shared_->distances);  // all measured above
  report.seconds["travel_times"] = seconds(t0) + report.seconds["grid_searches"];
  const std::size_t m = home ? n + 1 : n;  // with home: column 0 := to home, home's row dropped
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (!std::isfinite(dist[i * m + (home && j == 0 ? n : j)]))
        throw SolverError("grid paths: viewpoint " + std::to_string(i) + " cannot reach " + std::to_string(j) +
                          " although both were reachable from the start");
  // Yaw of every node, in the order of `points`: the start's (the robot's), then the viewpoints'.
  std::vector<double> yaw{start.yaw};
  for (const GeneratedViewpoint& g : vps) yaw.push_back(g.viewpoint.pose.yaw);
  p.travelMatrix().resize(n * n);
  std::vector<double>& T = p.travelMatrix();
  const double inv_speed = 1.0 / options_.speed, inv_turn = 1.0 / options_.angular_speed;
  for (double& y : yaw) y = wrapAngle(y);
  // Legs out of and into node 0 (into it: home when set, no final yaw).
  for (std::size_t k = 0; k < n; ++k) {
    const Point2& end = home ? points[n] : points[0];
    if (k > 0 || home) T[k * n] = dist[k * m + (home ? n : 0)] * inv_speed + turnAngle(points[k], yaw[k], end, std::nullopt) * inv_turn;
    if (k > 0) T[k] = dist[k] * inv_speed + turnAngle(points[0], yaw[0], points[k], yaw[k]) * inv_turn;
  }
  // Viewpoint pairs: one atan2 serves both directions (the reverse heading is opposite).
  for (std::size_t i = 1; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = points[j].x - points[i].x, dy = points[j].y - points[i].y;
      double ij, ji;
      if (dx * dx + dy * dy < 1e-18) {
        ij = ji = wrappedDiff(yaw[i], yaw[j]);
      } else {
        const double h = std::atan2(dy, dx), back = h > 0 ? h - M_PI : h + M_PI;
        ij = wrappedDiff(yaw[i], h) + wrappedDiff(h, yaw[j]);
        ji = wrappedDiff(yaw[j], back) + wrappedDiff(back, yaw[i]);
      }
      T[i * n + j] = dist[i * m + j] * inv_speed + ij * inv_turn;
      T[j * n + i] = dist[j * m + i] * inv_speed + ji * inv_turn;
    }
  dist = {};
  p.finalize();
  validateProblem(p);
  if (generated) *generated = std::move(vps);
  return p;
}

SearchProblem buildSearchProblem(const OccupancyGrid& grid, const OctomapWorld& world, const Pose2D& start,
                                 const std::vector<Candidate>& candidates, const ProblemBuildOptions& o,
                                 ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated) {
  // The caller keeps the OcTree alive for the call: a non-owning pointer.
  const ProblemBuilder builder(grid, std::shared_ptr<const OctomapWorld>(&world, [](const OctomapWorld*) {}), o);
  return builder.build(start, candidates, o.home, report, generated);
}

}  // namespace osp
