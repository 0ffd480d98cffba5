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
  if (d > M_PI)
    d -= 2 * M_PI;
  else if (d < -M_PI)
    d += 2 * M_PI;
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
  if (!std::isfinite(v.min_separation_deg) || v.min_separation_deg < 0)
    throw InputError("min_separation: must be >= 0");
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
std::shared_ptr<const ProblemBuilder::Poses> ProblemBuilder::posesOf(const Candidate& c, bool& cached,
                                                                     bool sample) const {
  char key[160];
  std::snprintf(key, sizeof key, "%a %a %a %a ", c.x, c.y, c.z, c.score);
  const std::string k = key + c.label;
  {
    std::lock_guard<std::mutex> l(poses_->mutex);
    const auto it = poses_->by_candidate.find(k);
    cached = it != poses_->by_candidate.end();
    if (cached) return it->second;
  }
  if (!sample) return nullptr;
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
      sp.viewpoint.sample = static_cast<int>(out->sampled) - 1;
      sp.bearing = s.bearing;
      sp.eye = view.eye;
      sp.cell = planning_cell;
      out->valid.push_back(sp);
    }
    std::stable_sort(out->valid.begin(), out->valid.end(), [](const ScoredPose& a, const ScoredPose& b) {
      return a.viewpoint.p_success > b.viewpoint.p_success;
    });
  }
  std::lock_guard<std::mutex> l(poses_->mutex);
  return poses_->by_candidate.emplace(k, std::move(out)).first->second;
}

void ProblemBuilder::checkStart(const Pose2D& start, const std::string& field) const {
  const OccupancyGrid& grid = shared_->grid;
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
    throw InputError(field + ": must be finite");
  Cell sc;
  if (!grid.worldToCell(start.x, start.y, sc))
    throw InputError(field + ": (" + std::to_string(start.x) + ", " + std::to_string(start.y) + ") is outside the map");
  if (grid.at(sc.x, sc.y) >= options_.traversability.occupied_value || shared_->planner->cellOf({start.x, start.y}) < 0)
    throw InputError(field + ": (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                     ") is in an obstacle or closer than robot_radius to one");
}

void ProblemBuilder::checkHome(const Point2& home, const std::vector<std::uint8_t>& reachable, const std::string& field,
                               const std::string& from) const {
  const OccupancyGrid& grid = shared_->grid;
  const GridPlanner& planner = *shared_->planner;
  if (!std::isfinite(home.x) || !std::isfinite(home.y)) throw InputError(field + ": must be finite");
  Cell hc;
  if (!grid.worldToCell(home.x, home.y, hc) || grid.at(hc.x, hc.y) >= options_.traversability.occupied_value)
    throw InputError(field + ": (" + std::to_string(home.x) + ", " + std::to_string(home.y) +
                     ") is outside the map or in an obstacle");
  if (planner.cellOf(home) < 0 || !planner.isReachable(reachable, home))
    throw InputError(field + ": (" + std::to_string(home.x) + ", " + std::to_string(home.y) +
                     ") is not reachable from " + from);
}

// Per candidate: the reachable poses, best first, spread out in bearing around it; then the
// max_viewpoints_total cap (every object its best, then its second best, ...).
ProblemBuilder::Kept ProblemBuilder::selectViewpoints(const std::vector<Candidate>& candidates,
                                                      const std::vector<std::uint8_t>& reachable,
                                                      ProblemBuildReport& report, Deadline deadline) const {
  const ViewpointParams& P = options_.viewpoints;
  Kept kept(candidates.size());
  std::vector<std::shared_ptr<const Poses>> poses(candidates.size());
  const double sep = P.min_separation_deg * M_PI / 180.0;
  std::size_t total = 0;
  std::size_t late = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    // Past the deadline only the candidates sampled by an earlier call (their poses cost nothing).
    bool cached = false;
    poses[i] = posesOf(candidates[i], cached, i == 0 || Clock::now() <= deadline);
    if (!poses[i]) {
      report.skipped.push_back({candidates[i].id, "not sampled before the planning deadline"});
      ++late;
      continue;
    }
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
    if (kept[i].empty())
      report.skipped.push_back({candidates[i].id, "no valid viewpoint (free, reachable, in line of sight)"});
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
  return kept;
}

// Grid searches in order of worth: the fixed points (starts, homes), every object's best
// viewpoint, then every object's second best, ...; with a deadline, the viewpoints not measured
// by then are dropped.
void ProblemBuilder::measureViewpoints(std::vector<Point2> order, const std::vector<Candidate>& candidates, Kept& kept,
                                       ProblemBuildReport& report, Deadline deadline) const {
  const auto t0 = Clock::now();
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
  const std::size_t covered = shared_->planner->measure(order, shared_->distances, deadline, fixed + 1);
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

// The kept viewpoints as objects (in candidate order) and their positions, appended to `points`.
std::vector<SearchObject> ProblemBuilder::objectsOf(const std::vector<Candidate>& candidates, const Kept& kept,
                                                    std::vector<Point2>& points,
                                                    std::vector<GeneratedViewpoint>& vps) const {
  std::vector<SearchObject> objects;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (kept[i].empty()) continue;
    const Candidate& c = candidates[i];
    objects.push_back({c.id, c.reward > 0 && std::isfinite(c.reward) ? c.reward : 1.0, {}});
    for (const ScoredPose* k : kept[i]) {
      objects.back().viewpoints.push_back(k->viewpoint);
      points.push_back({k->viewpoint.pose.x, k->viewpoint.pose.y});
      vps.push_back({static_cast<int>(i), k->viewpoint, k->eye, {c.x, c.y, c.z}});
    }
  }
  return objects;
}

namespace {
constexpr double kSearchShare = 0.8;

// `share` of the time from now to `deadline` (none stays none; a past deadline stays past).
ProblemBuilder::Deadline shareOf(ProblemBuilder::Deadline deadline, double share) {
  const auto now = Clock::now();
  if (deadline == ProblemBuilder::Deadline::max() || deadline <= now) return deadline;
  return now + std::chrono::duration_cast<Clock::duration>((deadline - now) * share);
}

// Radians turned from viewpoint a to b and from b to a: one atan2 serves both directions (the
// reverse heading is opposite). Yaws in [-pi, pi].
void pairTurns(const Point2& a, double yaw_a, const Point2& b, double yaw_b, double& ab, double& ba) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  if (dx * dx + dy * dy < 1e-18) {
    ab = ba = wrappedDiff(yaw_a, yaw_b);
    return;
  }
  const double h = std::atan2(dy, dx), back = h > 0 ? h - M_PI : h + M_PI;
  ab = wrappedDiff(yaw_a, h) + wrappedDiff(h, yaw_b);
  ba = wrappedDiff(yaw_b, back) + wrappedDiff(back, yaw_a);
}
}  // namespace

SearchProblem ProblemBuilder::build(const Pose2D& start, const std::vector<Candidate>& candidates,
                                    const std::optional<Point2>& home, ProblemBuildReport& report,
                                    std::vector<GeneratedViewpoint>* generated, Deadline deadline) const {
  const GridPlanner& planner = *shared_->planner;
  report.seconds["inflation"] = shared_->inflation_s;
  report.seconds["planning_grid"] = shared_->planning_grid_s;
  checkStart(start, "start");
  auto t0 = Clock::now();
  // Sampling and grid searches get 80% of the time to the deadline, the matrix of what they
  // measured the rest (cold on the Willow map: 394 viewpoints measured in 2.5 s, their matrix
  // 0.02 s; warm, every distance cached, the matrix takes it all).
  const Deadline search_deadline = shareOf(deadline, kSearchShare);
  const std::vector<std::uint8_t> reachable = planner.reachableFrom({start.x, start.y});
  Kept kept = selectViewpoints(candidates, reachable, report, search_deadline);
  report.seconds["viewpoints"] = seconds(t0);
  if (home) checkHome(*home, reachable, "home", "the start");
  std::vector<Point2> fixed{{start.x, start.y}};
  if (home) fixed.push_back(*home);
  measureViewpoints(fixed, candidates, kept, report, search_deadline);

  SearchProblem p;
  p.start = start;
  std::vector<GeneratedViewpoint> vps;
  std::vector<Point2> points{{start.x, start.y}};
  p.objects = objectsOf(candidates, kept, points, vps);
  const std::size_t n = points.size();
  if (home) points.push_back(*home);
  // Nodes in order of worth (every object's best viewpoint, then every object's second best, ...,
  // as measured): the matrix is assembled one node at a time against those before it, so that
  // at the deadline the nodes assembled so far have every leg among them.
  std::vector<std::size_t> first(candidates.size(), 0);
  for (std::size_t i = 0, next = 1; i < candidates.size(); ++i) first[i] = next, next += kept[i].size();
  std::vector<std::size_t> order{0};
  std::vector<std::size_t> candidate_at{0};  // candidate of order[q] (unused for q = 0)
  for (std::size_t r = 0; order.size() < n; ++r)
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (kept[i].size() > r) order.push_back(first[i] + r), candidate_at.push_back(i);
  // Yaw of every node, in the order of `points`: the start's (the robot's), then the viewpoints'.
  std::vector<double> yaw{start.yaw};
  for (const GeneratedViewpoint& g : vps) yaw.push_back(g.viewpoint.pose.yaw);
  for (double& y : yaw) y = wrapAngle(y);
  t0 = Clock::now();
  std::vector<double>& T = p.travelMatrix();
  T.assign(n * n, 0.0);
  const TurnThenDriveModel motion(options_.speed, options_.angular_speed, options_.traversability.robot_radius);
  std::size_t assembled = 1;  // leading nodes of `order` with every leg among them
  {
    const GridPlanner::PointDistances dist = planner.pointDistances(points, shared_->distances);
    auto length = [&](std::size_t i, std::size_t j) {  // as distanceMatrix: from the lower index
      const double d = dist(std::min(i, j), std::max(i, j));
      if (!std::isfinite(d))
        throw SolverError("grid paths: viewpoint " + std::to_string(i) + " cannot reach " + std::to_string(j) +
                          " although both were reachable from the start");
      return d;
    };
    const std::size_t end = home ? n : 0;  // legs into node 0 end here (home when set)
    if (home) T[0] = motion.legTime(length(0, n), turnAngle(points[0], yaw[0], points[n], std::nullopt));
    const auto loop_start = Clock::now();
    for (std::size_t q = 1; q < n; ++q) {
      // The start and one viewpoint whatever the clock says, so that a plan can be made; then
      // until the deadline less an eighth of the time spent here, for keeping what was assembled
      // (measured: the in-place copy of 3463 of 6000 viewpoints took 25 ms after 2.2 s here).
      if (q > 1 && deadline != Deadline::max()) {
        const auto now = Clock::now();
        if (now + (now - loop_start) / 8 > deadline) break;
      }
      const std::size_t a = order[q];
      T[a * n] = motion.legTime(length(a, end), turnAngle(points[a], yaw[a], points[end], std::nullopt));
      T[a] = motion.legTime(length(0, a), turnAngle(points[0], yaw[0], points[a], yaw[a]));
      for (std::size_t k = 1; k < q; ++k) {
        const std::size_t b = order[k];
        double ab, ba;  // from the lower index, as before the assembly stopped at deadlines (same bits)
        if (a < b)
          pairTurns(points[a], yaw[a], points[b], yaw[b], ab, ba);
        else
          pairTurns(points[b], yaw[b], points[a], yaw[a], ba, ab);
        const double d = length(a, b);
        T[a * n + b] = motion.legTime(d, ab);
        T[b * n + a] = motion.legTime(d, ba);
      }
      assembled = q + 1;
    }
  }
  if (assembled < n) {
    // Keep the assembled nodes: a prefix of every object's viewpoints, best first.
    std::vector<std::size_t> keep(candidates.size(), 0);
    for (std::size_t q = 1; q < assembled; ++q) ++keep[candidate_at[q]];
    std::vector<std::size_t> old_node{0};  // of each kept node, in the new order
    for (std::size_t i = 0; i < candidates.size(); ++i)
      for (std::size_t r = 0; r < keep[i]; ++r) old_node.push_back(first[i] + r);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (keep[i] == 0 && !kept[i].empty())
        report.skipped.push_back({candidates[i].id, "travel times not assembled before the planning deadline"});
      kept[i].resize(keep[i]);
    }
    // In place: old_node ascends, so every entry moves to an index no larger than where it was
    // read, and never onto one still to be read.
    const std::size_t m = old_node.size();
    for (std::size_t a = 0; a < m; ++a) {
      const double* from = T.data() + old_node[a] * n;
      double* to = T.data() + a * m;
      for (std::size_t b = 0; b < m; ++b) to[b] = from[old_node[b]];
    }
    T.resize(m * m);  // not shrunk: a fresh array for the copy took 0.5 s (page faults, 3463 viewpoints)
    std::vector<Point2> kept_points{{start.x, start.y}};
    vps.clear();
    p.objects = objectsOf(candidates, kept, kept_points, vps);
    report.viewpoints_dropped += n - m;
    report.cut_by_deadline = true;
    report.warnings.push_back("travel-time matrix assembled for " + std::to_string(m - 1) + " of " +
                              std::to_string(n - 1) +
                              " viewpoints before the planning deadline (every object's best first)");
  }
  report.seconds["matrix"] = seconds(t0);

  report.seconds["travel_times"] = report.seconds["matrix"] + report.seconds["grid_searches"];
  p.finalize();
  validateProblem(p);
  if (generated) *generated = std::move(vps);
  return p;
}

TeamProblem ProblemBuilder::buildTeam(const std::vector<RobotSpec>& robots, const std::vector<Candidate>& candidates,
                                      const std::map<std::string, std::shared_ptr<const MotionModel>>& models,
                                      ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated,
                                      Deadline deadline) const {
  const GridPlanner& planner = *shared_->planner;
  if (robots.empty()) throw InputError("robots: at least one robot is needed");
  report.seconds["inflation"] = shared_->inflation_s;
  report.seconds["planning_grid"] = shared_->planning_grid_s;
  // Each robot's model: the one named by its motion_profile, else turn-then-drive at its speeds.
  std::vector<std::shared_ptr<const MotionModel>> motion(robots.size());
  std::vector<std::string> profile(robots.size());
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const RobotSpec& r = robots[k];
    const std::string where = "robots[" + std::to_string(k) + "]";
    checkStart(r.start, where + ".start");
    const auto it = models.find(r.motion_profile);
    if (it != models.end()) {
      motion[k] = it->second;
      profile[k] = r.motion_profile;
    } else {
      try {
        motion[k] =
            std::make_shared<TurnThenDriveModel>(r.speed, r.angular_speed, options_.traversability.robot_radius);
      } catch (const InputError& e) {
        throw InputError(where + "." + e.what());
      }
      // Robots of one speed pair share their times.
      char key[96];
      std::snprintf(key, sizeof key, "%s@%a/%a", r.motion_profile.c_str(), r.speed, r.angular_speed);
      profile[k] = key;
    }
    if (motion[k]->footprintRadius() > options_.traversability.robot_radius + 1e-9)
      throw InputError(where + ": footprint radius " + std::to_string(motion[k]->footprintRadius()) +
                       " m is larger than the map's robot_radius " +
                       std::to_string(options_.traversability.robot_radius) +
                       " m (inflate the map for the largest robot)");
  }
  auto t0 = Clock::now();
  // One connected region: every start and home reachable from the first robot's start.
  const std::vector<std::uint8_t> reachable = planner.reachableFrom({robots[0].start.x, robots[0].start.y});
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::string where = "robots[" + std::to_string(k) + "]";
    checkHome({robots[k].start.x, robots[k].start.y}, reachable, where + ".start", "robots[0].start");
    if (robots[k].home)
      checkHome({robots[k].home->x, robots[k].home->y}, reachable, where + ".home", "robots[0].start");
  }
  Kept kept = selectViewpoints(candidates, reachable, report, deadline);
  report.seconds["viewpoints"] = seconds(t0);
  std::vector<Point2> fixed;
  for (const RobotSpec& r : robots) fixed.push_back({r.start.x, r.start.y});
  for (const RobotSpec& r : robots)
    if (r.home) fixed.push_back({r.home->x, r.home->y});
  measureViewpoints(fixed, candidates, kept, report, deadline);

  TeamProblem team;
  team.robots = robots;
  std::vector<GeneratedViewpoint> vps;
  std::vector<Point2> points;  // viewpoints, then every start, then every home
  team.objects = objectsOf(candidates, kept, points, vps);
  const std::size_t nv = points.size();
  std::vector<std::size_t> start_at(robots.size()), home_at(robots.size());
  for (std::size_t k = 0; k < robots.size(); ++k)
    start_at[k] = points.size(), points.push_back({robots[k].start.x, robots[k].start.y});
  for (std::size_t k = 0; k < robots.size(); ++k) {
    home_at[k] = robots[k].home ? points.size() : start_at[k];
    if (robots[k].home) points.push_back({robots[k].home->x, robots[k].home->y});
  }
  t0 = Clock::now();
  const std::vector<double> dist = planner.distanceMatrix(points, &shared_->distances);
  report.seconds["travel_times"] = seconds(t0) + report.seconds["grid_searches"];
  const std::size_t m = points.size();
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j)
      if (!std::isfinite(dist[i * m + j]))
        throw SolverError("grid paths: point " + std::to_string(i) + " cannot reach " + std::to_string(j) +
                          " although both were reachable from robots[0].start");
  std::vector<double> yaw;
  for (const GeneratedViewpoint& g : vps) yaw.push_back(wrapAngle(g.viewpoint.pose.yaw));
  // One viewpoint block per profile.
  std::map<std::string, int> profile_index;
  team.robot_travel.resize(robots.size());
  for (std::size_t k = 0; k < robots.size(); ++k) {
    auto [it, fresh] = profile_index.emplace(profile[k], static_cast<int>(team.profiles.size()));
    if (fresh) {
      TravelProfile prof;
      prof.name = robots[k].motion_profile.empty() ? "default" : robots[k].motion_profile;
      prof.between.resize(nv * nv);
      for (std::size_t i = 0; i < nv; ++i)
        for (std::size_t j = i + 1; j < nv; ++j) {
          double ij, ji;
          pairTurns(points[i], yaw[i], points[j], yaw[j], ij, ji);
          prof.between[i * nv + j] = motion[k]->legTime(dist[i * m + j], ij);
          prof.between[j * nv + i] = motion[k]->legTime(dist[j * m + i], ji);
        }
      team.profiles.push_back(std::move(prof));
    }
    RobotTravel& rt = team.robot_travel[k];
    rt.profile = it->second;
    rt.from_start.resize(nv);
    rt.to_home.resize(nv);
    const Point2& s = points[start_at[k]];
    const Point2& h = points[home_at[k]];
    const double start_yaw = wrapAngle(robots[k].start.yaw);
    for (std::size_t v = 0; v < nv; ++v) {
      rt.from_start[v] = motion[k]->legTime(dist[start_at[k] * m + v], turnAngle(s, start_yaw, points[v], yaw[v]));
      rt.to_home[v] = motion[k]->legTime(dist[v * m + home_at[k]], turnAngle(points[v], yaw[v], h, std::nullopt));
    }
    rt.start_to_home = robots[k].home ? motion[k]->legTime(dist[start_at[k] * m + home_at[k]],
                                                           turnAngle(s, start_yaw, h, std::nullopt))
                                      : 0.0;
  }
  team.finalize();
  validateTeamProblem(team);
  if (generated) *generated = std::move(vps);
  return team;
}

SearchProblem buildSearchProblem(const OccupancyGrid& grid, const OctomapWorld& world, const Pose2D& start,
                                 const std::vector<Candidate>& candidates, const ProblemBuildOptions& o,
                                 ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated) {
  // The caller keeps the OcTree alive for the call: a non-owning pointer.
  const ProblemBuilder builder(grid, std::shared_ptr<const OctomapWorld>(&world, [](const OctomapWorld*) {}), o);
  return builder.build(start, candidates, o.home, report, generated);
}

double mapMemoryBytes(const OccupancyGrid& grid, const ProblemBuildOptions& o, bool extruded) {
  validateGrid(grid);
  const double cells = static_cast<double>(grid.width) * static_cast<double>(grid.height);
  const double voxels = extruded ? OctomapWorld::voxelsFromGrid(grid, o.obstacle_height, o.octomap_resolution,
                                                                o.traversability.occupied_value)
                                 : 0.0;
  return cells * kMapBytesPerCell + voxels * kOctreeBytesPerVoxel;
}

void requireMapFitsMemory(const OccupancyGrid& grid, const ProblemBuildOptions& o, std::size_t max_memory_mb,
                          const std::string& name, bool extruded) {
  const double mib = mapMemoryBytes(grid, o, extruded) / (1024.0 * 1024.0);
  if (mib > static_cast<double>(max_memory_mb)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  ": %d x %d cells at %g m (with its OcTree at %g m) need ~%.0f MiB to plan on, above max_memory_mb = "
                  "%zu (a coarser map or octomap_resolution, or a larger max_memory_mb)",
                  grid.width, grid.height, grid.resolution, o.octomap_resolution, std::ceil(mib), max_memory_mb);
    throw InputError(name + buf);
  }
}

}  // namespace osp
