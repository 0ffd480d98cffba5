// The simulated world: world files, the ray-cast RGB-D camera (geometry checked against hand
// computations), the perception front ends on rendered frames, and the mission report.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_support.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/perception/colour_histogram.h"
#include "object_search_planner/perception/sift_identifier.h"
#include "object_search_planner/sim/map_image.h"
#include "object_search_planner/sim/mission_report.h"
#include "object_search_planner/sim/scene_renderer.h"

using namespace osp;

namespace {

const std::string kPackage = std::string(OSP_CONFIG_DIR) + "/..";
const std::string kOffice = std::string(OSP_CONFIG_DIR) + "/worlds/office.yaml";

// 10 m x 10 m free room with a one-cell wall ring, one box of known size.
SimWorld room() {
  SimWorld w;
  w.name = "room";
  w.grid.width = w.grid.height = 100;
  w.grid.resolution = 0.1;
  w.grid.data.assign(100 * 100, 0);
  for (int i = 0; i < 100; ++i)
    for (int k : {0, 99}) w.grid.data[i * 100 + k] = 100, w.grid.data[k * 100 + i] = 100;
  SimObject box;
  box.id = "b";
  box.label = "red_cup";
  box.position = {5.0, 5.0, 0.0};
  box.size = {0.4, 0.4, 1.0};
  box.colour = cv::Vec3b(0, 0, 255);
  w.objects.push_back(box);
  return w;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  static const test::TempDir dir("sim");
  return dir.write(name, text);
}

// A camera point (optical frame: x right, y down, z forward) of a robot at pose -> map frame.
Point3 cameraToMap(const Pose2D& r, const CameraModel& cam, const cv::Point3d& p) {
  const Point3 o = SceneRenderer::cameraPosition(r, cam);
  return {o.x + p.z * std::cos(r.yaw) + p.x * std::sin(r.yaw), o.y + p.z * std::sin(r.yaw) - p.x * std::cos(r.yaw),
          o.z - p.y};
}

Pose2D facing(const SimObject& o, double distance, double bearing) {
  const double x = o.position.x + distance * std::cos(bearing), y = o.position.y + distance * std::sin(bearing);
  return {x, y, std::atan2(o.position.y - y, o.position.x - x)};
}

}  // namespace

TEST(SimWorld, ReadsTheOfficeWorld) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  EXPECT_EQ(w.objects.size(), 8u);
  int decoys = 0;
  for (const auto& o : w.objects) {
    decoys += o.decoy;
    EXPECT_FALSE(o.texture.empty()) << o.id;
  }
  EXPECT_EQ(decoys, 3);
  ASSERT_NE(w.find("cup_desk"), nullptr);
  EXPECT_EQ(w.find("nothing"), nullptr);
  EXPECT_GT(w.grid.width, 0);
}

TEST(SimWorld, RejectsMalformedWorldsNamingTheField) {
  const std::string map = std::string(OSP_TEST_DATA_DIR) + "/maps/turtlebot3_office_real/map_office_raw.yaml";
  const std::string head = "map: " + map + "\nstart: {x: -0.38, y: 0.98}\nobjects:\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  - {id: a, label: red_cup, shape: cone, x: 0, y: 0}\n", "shape"},
      {"  - {id: a, label: red_cup, x: .nan, y: 0}\n", ".x"},
      {"  - {id: a, label: red_cup, x: 0, y: 0, size: [0.3, 0, 0.3]}\n", "size"},
      {"  - {id: a, label: red_cup, x: 500, y: 0}\n", "outside the map"},
      {"  - {id: a, label: red_cup, x: 0, y: 0}\n  - {id: a, label: box, x: 1, y: 0}\n", "duplicate"},
      {"  - {id: a, label: red_cup, x: 0, y: 0, texture: no_such.png}\n", "texture"},
      {"  - {id: a, label: red_cup, role: friend, x: 0, y: 0}\n", "role"},
      {"  - {label: red_cup, x: 0, y: 0}\n", "id"},
  };
  for (const auto& [body, field] : cases) {
    const std::string f = writeTemp("osp_bad_world.yaml", head + body);
    try {
      readSimWorld(f, kPackage);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(
      readSimWorld(writeTemp("osp_bad_world.yaml", "map: " + map + "\nstart: {x: 99, y: 0}\nobjects: []\n"), kPackage),
      InputError);
  EXPECT_THROW(readSimWorld("/nonexistent/world.yaml", kPackage), InputError);
}

TEST(SceneRenderer, DepthMatchesTheGeometry) {
  const SimWorld w = room();
  const SceneRenderer r(w);
  CameraModel cam;
  cam.mount_x = 0.0;
  cam.mount_height = 0.5;
  // 2 m in front of the box's near face (x = 4.8), looking along +x.
  const Pose2D robot{2.8, 5.0, 0.0};
  const RgbdFrame f = r.render(robot, cam);
  const int u = cam.width / 2, v = cam.height / 2;
  EXPECT_NEAR(f.depth.at<float>(v, u), 2.0, 0.01);
  EXPECT_EQ(f.bgr.at<cv::Vec3b>(v, u), cv::Vec3b(0, 0, 255));
  // Looking the other way the wall ring's inner face is at x = 0.1.
  const RgbdFrame back = r.render({2.8, 5.0, M_PI}, cam);
  EXPECT_NEAR(back.depth.at<float>(v, u), 2.7, 0.01);
  // The bottom row sees the floor: depth = h / tan(angle below the axis).
  const double b = (cam.height - 0.5 - cam.cy()) / cam.fy();
  EXPECT_NEAR(back.depth.at<float>(cam.height - 1, u), 0.5 / b, 0.01);
  // The box's top edge: a pixel just above its projection misses it, one just below hits it.
  const double v_top = cam.cy() - (1.0 - 0.5) / 2.0 * cam.fy();
  const auto hit_below =
      r.cast(SceneRenderer::cameraPosition(robot, cam), {1, 0, -((std::floor(v_top) + 1.5 - cam.cy()) / cam.fy())}, 10);
  const auto hit_above =
      r.cast(SceneRenderer::cameraPosition(robot, cam), {1, 0, -((std::floor(v_top) - 1.5 - cam.cy()) / cam.fy())}, 10);
  ASSERT_TRUE(hit_below && hit_above);
  EXPECT_EQ(hit_below->object, 0);
  EXPECT_EQ(hit_above->object, -1);
  // Outside max_range: depth 0.
  cam.max_range = 1.0;
  EXPECT_EQ(r.render(robot, cam).depth.at<float>(v, u), 0.0f);
  cam.width = 0;
  EXPECT_THROW(r.render(robot, cam), InputError);
  // Every out-of-range camera field is an InputError naming it.
  const std::vector<std::pair<std::function<void(CameraModel&)>, std::string>> bad = {
      {[](CameraModel& c) { c.height = 5000; }, "height"},
      {[](CameraModel& c) { c.hfov_deg = 0.5; }, "hfov"},
      {[](CameraModel& c) { c.max_range = std::nan(""); }, "max_range"},
      {[](CameraModel& c) { c.mount_height = INFINITY; }, "mount_height"},
      {[](CameraModel& c) { c.noise_sigma = -1; }, "noise"},
  };
  for (const auto& [spoil, field] : bad) {
    CameraModel c;
    spoil(c);
    try {
      c.validate();
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(SceneRenderer, CylindersAndYawedBoxes) {
  SimWorld w = room();
  w.objects[0].shape = SimObject::Shape::Cylinder;  // diameter 0.4
  w.objects[0].yaw = 0.7;
  const SceneRenderer r(w);
  const auto hit = r.cast({2.0, 5.0, 0.5}, {1, 0, 0}, 10);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 0);
  EXPECT_NEAR(hit->t, 2.8, 1e-6);
  w.objects[0].shape = SimObject::Shape::Box;
  w.objects[0].yaw = M_PI / 4;  // the corner points at the camera: 0.2 * sqrt 2 from the centre
  const SceneRenderer r2(w);
  const auto corner = r2.cast({2.0, 5.0, 0.5}, {1, 0, 0}, 10);
  ASSERT_TRUE(corner);
  EXPECT_NEAR(corner->t, 3.0 - 0.2 * std::sqrt(2.0), 1e-6);
  // Walls occlude objects behind them.
  w.grid.data[50 * 100 + 40] = 100;  // cell (40, 50): x in [4.0, 4.1]
  const SceneRenderer r3(w);
  const auto wall = r3.cast({2.0, 5.05, 0.5}, {1, 0, 0}, 10);
  ASSERT_TRUE(wall);
  EXPECT_EQ(wall->object, -1);
  EXPECT_NEAR(wall->t, 2.0, 1e-6);
}

TEST(SceneRenderer, PerceptionWorksOnRenderedFramesAndRejectsDecoys) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  const SceneRenderer r(w);
  CameraModel cam;
  cam.width = 480;
  cam.height = 360;
  std::mt19937 rng(3);
  const std::string obj = std::string(OSP_CONFIG_DIR) + "/objects/";
  auto models = readColourModels(obj + "red_cup.yaml", kPackage);
  auto green = readColourModels(obj + "green_tin.yaml", kPackage);
  models.insert(models.end(), green.begin(), green.end());
  const ColourHistogramDetector det(models);
  auto sift = [&](const std::string& label) {
    for (const auto& m : models)
      if (m.label == label) {
        std::vector<cv::Mat> imgs;
        for (const auto& p : m.identifier_images) imgs.push_back(cv::imread(p, cv::IMREAD_GRAYSCALE));
        return SiftIdentifier(imgs, SiftParams{});
      }
    throw std::runtime_error("no model " + label);
  };
  const SiftIdentifier cup = sift("red_cup"), box = sift("green_tin");
  for (const auto& o : w.objects) {
    // From 1 m, facing the first of the object's faces with a clear view, as a viewpoint would.
    Pose2D at;
    bool clear = false;
    for (int k = 0; k < 4 && !clear; ++k) {
      at = facing(o, 1.0, o.yaw + k * M_PI / 2);
      const Point3 eye = SceneRenderer::cameraPosition(at, cam), c = o.centre();
      const auto hit = r.cast(eye, {c.x - eye.x, c.y - eye.y, c.z - eye.z}, 1.0);
      clear = hit && hit->object >= 0 && w.objects[hit->object].id == o.id;
    }
    ASSERT_TRUE(clear) << o.id << ": no face in clear view";
    const RgbdFrame f = r.render(at, cam, &rng);
    const PinholeIntrinsics K{cam.fx(), cam.fy(), cam.cx(), cam.cy()};
    const auto found = det.detect(f.bgr, &f.depth, &K);
    bool located = false;
    for (const auto& d : found)
      if (d.label == o.label && d.point) {
        const Point3 p = cameraToMap(at, cam, *d.point);
        located = located || std::hypot(p.x - o.position.x, p.y - o.position.y) < 0.3;
      }
    EXPECT_TRUE(located) << o.id << ": no " << o.label << " detection within 0.3 m";
    const Identification id = (o.label == "red_cup" ? cup : box).identify(f.bgr);
    EXPECT_EQ(id.identified, !o.decoy) << o.id << ": " << id.inliers << " inliers";
    // Cylinders look the same from every side: the targets are identified from any bearing.
    if (o.shape == SimObject::Shape::Cylinder && !o.decoy)
      for (double b : {0.4, 1.9, 3.3, 4.6}) {
        const Pose2D side = facing(o, 1.1, b);
        const Point3 eye = SceneRenderer::cameraPosition(side, cam), c = o.centre();
        const auto hit = r.cast(eye, {c.x - eye.x, c.y - eye.y, c.z - eye.z}, 1.0);
        if (!hit || hit->object < 0 || w.objects[hit->object].id != o.id) continue;  // a wall in between
        EXPECT_TRUE((o.label == "red_cup" ? cup : box).identify(r.render(side, cam, &rng).bgr).identified)
            << o.id << " from " << b;
      }
  }
}

TEST(MissionReport, MatchesCandidatesToTheTruthAndWritesEverything) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  MissionLog log;
  log.world = w.name;
  log.start = w.start;
  log.budget = 100;
  log.time_used = 80;
  const SimObject& cup = *w.find("cup_desk");
  const SimObject& decoy = *w.find("decoy_red_1");
  log.candidates = {{"red_cup_0", "red_cup", {cup.position.x + 0.1, cup.position.y, 0.2}},
                    {"red_cup_1", "red_cup", {decoy.position.x, decoy.position.y - 0.2, 0.2}},
                    {"green_tin_0", "green_tin", {cup.position.x, cup.position.y, 0.2}}};  // wrong label: no match
  log.observations = {{"red_cup_0", "identified", 10, {}}, {"red_cup_1", "rejected", 20, {}}};
  log.trajectory = {w.start, {1, 1, 0}, w.start};
  const auto rows = matchTruth(log, w);
  for (const auto& row : rows) {
    if (row.object_id == "cup_desk") {
      EXPECT_EQ(row.candidate, "red_cup_0");
      EXPECT_NEAR(row.error, 0.1, 1e-9);
      EXPECT_EQ(row.result, "identified");
    } else if (row.object_id == "decoy_red_1") {
      EXPECT_EQ(row.result, "rejected");
    } else {
      EXPECT_EQ(row.result, "not proposed") << row.object_id;
    }
  }
  const auto j = missionToJson(log, &w);
  EXPECT_EQ(j["identified"], 1);
  EXPECT_EQ(j["rejected"], 1);
  EXPECT_EQ(j["truth"].size(), w.objects.size());
  EXPECT_EQ(j["trajectory"].size(), 3u);
  const std::string text = formatMissionReport(log, &w);
  EXPECT_NE(text.find("targets identified 1/5"), std::string::npos) << text;
  EXPECT_NE(text.find("decoys not identified 3/3"), std::string::npos) << text;
  const cv::Mat img = drawMission(w.grid, log, &w);
  EXPECT_GT(img.cols, 500);
  EXPECT_GT(img.rows, 500);
}

// Planned against executed time: per leg and for the mission, in the report and in mission.json.
TEST(MissionReport, ComparesPlannedAndExecutedTimes) {
  MissionLog log;
  log.world = "room";
  log.budget = 60;
  MissionLog::Leg a;  // planned 8 + 2, executed 9 + 1.5 after 0.5 s of planning
  a.object_id = "red_cup_0", a.plan = 0, a.start = 0.5, a.replan = 0.5;
  a.planned_drive = 8, a.planned_observe = 2, a.drive = 9, a.observe = 1.5, a.distance = 3.5;
  MissionLog::Leg b;  // planned 4 + 2, executed 6 + 1.25
  b.object_id = "green_tin_1", b.plan = 1, b.start = 11.5, b.replan = 0.5;
  b.planned_drive = 4, b.planned_observe = 2, b.drive = 6, b.observe = 1.25, b.distance = 1.5;
  MissionLog::Leg home;  // planned 5, executed 5.5
  home.plan = 1, home.start = 19.5, home.replan = 0.25, home.planned_drive = 5, home.drive = 5.5;
  log.legs = {a, b, home};
  log.time_used = 0.5 + 10.5 + 0.5 + 7.25 + 0.25 + 5.5 + 0.5;  // 25.0, 0.5 s outside the legs
  const double planned = 10 + 6 + 5, executed = 25, error = executed - planned,
               percent = 100 * error / planned;  // +4 s, +19.0%

  MissionTiming t = missionTiming(log);
  EXPECT_DOUBLE_EQ(t.planned, planned);
  EXPECT_DOUBLE_EQ(t.executed, executed);
  EXPECT_DOUBLE_EQ(t.error, error);
  EXPECT_NEAR(t.error_percent, percent, 1e-9);
  EXPECT_DOUBLE_EQ(t.drive_planned, 17);
  EXPECT_DOUBLE_EQ(t.drive_executed, 20.5);
  EXPECT_DOUBLE_EQ(t.observe_planned, 4);
  EXPECT_DOUBLE_EQ(t.observe_executed, 2.75);
  EXPECT_DOUBLE_EQ(t.replan, 1.25);
  EXPECT_NEAR(t.other, 0.5, 1e-9);
  EXPECT_NEAR(t.drive_executed - t.drive_planned + t.observe_executed - t.observe_planned + t.replan + t.other, t.error,
              1e-9);
  EXPECT_TRUE(t.within_budget);
  EXPECT_EQ(t.legs_unknown, 0);

  const auto j = missionToJson(log, nullptr);
  ASSERT_EQ(j["legs"].size(), 3u);
  EXPECT_EQ(j["legs"][0]["object_id"], "red_cup_0");
  EXPECT_DOUBLE_EQ(j["legs"][0]["planned"]["total"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(j["legs"][0]["executed"]["total"].get<double>(), 10.5);
  EXPECT_DOUBLE_EQ(j["legs"][0]["error"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["legs"][0]["error_percent"].get<double>(), 5);
  EXPECT_DOUBLE_EQ(j["legs"][1]["error"].get<double>(), 7.25 - 6);
  EXPECT_TRUE(j["legs"][2]["home"].get<bool>());
  EXPECT_DOUBLE_EQ(j["legs"][2]["error_percent"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(j["timing"]["planned"].get<double>(), planned);
  EXPECT_DOUBLE_EQ(j["timing"]["executed"].get<double>(), executed);
  EXPECT_DOUBLE_EQ(j["timing"]["error"].get<double>(), error);
  EXPECT_NEAR(j["timing"]["error_percent"].get<double>(), percent, 1e-9);
  EXPECT_TRUE(j["timing"]["within_budget"].get<bool>());

  std::string text = formatMissionReport(log, nullptr);
  EXPECT_NE(
      text.find("mission time   planned 21.0 s, executed 25.0 s: error +4.0 s (+19.0%); within the 60.0 s budget"),
      std::string::npos)
      << text;
  EXPECT_NE(
      text.find("drives +3.5 s (20.5 of 17.0), observations -1.2 s (2.8 of 4.0), replanning +1.2 s, other +0.5 s"),
      std::string::npos)
      << text;
  // The leg rows: planned / executed totals, error in s and %.
  EXPECT_NE(text.find("10.0  10.5         +0.5     +5.0"), std::string::npos) << text;
  EXPECT_NE(text.find("6.0   7.2         +1.2    +20.8"), std::string::npos) << text;
  EXPECT_NE(text.find("(home)"), std::string::npos) << text;

  // Over budget, and a drive home with no planned time: left out of the comparison, said so.
  log.budget = 20;
  log.legs[2].planned_drive = std::numeric_limits<double>::quiet_NaN();
  t = missionTiming(log);
  EXPECT_FALSE(t.within_budget);
  EXPECT_EQ(t.legs_unknown, 1);
  EXPECT_DOUBLE_EQ(t.planned, 16);
  EXPECT_DOUBLE_EQ(t.compared, 25 - 5.5);
  EXPECT_DOUBLE_EQ(t.error, 3.5);
  const auto j2 = missionToJson(log, nullptr);
  EXPECT_TRUE(j2["legs"][2]["planned"]["total"].is_null());
  EXPECT_TRUE(j2["legs"][2]["error"].is_null());
  EXPECT_FALSE(j2["timing"]["within_budget"].get<bool>());
  EXPECT_EQ(j2["timing"]["legs_unknown"], 1);
  text = formatMissionReport(log, nullptr);
  EXPECT_NE(text.find("executed 25.0 s (19.5 s without the 1 leg(s) with no planned time): error +3.5 s (+21.9%); OVER "
                      "the 20.0 s budget by 5.0 s"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("? = no planned time"), std::string::npos) << text;
}

// The one map rasteriser: rows going up, unknown / free / occupied greys at kOccupiedValue.
TEST(MapImage, CellsAreDrawnRowsUpWithTheThresholdOfTheMap) {
  OccupancyGrid g;
  g.width = 3, g.height = 2;
  g.data = {-1,  0, kOccupiedValue - 1, kOccupiedValue,
            100, 0};  // row 0: unknown free free; row 1: occupied occupied free
  cv::Mat img(4, 6, CV_8UC3, cv::Scalar(1, 2, 3));
  drawGridCells(img, g, 0, 0, 2, 1, 2.0);
  auto grey = [&](int cx, int cy) {  // every pixel of cell (cx, cy) has one colour: return it
    const cv::Vec3b c = img.at<cv::Vec3b>((1 - cy) * 2, cx * 2);
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) EXPECT_EQ(img.at<cv::Vec3b>((1 - cy) * 2 + dy, cx * 2 + dx), c) << cx << "," << cy;
    return c;
  };
  const cv::Vec3b unknown = grey(0, 0), free = grey(1, 0), occupied = grey(0, 1);
  EXPECT_EQ(grey(2, 0), free);
  EXPECT_EQ(grey(1, 1), occupied);
  EXPECT_EQ(grey(2, 1), free);
  EXPECT_GT(free[0], unknown[0]);
  EXPECT_GT(unknown[0], occupied[0]);
  for (const cv::Vec3b& c : {unknown, free, occupied}) EXPECT_TRUE(c[0] == c[1] && c[1] == c[2]);
  EXPECT_EQ(cv::Scalar(occupied[0], occupied[1], occupied[2]), mapCellColour(kOccupiedValue));
  // Another threshold; a window of the grid starts at the image's corner.
  cv::Mat part(2, 2, CV_8UC3, cv::Scalar(1, 2, 3));
  drawGridCells(part, g, 1, 1, 2, 1, 1.0, 101);
  EXPECT_EQ(part.at<cv::Vec3b>(0, 0), free);  // 100 < 101
  EXPECT_EQ(part.at<cv::Vec3b>(0, 1), free);
  EXPECT_EQ(part.at<cv::Vec3b>(1, 0), cv::Vec3b(1, 2, 3));  // untouched
}

TEST(MapImage, ObjectColoursAreTenDistinctCycled) {
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(objectColour(i), objectColour(i + 10));
    EXPECT_EQ(objectColour(i), objectColour(i - 10));
    for (int j = 0; j < i; ++j) EXPECT_NE(objectColour(i), objectColour(j)) << i << " " << j;
  }
}

namespace osp {
namespace {

// A second look is a look at an object an earlier look missed; the report counts what it found.
TEST(MissionReport, CountsSecondLooksAndWhatTheyFound) {
  MissionLog log;
  log.observations = {{"a", "failed", 1, {}}, {"b", "identified", 2, {}}, {"a", "identified", 3, {}},
                      {"c", "failed", 4, {}}, {"c", "failed", 5, {}},     {"c", "rejected", 6, {}}};
  const SecondLooks s = secondLooks(log);
  EXPECT_EQ(s.taken, 3);  // a once, c twice; b's only look is a first look
  EXPECT_EQ(s.identified, 1);
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(s.rejected, 1);
  const nlohmann::json j = missionToJson(log, nullptr);
  EXPECT_EQ(j["second_looks"]["taken"], 3);
  EXPECT_NE(formatMissionReport(log, nullptr).find("second looks   3"), std::string::npos);
}

}  // namespace
}  // namespace osp
