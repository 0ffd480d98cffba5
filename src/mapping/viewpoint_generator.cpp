#include "object_search_planner/mapping/viewpoint_generator.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double angleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }
}  // namespace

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
  if (!std::isfinite(v.min_separation_deg) || v.min_separation_deg < 0) throw InputError("min_separation: must be >= 0");
  if (!std::isfinite(v.max_elevation_deg) || v.max_elevation_deg <= 0 || v.max_elevation_deg > 90)
    throw InputError("max_elevation: must be in (0, 90]");
}

std::vector<GeneratedViewpoint> generateViewpoints(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                                   const GridPlanner& planner, const std::vector<std::uint8_t>& reachable,
                                                   const OctomapWorld& world, const std::vector<Candidate>& candidates,
                                                   const ViewpointParams& P, ProblemBuildReport& report) {
  std::vector<GeneratedViewpoint> out;
  const double max_elev = P.max_elevation_deg * M_PI / 180.0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) {
      report.skipped.push_back({c.id, "non-finite position"});
      continue;
    }
    Cell cell;
    if (!grid.worldToCell(c.x, c.y, cell)) {
      report.skipped.push_back({c.id, "outside the map"});
      continue;
    }
    if (P.skip_candidates_in_obstacles && grid.at(cell.x, cell.y) >= 65) {
      report.skipped.push_back({c.id, "inside an obstacle of the map"});
      continue;
    }
    struct Pose {
      Viewpoint vp;
      double bearing;
      Point3 eye;
    };
    std::vector<Pose> valid;
    for (double r = std::max(P.min_range, 1e-3); r <= P.max_range + 1e-9; r += P.range_step)
      for (double a = 0; a < 360.0 - 1e-9; a += P.angle_step_deg) {
        const double th = a * M_PI / 180.0;
        const double x = c.x + r * std::cos(th), y = c.y + r * std::sin(th);
        ++report.poses_sampled;
        Cell pc;
        if (!grid.worldToCell(x, y, pc) || !traversable[static_cast<std::size_t>(pc.y) * grid.width + pc.x]) {
          ++report.poses_blocked;
          continue;
        }
        if (!planner.isReachable(reachable, {x, y})) {
          ++report.poses_unreachable;
          continue;
        }
        const Point3 eye{x, y, P.sensor_height}, target{c.x, c.y, c.z};
        const double horizontal = r, vertical = c.z - P.sensor_height;
        const double elevation = std::atan2(std::abs(vertical), horizontal);
        if (elevation > max_elev) {
          ++report.poses_occluded;
          continue;
        }
        if (!world.lineOfSight(eye, target, P.object_radius, P.ignore_unknown)) {
          ++report.poses_occluded;
          continue;
        }
        const double d = std::hypot(horizontal, vertical);
        double p = P.p_max * std::exp(-0.5 * std::pow((d - P.optimal_range) / P.range_sigma, 2)) * std::cos(elevation);
        if (P.use_detection_score) p *= std::clamp(c.score, 0.0, 1.0);
        if (p < P.min_p_success || !(p > 0)) continue;
        Viewpoint vp;
        vp.pose = {x, y, std::atan2(c.y - y, c.x - x)};
        vp.observe_time = P.observe_time;
        vp.p_success = std::min(1.0, p);
        valid.push_back({vp, th, eye});
      }
    // Best first, spread out in bearing around the candidate.
    std::stable_sort(valid.begin(), valid.end(), [](const Pose& a, const Pose& b) { return a.vp.p_success > b.vp.p_success; });
    std::vector<const Pose*> kept;
    const double sep = P.min_separation_deg * M_PI / 180.0;
    for (const Pose& v : valid) {
      if (static_cast<int>(kept.size()) >= P.max_viewpoints_per_object) break;
      bool far = true;
      for (const Pose* k : kept) far = far && angleDiff(k->bearing, v.bearing) >= sep - 1e-9;
      if (far) kept.push_back(&v);
    }
    if (kept.empty()) {
      report.skipped.push_back({c.id, "no valid viewpoint (free, reachable, in line of sight)"});
      continue;
    }
    for (const Pose* k : kept) out.push_back({static_cast<int>(i), k->vp, k->eye, {c.x, c.y, c.z}});
  }
  return out;
}

SearchProblem buildSearchProblem(const OccupancyGrid& grid, const OctomapWorld& world, const Pose2D& start,
                                 const std::vector<Candidate>& candidates, const ProblemBuildOptions& o,
                                 ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated) {
  validateBuildOptions(o);
  auto t0 = Clock::now();
  const std::vector<std::uint8_t> traversable = traversableMask(grid, o.traversability);
  report.seconds["inflation"] = seconds(t0);
  t0 = Clock::now();
  const GridPlanner planner(grid, traversable, o.paths);
  report.seconds["planning_grid"] = seconds(t0);
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
    throw InputError("start: must be finite");
  Cell sc;
  if (!grid.worldToCell(start.x, start.y, sc))
    throw InputError("start: (" + std::to_string(start.x) + ", " + std::to_string(start.y) + ") is outside the map");
  if (grid.at(sc.x, sc.y) >= o.traversability.occupied_value || planner.cellOf({start.x, start.y}) < 0)
    throw InputError("start: (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                     ") is in an obstacle or closer than robot_radius to one");
  t0 = Clock::now();
  const std::vector<std::uint8_t> reachable = planner.reachableFrom({start.x, start.y});
  const std::vector<GeneratedViewpoint> vps =
      generateViewpoints(grid, traversable, planner, reachable, world, candidates, o.viewpoints, report);
  report.seconds["viewpoints"] = seconds(t0);

  SearchProblem p;
  p.start = start;
  std::vector<int> object_of_candidate(candidates.size(), -1);
  std::vector<Point2> points{{start.x, start.y}};
  for (const GeneratedViewpoint& g : vps) {
    if (object_of_candidate[g.object] < 0) {
      object_of_candidate[g.object] = static_cast<int>(p.objects.size());
      const Candidate& c = candidates[g.object];
      p.objects.push_back({c.id, c.reward > 0 && std::isfinite(c.reward) ? c.reward : 1.0, {}});
    }
    p.objects[object_of_candidate[g.object]].viewpoints.push_back(g.viewpoint);
    points.push_back({g.viewpoint.pose.x, g.viewpoint.pose.y});
  }
  const std::size_t n = points.size();
  if (o.home) {
    if (!std::isfinite(o.home->x) || !std::isfinite(o.home->y)) throw InputError("home: must be finite");
    if (planner.cellOf(*o.home) < 0 || !planner.isReachable(reachable, *o.home))
      throw InputError("home: (" + std::to_string(o.home->x) + ", " + std::to_string(o.home->y) +
                       ") is not reachable from the start");
    points.push_back(*o.home);
  }
  t0 = Clock::now();
  std::vector<double> dist = planner.distanceMatrix(points);
  report.seconds["travel_times"] = seconds(t0);
  if (o.home) {  // column 0 := to home; then drop home's row and column
    const std::size_t m = n + 1;
    std::vector<double> folded(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) folded[i * n + j] = dist[i * m + (j == 0 ? n : j)];
    dist = std::move(folded);
  }
  for (std::size_t i = 0; i < dist.size(); ++i)
    if (!std::isfinite(dist[i]))
      throw SolverError("grid paths: viewpoint " + std::to_string(i / n) + " cannot reach " + std::to_string(i % n) +
                        " although both were reachable from the start");
  // Yaw of every node, in the order of `points`: the start's (the robot's), then the viewpoints'.
  std::vector<double> yaw{start.yaw};
  for (const GeneratedViewpoint& g : vps) yaw.push_back(g.viewpoint.pose.yaw);
  p.travelMatrix().resize(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double turn = i == j || j == 0 ? 0.0 : angleDiff(yaw[i], yaw[j]);  // none into the end
      p.travelMatrix()[i * n + j] = dist[i * n + j] / o.speed + turn / o.angular_speed;
    }
  p.finalize();
  validateProblem(p);
  if (generated) *generated = vps;
  return p;
}

}  // namespace osp
