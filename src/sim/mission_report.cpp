#include "object_search_planner/sim/mission_report.h"

#include <algorithm>
#include <set>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/sim/map_image.h"

namespace osp {

namespace {

std::string lastResult(const MissionLog& log, const std::string& candidate) {
  std::string r = "not visited";
  for (const auto& o : log.observations)
    if (o.object_id == candidate) r = o.result;
  return r;
}

int countResults(const MissionLog& log, const std::string& result) {
  return static_cast<int>(std::count_if(log.observations.begin(), log.observations.end(),
                                        [&](const MissionLog::Observation& o) { return o.result == result; }));
}

}  // namespace

SecondLooks secondLooks(const MissionLog& log) {
  SecondLooks s;
  std::set<std::string> missed;
  for (const auto& o : log.observations) {
    if (missed.count(o.object_id)) {
      ++s.taken;
      if (o.result == "identified")
        ++s.identified;
      else if (o.result == "rejected")
        ++s.rejected;
      else
        ++s.failed;
    }
    if (o.result == "failed") missed.insert(o.object_id);
  }
  return s;
}

namespace {

nlohmann::json poseJson(const Pose2D& p) { return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}}; }

bool known(const MissionLog::Leg& l) { return std::isfinite(l.planned_drive) && std::isfinite(l.planned_observe); }
double plannedTotal(const MissionLog::Leg& l) { return l.planned_drive + l.planned_observe; }
double executedTotal(const MissionLog::Leg& l) { return l.drive + l.observe; }
double percent(double error, double planned) { return planned > 0 ? 100 * error / planned : 0.0; }
// JSON null for an unknown (NaN) number.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// "+1.2" / "-0.3": errors always carry their sign.
std::string signedFixed(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << std::showpos << v;
  return s.str();
}

}  // namespace

MissionTiming missionTiming(const MissionLog& log) {
  MissionTiming t;
  t.executed = log.time_used;
  double known_executed = 0;
  for (const auto& l : log.legs) {
    t.replan += l.replan;
    if (!known(l)) {
      ++t.legs_unknown;
      t.unknown_executed += executedTotal(l);
      continue;
    }
    t.planned += plannedTotal(l);
    t.drive_planned += l.planned_drive, t.drive_executed += l.drive;
    t.observe_planned += l.planned_observe, t.observe_executed += l.observe;
    known_executed += executedTotal(l);
  }
  t.compared = t.executed - t.unknown_executed;
  t.error = t.compared - t.planned;
  t.error_percent = percent(t.error, t.planned);
  t.other = t.compared - known_executed - t.replan;
  t.within_budget = log.time_used <= log.budget;
  return t;
}

std::vector<TruthRow> matchTruth(const MissionLog& log, const SimWorld& world, double match_radius) {
  // Greedy by distance over all (object, candidate) pairs: the closest pairs are matched first.
  struct Pair {
    double d;
    std::size_t o, c;
  };
  std::vector<Pair> pairs;
  for (std::size_t o = 0; o < world.objects.size(); ++o)
    for (std::size_t c = 0; c < log.candidates.size(); ++c) {
      const auto& ob = world.objects[o];
      const auto& ca = log.candidates[c];
      if (ca.label != ob.label) continue;
      const double d = std::hypot(ca.position.x - ob.position.x, ca.position.y - ob.position.y);
      if (d <= match_radius) pairs.push_back({d, o, c});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<TruthRow> rows(world.objects.size());
  std::vector<char> used(log.candidates.size(), 0);
  for (std::size_t o = 0; o < world.objects.size(); ++o) {
    rows[o].object_id = world.objects[o].id;
    rows[o].label = world.objects[o].label;
    rows[o].decoy = world.objects[o].decoy;
    rows[o].result = "not proposed";
  }
  for (const Pair& p : pairs) {
    if (used[p.c] || !rows[p.o].candidate.empty()) continue;
    used[p.c] = 1;
    rows[p.o].candidate = log.candidates[p.c].id;
    rows[p.o].error = p.d;
    rows[p.o].result = lastResult(log, rows[p.o].candidate);
  }
  return rows;
}

namespace {

// The truth table of a mission's JSON: one row per world object.
nlohmann::json truthJson(const std::vector<TruthRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const TruthRow& r : rows)
    a.push_back({{"object_id", r.object_id},
                 {"label", r.label},
                 {"role", r.decoy ? "decoy" : "target"},
                 {"candidate", r.candidate},
                 {"error", r.error},
                 {"result", r.result}});
  return a;
}

}  // namespace

nlohmann::json missionToJson(const MissionLog& log, const SimWorld* world) {
  nlohmann::json j;
  j["world"] = log.world;
  if (!log.robot_id.empty()) j["robot_id"] = log.robot_id, j["start_time"] = log.start_time;  // team mode only
  j["start"] = poseJson(log.start);
  j["budget"] = log.budget;
  j["look_around_time"] = log.look_around_time;
  j["time_used"] = log.time_used;
  j["distance"] = log.distance;
  j["returned_home"] = log.returned_home;
  j["end_reason"] = log.end_reason;
  j["planner_restarts_waited"] = log.planner_restarts_waited;
  j["observations"] = nlohmann::json::array();
  for (const auto& o : log.observations)
    j["observations"].push_back(
        {{"object_id", o.object_id}, {"result", o.result}, {"time", o.time}, {"where", poseJson(o.where)}});
  const SecondLooks again = secondLooks(log);
  j["second_looks"] = {
      {"taken", again.taken}, {"identified", again.identified}, {"rejected", again.rejected}, {"failed", again.failed}};
  j["identified"] = countResults(log, "identified");
  j["rejected"] = countResults(log, "rejected");
  j["failed"] = countResults(log, "failed");
  j["candidates"] = nlohmann::json::array();
  for (const auto& c : log.candidates)
    j["candidates"].push_back(
        {{"id", c.id}, {"label", c.label}, {"x", c.position.x}, {"y", c.position.y}, {"z", c.position.z}});
  j["plans"] = nlohmann::json::array();
  for (const auto& p : log.plans)
    j["plans"].push_back({{"time", p.time},
                          {"budget_left", p.budget_left},
                          {"viewpoints", p.viewpoints},
                          {"candidates_open", p.candidates_open},
                          {"mission_time", p.mission_time},
                          {"expected_reward", p.expected_reward},
                          {"call_seconds", p.call_seconds},
                          {"status", p.status},
                          {"solver", p.solver},
                          {"message", p.message}});
  j["legs"] = nlohmann::json::array();
  for (const auto& l : log.legs) {
    const bool k = known(l);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double planned = k ? plannedTotal(l) : nan, error = k ? executedTotal(l) - planned : nan;
    j["legs"].push_back(
        {{"object_id", l.object_id},
         {"home", l.object_id.empty()},
         {"plan", l.plan},
         {"start", l.start},
         {"reached", l.reached},
         {"distance", l.distance},
         {"replan", l.replan},
         {"planned", {{"drive", num(l.planned_drive)}, {"observe", num(l.planned_observe)}, {"total", num(planned)}}},
         {"executed", {{"drive", l.drive}, {"observe", l.observe}, {"total", executedTotal(l)}}},
         {"error", num(error)},
         {"error_percent", k && planned > 0 ? num(percent(error, planned)) : nlohmann::json(nullptr)}});
  }
  const MissionTiming t = missionTiming(log);
  j["timing"] = {{"planned", t.planned},
                 {"executed", t.executed},
                 {"compared", t.compared},
                 {"error", t.error},
                 {"error_percent", t.error_percent},
                 {"legs_unknown", t.legs_unknown},
                 {"unknown_executed", t.unknown_executed},
                 {"replan", t.replan},
                 {"other", t.other},
                 {"drive", {{"planned", t.drive_planned}, {"executed", t.drive_executed}}},
                 {"observe", {{"planned", t.observe_planned}, {"executed", t.observe_executed}}},
                 {"within_budget", t.within_budget}};
  j["trajectory"] = nlohmann::json::array();
  for (const auto& p : log.trajectory) j["trajectory"].push_back({p.x, p.y});
  if (world) {
    j["truth"] = truthJson(matchTruth(log, *world));
  }
  return j;
}

namespace {

// The legs table and the mission's planned-vs-executed lines (nothing without legs).
void appendLegTable(std::ostringstream& s, const MissionLog& log) {
  if (!log.legs.empty()) {
    const MissionTiming t = missionTiming(log);
    s << "\nplanned vs executed time (" << log.legs.size() << " legs; error = executed - planned):\n";
    s << "     t [s]  leg              m driven  replan  drive plan  exec  observe plan  exec   total plan  exec    "
         "error [s]      [%]\n";
    for (const auto& l : log.legs) {
      const bool k = known(l);
      const double planned = plannedTotal(l), error = executedTotal(l) - planned;
      s << std::setw(10) << l.start << "  " << std::left << std::setw(16)
        << (l.object_id.empty() ? "(home)" : l.object_id) << std::right << std::setw(9) << l.distance << std::setw(8)
        << l.replan;
      if (k)
        s << std::setw(12) << l.planned_drive;
      else
        s << std::setw(12) << "?";
      s << std::setw(6) << l.drive << std::setw(14) << l.planned_observe << std::setw(6) << l.observe;
      if (k)
        s << std::setw(13) << planned << std::setw(6) << executedTotal(l) << std::setw(13) << signedFixed(error, 1)
          << std::setw(9) << (planned > 0 ? signedFixed(percent(error, planned), 1) : std::string("-"));
      else
        s << std::setw(13) << "?" << std::setw(6) << executedTotal(l) << std::setw(13) << "?" << std::setw(9) << "?";
      s << (l.reached ? "" : "  not reached") << "\n";
    }
    s << "mission time   planned " << t.planned << " s, executed " << t.executed << " s";
    if (t.legs_unknown)
      s << " (" << t.compared << " s without the " << t.legs_unknown << " leg(s) with no planned time)";
    s << ": error " << signedFixed(t.error, 1) << " s (" << signedFixed(t.error_percent, 1) << "%); "
      << (t.within_budget ? "within" : "OVER") << " the " << log.budget << " s budget";
    if (!t.within_budget) s << " by " << log.time_used - log.budget << " s";
    s << "\n";
    s << "  error from   drives " << signedFixed(t.drive_executed - t.drive_planned, 1) << " s (" << t.drive_executed
      << " of " << t.drive_planned << "), observations " << signedFixed(t.observe_executed - t.observe_planned, 1)
      << " s (" << t.observe_executed << " of " << t.observe_planned << "), replanning " << signedFixed(t.replan, 1)
      << " s, other " << signedFixed(t.other, 1) << " s\n";
    if (t.legs_unknown)
      s << "  ? = no planned time: the drive home is planned only when the last plan followed had one viewpoint left\n";
  }
}

// The comparison with the simulator's truth.
void appendTruth(std::ostringstream& s, const MissionLog& log, const SimWorld& world) {
  s << "\ntruth (" << world.objects.size() << " objects):\n";
  s << "  object          role    candidate        error [m]  result\n";
  int targets = 0, found = 0, decoys_ok = 0, decoys = 0;
  for (const TruthRow& r : matchTruth(log, world)) {
    s << "  " << std::left << std::setw(16) << r.object_id << std::setw(8) << (r.decoy ? "decoy" : "target")
      << std::setw(17) << (r.candidate.empty() ? "-" : r.candidate) << std::right << std::setprecision(2)
      << std::setw(9) << (r.candidate.empty() ? 0.0 : r.error) << std::setprecision(1) << "  " << r.result << "\n";
    if (r.decoy)
      ++decoys, decoys_ok += r.result != "identified";
    else
      ++targets, found += r.result == "identified";
  }
  s << "targets identified " << found << "/" << targets << "; decoys not identified " << decoys_ok << "/" << decoys
    << "\n";
}

}  // namespace

std::string formatMissionReport(const MissionLog& log, const SimWorld* world) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1);
  s << "=== Mission report: " << log.world << " ===\n";
  const int identified = countResults(log, "identified"), rejected = countResults(log, "rejected"),
            failed = countResults(log, "failed");
  s << "time used      " << log.time_used << " s of a " << log.budget << " s budget ("
    << (log.budget > 0 ? 100 * log.time_used / log.budget : 0) << "%), plus " << log.look_around_time
    << " s looking around first\n";
  s << "driven         " << log.distance << " m, " << (log.returned_home ? "back home" : "NOT back home") << " ("
    << log.end_reason << ")\n";
  s << "candidates     " << log.candidates.size() << " proposed; " << log.observations.size()
    << " observed: " << identified << " identified, " << rejected << " rejected, " << failed << " failed\n";
  const SecondLooks again = secondLooks(log);
  s << "second looks   " << again.taken << " (at objects a look had missed): " << again.identified << " identified, "
    << again.rejected << " rejected, " << again.failed << " failed\n";
  if (log.planner_restarts_waited)
    s << "planner        waited " << log.planner_restarts_waited << " time(s) for plan_search to come back\n";
  s << "\nplans (" << log.plans.size() << "):\n";
  s << "     t [s]  budget left  open  viewpoints  planned [s]  call [s]  status\n";
  for (const auto& p : log.plans)
    s << std::setw(10) << p.time << std::setw(13) << p.budget_left << std::setw(6) << p.candidates_open << std::setw(12)
      << p.viewpoints << std::setw(13) << p.mission_time << std::setprecision(3) << std::setw(10) << p.call_seconds
      << std::setprecision(1) << "  " << p.status
      << (p.message.empty() || p.message == "optimal" ? "" : " (" + p.message + ")") << "\n";
  appendLegTable(s, log);
  s << "\nobservations:\n";
  for (const auto& o : log.observations)
    s << std::setw(10) << o.time << "  " << std::left << std::setw(16) << o.object_id << std::right << o.result << "\n";
  if (world) appendTruth(s, log, *world);
  return s.str();
}

namespace {

// drawMission's picture for one or more robots: `log` gives the candidates and their results,
// `paths` the trajectories, viewpoints and starts, each in its colour. One path: the picture of
// one robot (legend "observed from", "driven path"); more: a legend line per robot.
cv::Mat drawLogs(const OccupancyGrid& grid, const MissionLog& log, const std::vector<const MissionLog*>& paths,
                 const std::vector<cv::Scalar>& colours, const SimWorld* world, const std::string& caption) {
  // Crop to the known part of the map, scale to about 900 px.
  int x0 = grid.width, y0 = grid.height, x1 = -1, y1 = -1;
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      if (grid.at(x, y) >= 0) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) x0 = 0, y0 = 0, x1 = std::max(0, grid.width - 1), y1 = std::max(0, grid.height - 1);
  x0 = std::max(0, x0 - 5), y0 = std::max(0, y0 - 5), x1 = std::min(grid.width - 1, x1 + 5),
  y1 = std::min(grid.height - 1, y1 + 5);
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  const double scale = std::max(1.0, 900.0 / std::max(w, h));
  const int legend = 150;
  cv::Mat img(static_cast<int>(h * scale), static_cast<int>(w * scale) + legend, CV_8UC3, cv::Scalar(255, 255, 255));
  drawGridCells(img, grid, x0, y0, x1, y1, scale);
  const double cy = std::cos(grid.origin.yaw), sy = std::sin(grid.origin.yaw);
  auto toPx = [&](double wx, double wy) {
    const double gx = (cy * (wx - grid.origin.x) + sy * (wy - grid.origin.y)) / grid.resolution;
    const double gy = (-sy * (wx - grid.origin.x) + cy * (wy - grid.origin.y)) / grid.resolution;
    return cv::Point(static_cast<int>((gx - x0) * scale), static_cast<int>((y1 + 1 - gy) * scale));
  };
  const int r = std::max(4, static_cast<int>(0.15 / grid.resolution * scale));
  const cv::Scalar green(40, 170, 40), red(40, 40, 220), orange(0, 140, 255), purple(160, 40, 160), black(0, 0, 0);
  for (std::size_t k = 0; k < paths.size(); ++k)
    for (std::size_t i = 1; i < paths[k]->trajectory.size(); ++i)
      cv::line(img, toPx(paths[k]->trajectory[i - 1].x, paths[k]->trajectory[i - 1].y),
               toPx(paths[k]->trajectory[i].x, paths[k]->trajectory[i].y), colours[k], 2, cv::LINE_AA);
  if (world)
    for (const auto& o : world->objects) {
      const cv::Point p = toPx(o.position.x, o.position.y);
      if (o.decoy) {
        const std::vector<cv::Point> dia{p + cv::Point(0, -r), p + cv::Point(r, 0), p + cv::Point(0, r),
                                         p + cv::Point(-r, 0)};
        cv::fillConvexPoly(img, dia, orange, cv::LINE_AA);
      } else {
        cv::rectangle(img, cv::Rect(p.x - r, p.y - r, 2 * r, 2 * r), red, cv::FILLED);
      }
      cv::putText(img, o.id, p + cv::Point(r + 2, -r), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
    }
  for (const auto& c : log.candidates) {
    const cv::Point p = toPx(c.position.x, c.position.y);
    cv::circle(img, p, r / 2 + 1, purple, 2, cv::LINE_AA);
    const std::string res = lastResult(log, c.id);
    if (res == "identified") cv::circle(img, p, r + 5, green, 3, cv::LINE_AA);
    if (res == "rejected") {
      cv::line(img, p + cv::Point(-r - 3, -r - 3), p + cv::Point(r + 3, r + 3), black, 2, cv::LINE_AA);
      cv::line(img, p + cv::Point(-r - 3, r + 3), p + cv::Point(r + 3, -r - 3), black, 2, cv::LINE_AA);
    }
  }
  for (std::size_t k = 0; k < paths.size(); ++k)
    for (const auto& o : paths[k]->observations)
      cv::drawMarker(img, toPx(o.where.x, o.where.y), colours[k], cv::MARKER_TRIANGLE_UP, 2 * r, 2);
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const cv::Point p = toPx(paths[k]->start.x, paths[k]->start.y);
    cv::circle(img, p, r + 2, green, cv::FILLED, cv::LINE_AA);
    if (paths.size() > 1) cv::circle(img, p, r + 4, colours[k], 2, cv::LINE_AA);
  }
  // Legend.
  const int lx = img.cols - legend + 8;
  int ly = 20;
  auto entry = [&](const std::string& text, const cv::Scalar& c, int kind) {
    const cv::Point p(lx + 6, ly - 4);
    if (kind == 0) cv::rectangle(img, cv::Rect(p.x - 5, p.y - 5, 10, 10), c, cv::FILLED);
    if (kind == 1)
      cv::fillConvexPoly(
          img,
          std::vector<cv::Point>{p + cv::Point(0, -6), p + cv::Point(6, 0), p + cv::Point(0, 6), p + cv::Point(-6, 0)},
          c);
    if (kind == 2) cv::circle(img, p, 4, c, 2);
    if (kind == 3) cv::circle(img, p, 7, c, 3);
    if (kind == 4) cv::line(img, p - cv::Point(6, 0), p + cv::Point(6, 0), c, 2);
    if (kind == 5) cv::circle(img, p, 6, c, cv::FILLED);
    if (kind == 6) cv::drawMarker(img, p, c, cv::MARKER_TRIANGLE_UP, 12, 2);
    if (kind == 7) cv::drawMarker(img, p, c, cv::MARKER_TILTED_CROSS, 12, 2);
    cv::putText(img, text, cv::Point(lx + 18, ly), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
    ly += 20;
  };
  entry("target (true)", red, 0);
  entry("decoy (true)", orange, 1);
  entry("candidate", purple, 2);
  entry("identified", green, 3);
  entry("rejected", black, 7);
  if (paths.size() == 1) {
    entry("observed from", colours[0], 6);
    entry("driven path", colours[0], 4);
  } else {
    entry("observed from", black, 6);
    for (std::size_t k = 0; k < paths.size(); ++k) entry("path " + paths[k]->robot_id, colours[k], 4);
  }
  entry("start / home", green, 5);
  cv::putText(img, caption, cv::Point(lx, ly + 10), cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  return img;
}

}  // namespace

cv::Scalar robotColour(std::size_t k) {
  static const cv::Scalar palette[] = {{200, 90, 20},  {170, 150, 0}, {30, 80, 150},
                                       {180, 60, 230}, {90, 90, 90},  {0, 120, 120}};
  return palette[k % (sizeof(palette) / sizeof(palette[0]))];
}

cv::Mat drawMission(const OccupancyGrid& grid, const MissionLog& log, const SimWorld* world) {
  std::ostringstream t;
  t << std::fixed << std::setprecision(0) << log.time_used << " / " << log.budget << " s";
  return drawLogs(grid, log, {&log}, {robotColour(0)}, world, t.str());
}

cv::Mat drawTeamMission(const OccupancyGrid& grid, const TeamMission& team, const SimWorld* world) {
  const MissionLog merged = mergeTeamLog(team);
  std::vector<const MissionLog*> paths;
  std::vector<cv::Scalar> colours;
  for (std::size_t k = 0; k < team.robots.size(); ++k)
    paths.push_back(&team.robots[k]), colours.push_back(robotColour(k));
  std::ostringstream t;
  t << std::fixed << std::setprecision(0) << "makespan " << teamSummary(team).makespan << " s";
  return drawLogs(grid, merged, paths, colours, world, t.str());
}

namespace {

// j[key] as T, or `fallback` when absent or null; another type throws InputError naming the key.
template <typename T>
T field(const nlohmann::json& j, const char* key, T fallback) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return fallback;
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(std::string("mission JSON: field '") + key + "' has the wrong type (" + it->type_name() + ")");
  }
}

const nlohmann::json& sub(const nlohmann::json& j, const char* key) {
  static const nlohmann::json empty = nlohmann::json::object();
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? empty : *it;
}

const nlohmann::json& list(const nlohmann::json& j, const char* key) {
  static const nlohmann::json empty = nlohmann::json::array();
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return empty;
  if (!it->is_array()) throw InputError(std::string("mission JSON: field '") + key + "' is not a list");
  return *it;
}

Pose2D poseFrom(const nlohmann::json& j) { return {field(j, "x", 0.0), field(j, "y", 0.0), field(j, "yaw", 0.0)}; }

}  // namespace

MissionLog missionFromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("mission JSON: not an object");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MissionLog log;
  log.world = field<std::string>(j, "world", "");
  log.robot_id = field<std::string>(j, "robot_id", "");
  log.start_time = field(j, "start_time", 0.0);
  log.start = poseFrom(sub(j, "start"));
  log.budget = field(j, "budget", 0.0);
  log.look_around_time = field(j, "look_around_time", 0.0);
  log.time_used = field(j, "time_used", 0.0);
  log.distance = field(j, "distance", 0.0);
  log.returned_home = field(j, "returned_home", false);
  log.end_reason = field<std::string>(j, "end_reason", "");
  log.planner_restarts_waited = field(j, "planner_restarts_waited", 0);
  for (const auto& p : list(j, "trajectory")) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError("mission JSON: field 'trajectory' holds a point that is not [x, y]");
    log.trajectory.push_back({p[0].get<double>(), p[1].get<double>(), 0.0});
  }
  for (const auto& c : list(j, "candidates"))
    log.candidates.push_back({field<std::string>(c, "id", ""),
                              field<std::string>(c, "label", ""),
                              {field(c, "x", 0.0), field(c, "y", 0.0), field(c, "z", 0.0)}});
  for (const auto& o : list(j, "observations"))
    log.observations.push_back({field<std::string>(o, "object_id", ""), field<std::string>(o, "result", ""),
                                field(o, "time", 0.0), poseFrom(sub(o, "where"))});
  for (const auto& p : list(j, "plans")) {
    MissionLog::PlanRecord r;
    r.time = field(p, "time", 0.0);
    r.budget_left = field(p, "budget_left", 0.0);
    r.viewpoints = field(p, "viewpoints", 0);
    r.candidates_open = field(p, "candidates_open", 0);
    r.mission_time = field(p, "mission_time", 0.0);
    r.expected_reward = field(p, "expected_reward", 0.0);
    r.call_seconds = field(p, "call_seconds", 0.0);
    r.status = field<std::string>(p, "status", "");
    r.solver = field<std::string>(p, "solver", "");
    r.message = field<std::string>(p, "message", "");
    log.plans.push_back(r);
  }
  for (const auto& l : list(j, "legs")) {
    MissionLog::Leg leg;
    leg.object_id = field<std::string>(l, "object_id", "");
    leg.plan = field(l, "plan", -1);
    leg.start = field(l, "start", 0.0);
    leg.replan = field(l, "replan", 0.0);
    leg.planned_drive = field(sub(l, "planned"), "drive", nan);
    leg.planned_observe = field(sub(l, "planned"), "observe", nan);
    leg.drive = field(sub(l, "executed"), "drive", 0.0);
    leg.observe = field(sub(l, "executed"), "observe", 0.0);
    leg.distance = field(l, "distance", 0.0);
    leg.reached = field(l, "reached", true);
    log.legs.push_back(leg);
  }
  return log;
}

MissionLog mergeTeamLog(const TeamMission& team) {
  MissionLog m;
  double t0 = std::numeric_limits<double>::infinity();
  bool timed = !team.robots.empty();
  for (const auto& r : team.robots) timed = timed && r.start_time > 0, t0 = std::min(t0, r.start_time);
  std::set<std::string> ids;
  for (const auto& r : team.robots) {
    if (m.world.empty()) m.world = r.world;
    for (const auto& c : r.candidates)
      if (ids.insert(c.id).second) m.candidates.push_back(c);
    for (auto o : r.observations) {
      if (timed) o.time += r.start_time - t0;
      m.observations.push_back(o);
    }
  }
  std::stable_sort(m.observations.begin(), m.observations.end(),
                   [](const MissionLog::Observation& a, const MissionLog::Observation& b) { return a.time < b.time; });
  return m;
}

TeamSummary teamSummary(const TeamMission& team) {
  TeamSummary t;
  t.robots = static_cast<int>(team.robots.size());
  const MissionLog merged = mergeTeamLog(team);
  t.candidates = static_cast<int>(merged.candidates.size());
  std::set<std::string> looked;
  for (const auto& o : merged.observations) looked.insert(o.object_id);
  for (const auto& id : looked) {
    const std::string r = lastResult(merged, id);
    t.identified += r == "identified", t.rejected += r == "rejected", t.failed += r == "failed";
  }
  bool timed = !team.robots.empty();
  double t0 = std::numeric_limits<double>::infinity(), end = -t0;
  for (const auto& r : team.robots) timed = timed && r.start_time > 0, t0 = std::min(t0, r.start_time);
  for (const auto& r : team.robots) {
    const double e = timed ? r.start_time + r.time_used - t0 : r.time_used;
    if (e > end) end = e, t.makespan_robot = r.robot_id;
    t.distance += r.distance;
    t.all_home = t.all_home && r.returned_home;
    for (const auto& l : r.legs) t.unreached += !l.reached && !l.object_id.empty();
  }
  t.makespan = team.robots.empty() ? 0.0 : end;
  return t;
}

nlohmann::json teamToJson(const TeamMission& team, const SimWorld* world) {
  const TeamSummary t = teamSummary(team);
  nlohmann::json j;
  j["world"] = team.robots.empty() ? "" : team.robots.front().world;
  j["team"] = {{"robots", t.robots},         {"candidates", t.candidates},
               {"identified", t.identified}, {"rejected", t.rejected},
               {"failed", t.failed},         {"unreached", t.unreached},
               {"makespan", t.makespan},     {"makespan_robot", t.makespan_robot},
               {"distance", t.distance},     {"all_home", t.all_home}};
  j["missing"] = team.missing;
  j["robots"] = nlohmann::json::array();
  for (const auto& r : team.robots) j["robots"].push_back(missionToJson(r, world));
  if (world) {
    j["truth"] = truthJson(matchTruth(mergeTeamLog(team), *world));
  }
  return j;
}

std::string formatTeamReport(const TeamMission& team, const SimWorld* world) {
  const TeamSummary t = teamSummary(team);
  std::ostringstream s;
  s << std::fixed << std::setprecision(1);
  s << "=== Team mission report: " << (team.robots.empty() ? std::string("-") : team.robots.front().world) << ", "
    << t.robots + team.missing.size() << " robots ===\n";
  s << "identified     " << t.identified << " of " << t.candidates << " candidates (distinct, last look by any robot); "
    << t.rejected << " rejected, " << t.failed << " failed; " << t.unreached << " viewpoint(s) unreached\n";
  s << "makespan       " << t.makespan << " s (to the end of " << (t.makespan_robot.empty() ? "-" : t.makespan_robot)
    << "); driven " << t.distance << " m over the team; " << (t.all_home ? "all back home" : "NOT all back home")
    << "\n";
  for (const auto& id : team.missing) s << "missing        " << id << ": no report\n";
  s << "\nrobot           budget [s]  used [s]  driven [m]  seen  observed  identified  rejected  failed  unreached  "
       "home  end\n";
  for (const auto& r : team.robots) {
    int unreached = 0;
    for (const auto& l : r.legs) unreached += !l.reached && !l.object_id.empty();
    s << std::left << std::setw(16) << r.robot_id << std::right << std::setw(10) << r.budget << std::setw(10)
      << r.time_used << std::setw(12) << r.distance << std::setw(6) << r.candidates.size() << std::setw(10)
      << r.observations.size() << std::setw(12) << countResults(r, "identified") << std::setw(10)
      << countResults(r, "rejected") << std::setw(8) << countResults(r, "failed") << std::setw(11) << unreached
      << std::setw(6) << (r.returned_home ? "yes" : "no") << "  " << r.end_reason << "\n";
  }
  for (const auto& r : team.robots) {
    s << "\n--- " << r.robot_id << " ---";
    if (r.legs.empty()) s << "\nno legs\n";
    appendLegTable(s, r);
  }
  if (world) appendTruth(s, mergeTeamLog(team), *world);
  return s.str();
}

}  // namespace osp
