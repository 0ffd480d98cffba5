#include "object_search_planner/sim/mission_report.h"

#include <algorithm>
#include <set>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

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

nlohmann::json missionToJson(const MissionLog& log, const SimWorld* world) {
  nlohmann::json j;
  j["world"] = log.world;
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
    j["truth"] = nlohmann::json::array();
    for (const TruthRow& r : matchTruth(log, *world))
      j["truth"].push_back({{"object_id", r.object_id},
                            {"label", r.label},
                            {"role", r.decoy ? "decoy" : "target"},
                            {"candidate", r.candidate},
                            {"error", r.error},
                            {"result", r.result}});
  }
  return j;
}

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
  s << "\nobservations:\n";
  for (const auto& o : log.observations)
    s << std::setw(10) << o.time << "  " << std::left << std::setw(16) << o.object_id << std::right << o.result << "\n";
  if (world) {
    s << "\ntruth (" << world->objects.size() << " objects):\n";
    s << "  object          role    candidate        error [m]  result\n";
    int targets = 0, found = 0, decoys_ok = 0, decoys = 0;
    for (const TruthRow& r : matchTruth(log, *world)) {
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
  return s.str();
}

cv::Mat drawMission(const OccupancyGrid& grid, const MissionLog& log, const SimWorld* world) {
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
  const cv::Scalar blue(200, 90, 20), green(40, 170, 40), red(40, 40, 220), orange(0, 140, 255), purple(160, 40, 160),
      black(0, 0, 0);
  for (std::size_t i = 1; i < log.trajectory.size(); ++i)
    cv::line(img, toPx(log.trajectory[i - 1].x, log.trajectory[i - 1].y),
             toPx(log.trajectory[i].x, log.trajectory[i].y), blue, 2, cv::LINE_AA);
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
  for (const auto& o : log.observations)
    cv::drawMarker(img, toPx(o.where.x, o.where.y), blue, cv::MARKER_TRIANGLE_UP, 2 * r, 2);
  cv::circle(img, toPx(log.start.x, log.start.y), r + 2, green, cv::FILLED, cv::LINE_AA);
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
  entry("observed from", blue, 6);
  entry("driven path", blue, 4);
  entry("start / home", green, 5);
  std::ostringstream t;
  t << std::fixed << std::setprecision(0) << log.time_used << " / " << log.budget << " s";
  cv::putText(img, t.str(), cv::Point(lx, ly + 10), cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  return img;
}

}  // namespace osp
