#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "test_support.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/mapping/grid_paths.h"
#include "object_search_planner/mapping/octomap_world.h"
#include "object_search_planner/mapping/occupancy_grid.h"
#include "object_search_planner/mapping/viewpoint_generator.h"

using namespace osp;
namespace fs = std::filesystem;

namespace {

OccupancyGrid emptyGrid(int w, int h, double res = 0.1) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = res;
  g.data.assign(static_cast<std::size_t>(w) * h, 0);
  return g;
}

void setCell(OccupancyGrid& g, int x, int y, int v = 100) {
  g.data[static_cast<std::size_t>(y) * g.width + x] = static_cast<std::int8_t>(v);
}

// Two rooms split by a wall at x = 20 with a doorway at y in [9, 11].
OccupancyGrid twoRooms(bool doorway) {
  OccupancyGrid g = emptyGrid(40, 20);
  for (int y = 0; y < 20; ++y)
    if (!doorway || y < 8 || y > 12) setCell(g, 20, y);
  return g;
}

double angleBetween(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

// Random free points of a map: traversable map cells with a planning cell.
std::vector<Point2> randomFreePoints(const OccupancyGrid& g, const std::vector<std::uint8_t>& mask,
                                     const GridPlanner& planner, std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> ux(0.0, g.width * g.resolution), uy(0.0, g.height * g.resolution);
  std::vector<Point2> pts;
  for (int tries = 0; pts.size() < n && tries < 100000; ++tries) {
    const Point2 q{ux(rng), uy(rng)};
    Cell c;
    if (!g.worldToCell(q.x, q.y, c) || !mask[static_cast<std::size_t>(c.y) * g.width + c.x] || planner.cellOf(q) < 0)
      continue;
    pts.push_back(q);
  }
  return pts;
}

fs::path tempDir() {
  static const test::TempDir dir("mapping");
  return dir.path();
}

}  // namespace

TEST(MapServer, ReadsTrinaryNegateScaleAndFlipsRows) {
  const fs::path d = tempDir();
  cv::Mat img(2, 3, CV_8U);
  img.at<std::uint8_t>(0, 0) = 0;    // top-left: black = occupied
  img.at<std::uint8_t>(0, 1) = 254;  // free
  img.at<std::uint8_t>(0, 2) = 205;  // unknown grey
  img.at<std::uint8_t>(1, 0) = 254;
  img.at<std::uint8_t>(1, 1) = 254;
  img.at<std::uint8_t>(1, 2) = 160;  // p = 0.37: unknown in trinary, scaled in scale mode
  ASSERT_TRUE(cv::imwrite((d / "m.pgm").string(), img));
  std::ofstream(d / "m.yaml") << "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: "
                                 "0.65\nfree_thresh: 0.196\n";
  const OccupancyGrid g = readMapServerYaml((d / "m.yaml").string());
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.at(0, 1), 100);  // image row 0 is the top: grid row 1
  EXPECT_EQ(g.at(1, 1), 0);
  EXPECT_EQ(g.at(2, 1), -1);
  EXPECT_EQ(g.at(2, 0), -1);
  Cell c;
  ASSERT_TRUE(g.worldToCell(1.6, 2.9, c));
  EXPECT_EQ(c.x, 1);
  EXPECT_EQ(c.y, 1);
  EXPECT_FALSE(g.worldToCell(0.9, 2.1, c));

  std::ofstream(d / "s.yaml") << "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nmode: scale\n";
  const OccupancyGrid s = readMapServerYaml((d / "s.yaml").string());
  EXPECT_GT(s.at(2, 0), 0);
  EXPECT_LT(s.at(2, 0), 99);
  std::ofstream(d / "n.yaml") << "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n";
  EXPECT_EQ(readMapServerYaml((d / "n.yaml").string()).at(0, 1), 0);  // black is free when negated
}

TEST(MapServer, AbsoluteImagePathFallsBackBesideTheYamlWithAWarning) {
  // The shipped map's image is relative: no warning at every start (issue 25).
  const std::string dir = std::string(OSP_TEST_DATA_DIR) + "/maps/turtlebot3_office_real";
  std::vector<std::string> warnings;
  const OccupancyGrid shipped = readMapServerYaml(dir + "/map_office_raw.yaml", &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  // As map_saver wrote it on the robot: an absolute path of another machine.
  const fs::path d = tempDir();
  fs::copy_file(dir + "/map_office_raw.pgm", d / "map_office_raw.pgm", fs::copy_options::overwrite_existing);
  std::ofstream(d / "abs.yaml") << "image: /home/logbot/catkin_ws/src/maps/map_office_raw.pgm\nresolution: 0.05\n"
                                   "origin: [-10, -10, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const OccupancyGrid g = readMapServerYaml((d / "abs.yaml").string(), &warnings);
  EXPECT_EQ(g.data, shipped.data);
  EXPECT_EQ(g.width, 384);
  EXPECT_EQ(g.height, 384);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("does not exist"), std::string::npos);
  const OccupancyGrid w =
      readMapServerYaml(std::string(OSP_TEST_DATA_DIR) + "/maps/willow_garage/willow-2010-02-18-0.10.yaml");
  EXPECT_EQ(w.width, 566);
  EXPECT_EQ(w.height, 608);
  int free = 0, occ = 0, unknown = 0;
  for (auto v : w.data) free += v == 0, occ += v == 100, unknown += v == -1;
  EXPECT_EQ(free, 109207);  // counted from the PGM: (255 - v) / 255 < free_thresh
  EXPECT_EQ(occ, 544);      // its walls are mostly grey: unknown in trinary mode
  EXPECT_EQ(free + occ + unknown, 566 * 608);
}

TEST(MapServer, MalformedFilesNameTheField) {
  const fs::path d = tempDir();
  auto expectError = [&](const std::string& text, const std::string& needle) {
    std::ofstream(d / "bad.yaml") << text;
    EXPECT_TRUE(test::throwsInputError([&] { readMapServerYaml((d / "bad.yaml").string()); }, {needle})) << text;
  };
  cv::imwrite((d / "ok.pgm").string(), cv::Mat(2, 2, CV_8U, cv::Scalar(254)));
  expectError("resolution: 0.1\norigin: [0, 0, 0]\n", "image: missing");
  expectError("image: ok.pgm\norigin: [0, 0, 0]\n", "resolution: missing");
  expectError("image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "resolution: -1.000000 m is outside [0.001, 100]");
  expectError("image: ok.pgm\nresolution: 1e-9\norigin: [0, 0, 0]\n", "resolution: 0.000000 m is outside [0.001, 100]");
  expectError("image: ok.pgm\nresolution: 0.1\norigin: [0, 0]\n", "origin");
  expectError("image: nope.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "cannot read");
  expectError("image: /abs/nope.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "does not exist");
  expectError("image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fuzzy\n", "mode");
  expectError("image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n", "free_thresh");
  expectError("image: [ok.pgm\n", "malformed YAML");
  // A truncated image: the decoder's complaint is in the one-line error, nothing before it.
  std::ofstream(d / "cut.pgm") << "P5\n10 10\n255\nabc";
  testing::internal::CaptureStderr();
  expectError("image: cut.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "cannot read");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  // A header claiming 10^10 pixels: OpenCV throws (its pixel cap), the one-line error names the file.
  std::ofstream(d / "lie.pgm") << "P5 100000 100000 255\n" << std::string(1000, '\0');
  expectError("image: lie.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "cannot read");
  EXPECT_TRUE(test::throwsInputError(
      [&] {
        std::ofstream(d / "bad.yaml") << "image: lie.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
        readMapServerYaml((d / "bad.yaml").string());
      },
      {"lie.pgm", "OpenCV"}));
  EXPECT_THROW(readMapServerYaml("/nonexistent/map.yaml"), InputError);
}

TEST(Inflation, KeepsRobotRadiusFromObstaclesAndUnknown) {
  OccupancyGrid g = emptyGrid(21, 21, 0.1);
  setCell(g, 10, 10);
  setCell(g, 0, 0, -1);
  TraversabilityOptions o;
  o.robot_radius = 0.25;  // 2.5 cells
  const auto m = traversableMask(g, o);
  auto at = [&](int x, int y) { return m[static_cast<std::size_t>(y) * g.width + x]; };
  EXPECT_FALSE(at(10, 10));
  EXPECT_FALSE(at(12, 10));  // 2 cells away
  EXPECT_FALSE(at(12, 11));  // sqrt(5) = 2.24 cells
  EXPECT_TRUE(at(13, 10));   // 3 cells
  EXPECT_TRUE(at(12, 12));   // 2.83 cells
  EXPECT_FALSE(at(0, 0));    // unknown
  o.allow_unknown = true;
  EXPECT_TRUE(traversableMask(g, o)[0]);
}

TEST(GridPaths, ExactOctileLengthsAndDetours) {
  const OccupancyGrid g = emptyGrid(30, 30, 0.1);
  TraversabilityOptions t;
  t.robot_radius = 0.0;
  const GridPlanner planner(g, traversableMask(g, t));
  EXPECT_DOUBLE_EQ(planner.planningResolution(), 0.1);
  const std::vector<Point2> pts{{0.55, 0.55}, {1.55, 0.55}, {1.05, 1.05}, {2.05, 0.85}};
  const auto d = planner.distanceMatrix(pts);
  EXPECT_NEAR(d[0 * 4 + 1], 1.0, 1e-9);                                  // 10 straight steps
  EXPECT_NEAR(d[0 * 4 + 2], 5 * std::sqrt(2.0) * 0.1, 1e-9);             // 5 diagonal steps
  EXPECT_NEAR(d[0 * 4 + 3], 12 * 0.1 + 3 * std::sqrt(2.0) * 0.1, 1e-9);  // 15 x 3 cells: octile
  EXPECT_DOUBLE_EQ(d[1 * 4 + 0], d[0 * 4 + 1]);
  // Wall with a doorway: the path goes through the door, never shorter than the straight line.
  const OccupancyGrid rooms = twoRooms(true);
  const GridPlanner rp(rooms, traversableMask(rooms, t));
  const auto dd = rp.distanceMatrix({{0.55, 0.25}, {3.95, 0.25}});
  EXPECT_GT(dd[1], 3.4);
  EXPECT_TRUE(std::isfinite(dd[1]));
  // From (5,2) to door cell (20,8): 6 diagonal + 9 straight; door to (39,2): 6 diagonal + 13 straight...
  const double expected = (6 * std::sqrt(2.0) + 9) * 0.1 + 0.1 + (6 * std::sqrt(2.0) + 12) * 0.1;
  EXPECT_NEAR(dd[1], expected, 1e-9);
  const auto path = rp.path({0.55, 0.25}, {3.95, 0.25});
  ASSERT_GE(path.size(), 2u);
  double len = 0;
  for (std::size_t i = 1; i < path.size(); ++i) len += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  EXPECT_NEAR(len, dd[1], 1e-6);
}

TEST(GridPaths, UnreachableAcrossAFullWallAndCoarsening) {
  TraversabilityOptions t;
  t.robot_radius = 0.0;
  const OccupancyGrid rooms = twoRooms(false);
  const GridPlanner rp(rooms, traversableMask(rooms, t));
  const auto d = rp.distanceMatrix({{0.55, 0.55}, {3.55, 0.55}});
  EXPECT_FALSE(std::isfinite(d[1]));
  const auto reach = rp.reachableFrom({0.55, 0.55});
  EXPECT_TRUE(rp.isReachable(reach, {1.0, 1.0}));
  EXPECT_FALSE(rp.isReachable(reach, {3.0, 1.0}));
  // Automatic coarsening keeps the planning grid under max_planning_cells.
  const OccupancyGrid big = emptyGrid(2000, 2000, 0.05);
  GridPathOptions o;
  const GridPlanner bp(big, traversableMask(big, t), o);
  EXPECT_EQ(bp.factor(), 6);  // ceil(sqrt(4e6 / 150e3))
  EXPECT_NEAR(bp.planningResolution(), 0.3, 1e-12);
}

// issue 25: loops sized by metres / resolution hung (the snap loop at 1e-9 m per cell ran 1e18
// steps): such a resolution is refused, and the snap radius never exceeds the grid.
TEST(GridPaths, InsaneResolutionsAreRefusedAndTheSnapStaysWithinTheGrid) {
  TraversabilityOptions t;
  t.robot_radius = 0.0;
  for (double res : {1e-9, 1e-4, 1e3}) {
    const OccupancyGrid g = emptyGrid(100, 100, res);
    EXPECT_THROW(
        try { validateGrid(g); } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
          throw;
        },
        InputError)
        << res;
    EXPECT_THROW(GridPlanner(g, std::vector<std::uint8_t>(g.data.size(), 1)), InputError) << res;
  }
  // A snap radius of 1e9 cells is cut to the grid: the nearest free cell is still found.
  OccupancyGrid g = emptyGrid(20, 20, 0.1);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      if (x != 19 || y != 19) setCell(g, x, y);
  GridPathOptions o;
  o.snap_radius = 1e8;
  const GridPlanner p(g, traversableMask(g, t), o);
  EXPECT_EQ(p.cellOf({0.05, 0.05}), 19 * 20 + 19);
  // An OcTree voxel a million times finer than the map cell is refused, not sampled for hours.
  EXPECT_THROW(OctomapWorld::fromGrid(g, 1.0, 1e-7), InputError);
}

// On a planning grid coarser than the map, cell centre to cell centre can be shorter than the
// points' straight line (3.60 m for points 3.73 m apart, seen on a real map): the matrix adds
// each point's offset to its planning cell centre, so a leg is never shorter than physically
// possible, and on an open map stays within the octile factor sqrt(4 - 2 sqrt 2) = 1.0824 plus
// the two offsets.
TEST(GridPaths, LegsAreNeverShorterThanTheStraightLineOnACoarseGrid) {
  std::mt19937 rng(2024);
  TraversabilityOptions t;
  t.robot_radius = 0.0;
  const double octile = std::sqrt(4 - 2 * std::sqrt(2.0));  // max octile / Euclidean = 1.0824
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const bool cluttered = trial % 2 == 1;
    OccupancyGrid g = emptyGrid(90 + 7 * trial, 70 + 5 * trial, 0.05);
    if (cluttered) {  // 3 x 3 blocks over ~12 % of the map
      std::uniform_int_distribution<int> bx(0, g.width - 3), by(0, g.height - 3);
      const int blocks = g.width * g.height / 75;
      for (int b = 0; b < blocks; ++b) {
        const int x0 = bx(rng), y0 = by(rng);
        for (int y = y0; y < y0 + 3; ++y)
          for (int x = x0; x < x0 + 3; ++x) setCell(g, x, y);
      }
    }
    const auto mask = traversableMask(g, t);
    GridPathOptions po;
    po.planning_resolution = trial % 3 == 0 ? 0.3 : 0.25 + 0.05 * (trial % 4);  // factor 5..8
    const GridPlanner planner(g, mask, po);
    ASSERT_GE(planner.factor(), 5);
    const double res = planner.planningResolution();
    const std::vector<Point2> pts = randomFreePoints(g, mask, planner, rng, 25);
    ASSERT_GE(pts.size(), 20u);
    const auto m = planner.distanceMatrix(pts);
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(m[i * n + i], 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j || !std::isfinite(m[i * n + j])) continue;
        const double e = std::hypot(pts[i].x - pts[j].x, pts[i].y - pts[j].y);
        EXPECT_GE(m[i * n + j], e) << "trial " << trial << " " << i << " -> " << j;
        EXPECT_DOUBLE_EQ(m[i * n + j], m[j * n + i]);
        if (!cluttered) {
          EXPECT_TRUE(std::isfinite(m[i * n + j]));
          // centres: octile <= 1.0824 (e + o_i + o_j), each offset <= res / sqrt 2
          EXPECT_LE(m[i * n + j], octile * e + (1 + octile) * std::sqrt(2.0) * res + 1e-9) << "trial " << trial;
          if (e > 20 * res) {
            EXPECT_LE(m[i * n + j] / e, octile + 0.16) << "trial " << trial;
          }
        }
        ++compared;
      }
      // The drawn path of a leg starts and ends at the points themselves.
      const auto path = planner.path(pts[i], pts[(i + 1) % n]);
      if (!path.empty()) {
        EXPECT_DOUBLE_EQ(path.front().x, pts[i].x);
        EXPECT_DOUBLE_EQ(path.back().y, pts[(i + 1) % n].y);
        EXPECT_GE(path.size(), 2u);
      }
    }
  }
  EXPECT_GT(compared, 4000);
  // Two points in one planning cell: the straight line between them.
  const OccupancyGrid g = emptyGrid(60, 60, 0.05);
  GridPathOptions po;
  po.planning_resolution = 0.3;
  const GridPlanner planner(g, traversableMask(g, t), po);
  const auto d = planner.distanceMatrix({{0.31, 0.31}, {0.58, 0.41}});
  EXPECT_NEAR(d[1], std::hypot(0.27, 0.10), 1e-12);
  EXPECT_EQ(planner.path({0.31, 0.31}, {0.58, 0.41}).size(), 2u);
}

TEST(Octomap, LineOfSightThroughADoorwayButNotThroughAWall) {
  const OccupancyGrid rooms = twoRooms(true);
  const OctomapWorld world = OctomapWorld::fromGrid(rooms, 2.0, 0.05);
  const Point3 eye{1.0, 1.05, 1.0}, through_door{3.0, 1.05, 1.0}, behind_wall{3.0, 0.3, 1.0};
  EXPECT_TRUE(world.lineOfSight(eye, through_door, 0.1, true));
  EXPECT_FALSE(world.lineOfSight(eye, behind_wall, 0.1, true));
  // Above the extruded walls the view is clear.
  EXPECT_TRUE(world.lineOfSight({1.0, 0.3, 2.5}, {3.0, 0.3, 2.5}, 0.1, true));
  // An object standing against the wall stays visible: voxels within object_radius are ignored.
  EXPECT_TRUE(world.lineOfSight(eye, {1.95, 0.3, 1.0}, 0.15, true));
  // Treating unknown space as blocking: the extruded map knows no free voxels.
  EXPECT_FALSE(world.lineOfSight(eye, through_door, 0.1, false));
  OctomapWorld cloud(0.05);
  cloud.insertCloud({{3.0, 1.05, 1.0}}, eye);
  EXPECT_TRUE(cloud.lineOfSight(eye, {2.9, 1.05, 1.0}, 0.05, false));  // the ray cleared it
  EXPECT_THROW(OctomapWorld::fromFile("/nonexistent.bt"), InputError);
}

TEST(ProblemBuilder, ViewpointsAreFreeReachableVisibleAndTimesAreGridPaths) {
  const OccupancyGrid rooms = twoRooms(true);
  ProblemBuildOptions o;
  o.traversability.robot_radius = 0.1;
  o.speed = 0.5;
  o.viewpoints.min_range = 0.4;
  o.viewpoints.max_range = 1.0;
  o.viewpoints.range_step = 0.3;
  o.viewpoints.max_viewpoints_per_object = 4;
  o.octomap_resolution = 0.05;
  const OctomapWorld world = OctomapWorld::fromGrid(rooms, o.obstacle_height, o.octomap_resolution);
  const std::vector<Candidate> cands{{"a", "mug", 1.0, 1.0, 0.8, 0.9, 1.0},
                                     {"b", "box", 3.0, 0.5, 0.5, 1.0, 2.0},
                                     {"nan", "x", std::nan(""), 1.0, 0.5, 1.0, 1.0},
                                     {"outside", "x", 9.0, 1.0, 0.5, 1.0, 1.0},
                                     {"wall", "x", 2.05, 0.35, 0.5, 1.0, 1.0}};
  ProblemBuildReport report;
  std::vector<GeneratedViewpoint> gen;
  const SearchProblem p = buildSearchProblem(rooms, world, {0.5, 1.0, 0.0}, cands, o, report, &gen);
  ASSERT_EQ(p.numObjects(), 2u);
  EXPECT_EQ(p.objects[1].id, "b");
  EXPECT_DOUBLE_EQ(p.objects[1].reward, 2.0);
  ASSERT_EQ(report.skipped.size(), 3u);
  EXPECT_EQ(report.skipped[0].first, "nan");
  EXPECT_EQ(report.skipped[1].second, "outside the map");
  EXPECT_NE(report.skipped[2].second.find("obstacle"), std::string::npos);
  const auto mask = traversableMask(rooms, o.traversability);
  const GridPlanner planner(rooms, mask, o.paths);
  std::vector<Point2> pts{{0.5, 1.0}};
  for (const auto& g : gen) {
    Cell c;
    ASSERT_TRUE(rooms.worldToCell(g.viewpoint.pose.x, g.viewpoint.pose.y, c));
    EXPECT_TRUE(mask[static_cast<std::size_t>(c.y) * rooms.width + c.x]);
    EXPECT_TRUE(world.lineOfSight(g.eye, g.target, o.viewpoints.object_radius, true));
    EXPECT_GT(g.viewpoint.p_success, 0.0);
    EXPECT_LE(g.viewpoint.p_success, 1.0);
    EXPECT_NEAR(std::atan2(g.target.y - g.eye.y, g.target.x - g.eye.x), g.viewpoint.pose.yaw, 1e-9);  // faces it
    pts.push_back({g.viewpoint.pose.x, g.viewpoint.pose.y});
  }
  const auto d = planner.distanceMatrix(pts);
  // Face the next point, drive, turn to its yaw; into the end (node 0, at `end`) no final yaw.
  auto turn = [&](const SearchProblem& q, std::size_t i, std::size_t j, Point2 end) {
    if (i == j && j != 0) return 0.0;
    const Pose2D& a = q.poseOf(static_cast<int>(i));
    const Pose2D& b = q.poseOf(static_cast<int>(j));
    const Point2 to = j == 0 ? end : Point2{b.x, b.y};
    if (j == 0 && std::hypot(to.x - a.x, to.y - a.y) < 1e-9) return 0.0;
    const double bearing = std::atan2(to.y - a.y, to.x - a.x);
    return (angleBetween(a.yaw, bearing) + (j == 0 ? 0.0 : angleBetween(bearing, b.yaw))) / o.angular_speed;
  };
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j)
      EXPECT_NEAR(p.travel(i, j), d[i * pts.size() + j] / o.speed + turn(p, i, j, pts[0]), 1e-9);
  for (const auto& vp : p.objects[0].viewpoints) EXPECT_DOUBLE_EQ(vp.observe_time, o.viewpoints.observe_time);
  // The problem is solvable and its plan fits.
  SolveOptions so;
  so.budget = 60;
  const SolveResult r = DpSolver().solve(p, so);
  EXPECT_EQ(r.plan.steps.size(), 2u);
  // Mid-mission replanning: the robot elsewhere, home where it started. Row 0 is from the robot,
  // column 0 to home; everything else as before.
  ProblemBuildOptions oh = o;
  oh.home = Point2{0.5, 1.0};
  const Point2 robot{1.0, 0.4};
  const SearchProblem q = buildSearchProblem(rooms, world, {robot.x, robot.y, 0.0}, cands, oh, report);
  ASSERT_EQ(q.numNodes(), p.numNodes());
  std::vector<Point2> qpts = pts;
  qpts[0] = robot;
  const auto dq = planner.distanceMatrix(qpts);
  const std::size_t n = pts.size();
  const double robot_to_home = planner.distanceMatrix({robot, pts[0]})[1];
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double expected = j > 0 ? dq[i * n + j] : i > 0 ? d[i * n] : robot_to_home;
      EXPECT_NEAR(q.travel(i, j), expected / o.speed + turn(q, i, j, *oh.home), 1e-9) << i << " -> " << j;
    }
  oh.home = Point2{9.0, 1.0};  // outside the map
  EXPECT_THROW(buildSearchProblem(rooms, world, {robot.x, robot.y, 0.0}, cands, oh, report), InputError);
  oh.home = Point2{2.05, 0.35};  // in the wall (a snap to a free cell nearby must not hide it)
  EXPECT_THROW(buildSearchProblem(rooms, world, {robot.x, robot.y, 0.0}, cands, oh, report), InputError);
}

// Travel times model turning: leg a -> b = path / speed + (turn to face b, then to b's yaw) /
// angular_speed, only the first turn on the leg back to the end; on an open map the path is the straight line within
// the octile factor, and never shorter.
TEST(ProblemBuilder, TravelTimesAddTheTurnBetweenTheYaws) {
  const OccupancyGrid g = emptyGrid(80, 80, 0.05);  // 4 x 4 m, no obstacles
  ProblemBuildOptions o;
  o.traversability.robot_radius = 0.1;
  o.paths.planning_resolution = 0.25;
  o.speed = 0.5;
  o.angular_speed = 0.8;
  o.viewpoints.min_range = 0.5;
  o.viewpoints.max_range = 1.2;
  o.viewpoints.max_viewpoints_per_object = 3;
  o.viewpoints.min_separation_deg = 60;
  const OctomapWorld world = OctomapWorld::fromGrid(g, o.obstacle_height, o.octomap_resolution);
  const std::vector<Candidate> cands{{"a", "mug", 1.0, 1.2, 0.8, 1.0, 1.0}, {"b", "box", 3.0, 2.8, 0.5, 1.0, 1.0}};
  const Pose2D start{2.0, 0.6, 2.5};
  ProblemBuildReport report;
  const SearchProblem p = buildSearchProblem(g, world, start, cands, o, report);
  ASSERT_EQ(p.numObjects(), 2u);
  ASSERT_GE(p.numNodes(), 5u);
  const double octile = std::sqrt(4 - 2 * std::sqrt(2.0));
  const double slack = (1 + octile) * std::sqrt(2.0) * 0.25;  // two offsets to cell centres
  int turned = 0;
  for (std::size_t i = 0; i < p.numNodes(); ++i)
    for (std::size_t j = 0; j < p.numNodes(); ++j) {
      const Pose2D& a = p.poseOf(static_cast<int>(i));
      const Pose2D& b = p.poseOf(static_cast<int>(j));
      const double e = std::hypot(a.x - b.x, a.y - b.y);
      // Face b, drive, turn to b's yaw (none into the start).
      const double bearing = std::atan2(b.y - a.y, b.x - a.x);
      const double turn = i == j ? 0.0 : angleBetween(a.yaw, bearing) + (j == 0 ? 0.0 : angleBetween(bearing, b.yaw));
      if (i == j) {
        EXPECT_EQ(p.travel(i, j), 0.0);
        continue;
      }
      const double t = p.travel(i, j);
      EXPECT_GE(t, e / o.speed + turn / o.angular_speed - 1e-9) << i << " -> " << j;
      EXPECT_LE(t, (octile * e + slack) / o.speed + turn / o.angular_speed + 1e-9) << i << " -> " << j;
      EXPECT_GE(t, e / o.speed - 1e-9);
      if (j != 0) {
        EXPECT_GE(turn + 1e-12, angleBetween(a.yaw, b.yaw));  // at least the least rotation
      }
      turned += turn > 0.3;
    }
  EXPECT_GT(turned, 4);
  // Node 0's yaw is the robot's: turning it changes the legs out of the start, not those in.
  Pose2D turned_start = start;
  turned_start.yaw = std::remainder(start.yaw + 1.0, 2 * M_PI);
  const SearchProblem q = buildSearchProblem(g, world, turned_start, cands, o, report);
  ASSERT_EQ(q.numNodes(), p.numNodes());
  for (std::size_t j = 1; j < p.numNodes(); ++j) {
    const Pose2D& b = p.poseOf(static_cast<int>(j));
    const double bearing = std::atan2(b.y - start.y, b.x - start.x);
    EXPECT_NEAR(q.travel(0, j) - p.travel(0, j),
                (angleBetween(turned_start.yaw, bearing) - angleBetween(start.yaw, bearing)) / o.angular_speed, 1e-9);
    EXPECT_DOUBLE_EQ(q.travel(j, 0), p.travel(j, 0));
  }
  // With home set, the leg into home turns to face home and no further.
  ProblemBuildOptions oh = o;
  oh.home = Point2{2.0, 2.0};
  const SearchProblem h = buildSearchProblem(g, world, start, cands, oh, report);
  for (std::size_t i = 1; i < h.numNodes(); ++i) {
    const Pose2D& a = h.poseOf(static_cast<int>(i));
    const double e = std::hypot(a.x - 2.0, a.y - 2.0);
    const double face = angleBetween(a.yaw, std::atan2(2.0 - a.y, 2.0 - a.x)) / o.angular_speed;
    EXPECT_GE(h.travel(i, 0), e / o.speed + face - 1e-9);
    EXPECT_LE(h.travel(i, 0), (octile * e + slack) / o.speed + face + 1e-9);
  }
  o.angular_speed = 0.0;
  EXPECT_THROW(buildSearchProblem(g, world, start, cands, o, report), InputError);
}

// A builder kept across calls answers exactly what a fresh build answers, and a replan from a
// new robot pose searches the grid from that one cell only, reusing every candidate's poses.
TEST(ProblemBuilder, CachedBuildsEqualFreshBuildsAndReplansSearchOneCell) {
  const OccupancyGrid rooms = twoRooms(true);
  ProblemBuildOptions o;
  o.traversability.robot_radius = 0.1;
  o.viewpoints.min_range = 0.4;
  o.viewpoints.max_range = 1.0;
  o.viewpoints.range_step = 0.3;
  o.octomap_resolution = 0.05;
  auto world = std::make_shared<OctomapWorld>(OctomapWorld::fromGrid(rooms, o.obstacle_height, o.octomap_resolution));
  const std::vector<Candidate> cands{{"a", "mug", 1.0, 1.0, 0.8, 0.9, 1.0},
                                     {"b", "box", 3.0, 0.5, 0.5, 1.0, 2.0},
                                     {"c", "box", 3.2, 1.5, 0.5, 0.7, 1.0}};
  const ProblemBuilder builder(rooms, world, o);
  ProblemBuildReport first;
  const SearchProblem p1 = builder.build({0.5, 1.0, 0.0}, cands, Point2{0.5, 1.0}, first);
  EXPECT_EQ(first.candidates_cached, 0u);
  for (const Pose2D robot : {Pose2D{0.7, 1.2, 0.5}, Pose2D{2.6, 1.0, -1.0}}) {
    ProblemBuildReport again, fresh_report;
    const SearchProblem cached = builder.build(robot, cands, Point2{0.5, 1.0}, again);
    ProblemBuildOptions oh = o;
    oh.home = Point2{0.5, 1.0};
    const SearchProblem fresh = buildSearchProblem(rooms, *world, robot, cands, oh, fresh_report);
    EXPECT_EQ(again.candidates_cached, cands.size());
    EXPECT_LE(again.cells_searched, 1u) << "only the robot's new cell";
    EXPECT_GT(first.cells_searched, 10u);
    ASSERT_EQ(cached.numNodes(), fresh.numNodes());
    for (std::size_t k = 0; k < cached.travelMatrix().size(); ++k)
      EXPECT_DOUBLE_EQ(cached.travelMatrix()[k], fresh.travelMatrix()[k]) << k;
  }
  // Another OcTree (a cloud was inserted): the poses are measured again, the grid is shared.
  const ProblemBuilder other = builder.withWorld(world);
  ProblemBuildReport r;
  other.build({0.5, 1.0, 0.0}, cands, std::nullopt, r);
  EXPECT_EQ(r.candidates_cached, 0u);
  EXPECT_EQ(r.cells_searched, 0u);
}

// Above max_viewpoints_total every object keeps its best viewpoints first, and it is said.
TEST(ProblemBuilder, TheViewpointCapKeepsEveryObjectsBestFirst) {
  const OccupancyGrid g = emptyGrid(80, 80);
  ProblemBuildOptions o;
  o.traversability.robot_radius = 0.1;
  o.viewpoints.max_viewpoints_per_object = 4;
  std::vector<Candidate> cands;
  for (int k = 0; k < 5; ++k) cands.push_back({"o" + std::to_string(k), "x", 1.5 + 1.2 * k, 4.0, 0.8, 1.0, 1.0});
  const OctomapWorld world = OctomapWorld::fromGrid(g, o.obstacle_height, o.octomap_resolution);
  ProblemBuildReport all_report;
  const SearchProblem all = buildSearchProblem(g, world, {0.5, 0.5, 0.0}, cands, o, all_report);
  ASSERT_EQ(all.numViewpoints(), 20u);
  o.viewpoints.max_viewpoints_total = 7;
  ProblemBuildReport report;
  const SearchProblem capped = buildSearchProblem(g, world, {0.5, 0.5, 0.0}, cands, o, report);
  EXPECT_EQ(capped.numViewpoints(), 7u);
  EXPECT_EQ(report.viewpoints_dropped, 13u);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("max_viewpoints_total"), std::string::npos);
  ASSERT_EQ(capped.numObjects(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_GE(capped.objects[i].viewpoints.size(), 1u);
    EXPECT_LE(capped.objects[i].viewpoints.size(), 2u);
    // The best of each object survives.
    EXPECT_DOUBLE_EQ(capped.objects[i].viewpoints[0].p_success, all.objects[i].viewpoints[0].p_success);
  }
}

// A build past its deadline still answers: the start and one viewpoint measured, the rest
// skipped with the reason; with time, everything.
// Four candidates in a row on an empty 8 x 8 m map (the deadline tests).
struct RowOfFour {
  OccupancyGrid g = emptyGrid(80, 80);
  ProblemBuildOptions o;
  std::vector<Candidate> cands;
  std::shared_ptr<OctomapWorld> world;
  RowOfFour() {
    o.traversability.robot_radius = 0.1;
    for (int k = 0; k < 4; ++k) cands.push_back({"o" + std::to_string(k), "x", 1.5 + 1.5 * k, 4.0, 0.8, 1.0, 1.0});
    world = std::make_shared<OctomapWorld>(OctomapWorld::fromGrid(g, o.obstacle_height, o.octomap_resolution));
  }
};

TEST(ProblemBuilder, ADeadlineStopsSamplingAndGridSearchesWithTheBestFirst) {
  const RowOfFour scene;
  const auto& [g, o, cands, world] = scene;
  const ProblemBuilder late(g, world, o);
  ProblemBuildReport report;
  const SearchProblem p =
      late.build({0.5, 0.5, 0.0}, cands, std::nullopt, report, nullptr, std::chrono::steady_clock::now());
  ASSERT_EQ(p.numObjects(), 1u);
  EXPECT_EQ(p.numViewpoints(), 1u);
  EXPECT_EQ(report.skipped.size(), 3u);
  for (const auto& [id, why] : report.skipped) EXPECT_NE(why.find("deadline"), std::string::npos) << id << ": " << why;
  ASSERT_FALSE(report.warnings.empty());
  const ProblemBuilder in_time(g, world, o);
  ProblemBuildReport full;
  const SearchProblem q = in_time.build({0.5, 0.5, 0.0}, cands, std::nullopt, full);
  EXPECT_EQ(q.numObjects(), 4u);
  EXPECT_TRUE(full.warnings.empty());
  EXPECT_DOUBLE_EQ(p.objects[0].viewpoints[0].p_success, q.objects[0].viewpoints[0].p_success);  // its best
}

// The travel-time matrix is assembled within the deadline too (issue 25: 6000 viewpoints took
// seconds past it). Poses and grid distances cached by a first build, a build past its deadline
// stops in the assembly alone: the start, home and one viewpoint, the best of the first object,
// with the legs of the full build; a deadline never reached gives the same matrix bit for bit.
TEST(ProblemBuilder, ADeadlineStopsTheMatrixAssemblyWithTheBestFirst) {
  const RowOfFour scene;
  const auto& [g, o, cands, world] = scene;
  const ProblemBuilder builder(g, world, o);
  const Pose2D start{0.5, 0.5, 0.3};
  const Point2 home{7.0, 1.0};
  ProblemBuildReport full_report;
  const SearchProblem full = builder.build(start, cands, home, full_report);
  ASSERT_EQ(full.numObjects(), 4u);
  ASSERT_GT(full.numViewpoints(), 8u);
  EXPECT_FALSE(full_report.cut_by_deadline);
  EXPECT_TRUE(full_report.seconds.count("matrix"));

  ProblemBuildReport far_report;
  const SearchProblem far =
      builder.build(start, cands, home, far_report, nullptr, std::chrono::steady_clock::now() + std::chrono::hours(1));
  EXPECT_FALSE(far_report.cut_by_deadline);
  ASSERT_EQ(far.numNodes(), full.numNodes());
  EXPECT_EQ(far.travelMatrix(), full.travelMatrix());  // bit for bit

  ProblemBuildReport late_report;
  std::vector<GeneratedViewpoint> generated;
  const SearchProblem late =
      builder.build(start, cands, home, late_report, &generated, std::chrono::steady_clock::now());
  EXPECT_EQ(late_report.candidates_cached, cands.size()) << "sampling did not stop: the poses were cached";
  EXPECT_EQ(late_report.cells_searched, 0u) << "the grid searches did not stop: every cell was cached";
  EXPECT_TRUE(late_report.cut_by_deadline);
  ASSERT_EQ(late.numObjects(), 1u);
  ASSERT_EQ(late.numViewpoints(), 1u);
  ASSERT_EQ(generated.size(), 1u);
  EXPECT_EQ(late.objects[0].id, "o0");
  EXPECT_DOUBLE_EQ(late.objects[0].viewpoints[0].p_success, full.objects[0].viewpoints[0].p_success);
  EXPECT_EQ(late_report.viewpoints_dropped, full.numViewpoints() - 1);
  const std::string said = "travel-time matrix assembled for 1 of " + std::to_string(full.numViewpoints());
  bool found = false;
  for (const std::string& w : late_report.warnings) found = found || w.find(said) != std::string::npos;
  EXPECT_TRUE(found) << "no warning '" << said << "'";
  ASSERT_EQ(late_report.skipped.size(), 3u);
  for (const auto& [id, why] : late_report.skipped) EXPECT_NE(why.find("deadline"), std::string::npos) << id << why;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) EXPECT_EQ(late.travel(a, b), full.travel(a, b)) << a << " -> " << b;
}

// A map is held to max_memory_mb before its OcTree and masks are built (issue 26: a 10000 x 10000
// map with 10% obstacles grew the node past 7.8 GB): mapMemoryBytes counts 16 B a cell and 72 B
// a voxel the OcTree would extrude (a column per voxel column holding a blocking cell).
TEST(MapMemory, AMapBeyondMaxMemoryMbIsRefusedBeforeItsPartsAreBuilt) {
  OccupancyGrid fine = emptyGrid(10, 10, 0.05);  // 2 x 2 cells per 0.1 m voxel column
  setCell(fine, 3, 3);
  EXPECT_DOUBLE_EQ(OctomapWorld::voxelsFromGrid(fine, 2.0, 0.1), 20.0);
  setCell(fine, 2, 2);  // the same column
  EXPECT_DOUBLE_EQ(OctomapWorld::voxelsFromGrid(fine, 2.0, 0.1), 20.0);
  setCell(fine, 4, 3);  // the next one
  EXPECT_DOUBLE_EQ(OctomapWorld::voxelsFromGrid(fine, 2.0, 0.1), 40.0);
  OccupancyGrid coarse = emptyGrid(10, 10, 0.2);  // 2 x 2 columns per cell
  setCell(coarse, 5, 5);
  EXPECT_DOUBLE_EQ(OctomapWorld::voxelsFromGrid(coarse, 2.0, 0.1), 80.0);

  ProblemBuildOptions o;
  EXPECT_DOUBLE_EQ(mapMemoryBytes(fine, o), 100 * kMapBytesPerCell + 40 * kOctreeBytesPerVoxel);
  EXPECT_DOUBLE_EQ(mapMemoryBytes(fine, o, false), 100 * kMapBytesPerCell);  // an OcTree from a file
  OccupancyGrid wide = emptyGrid(400, 400);  // 160k cells: 2.4 MiB; then 10% walls: 22 MiB more
  EXPECT_NO_THROW(requireMapFitsMemory(wide, o, 3, "wide.yaml"));
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; x += 10) setCell(wide, x, y);
  EXPECT_TRUE(osp::test::throwsInputError([&] { requireMapFitsMemory(wide, o, 3, "wide.yaml"); },
                                          {"wide.yaml", "400 x 400", "max_memory_mb = 3"}));
  EXPECT_NO_THROW(requireMapFitsMemory(wide, o, kDefaultMaxMemoryMb, "wide.yaml"));
}

// Identification models: the default is the formula of viewpoint_generator.h on the view's
// geometry; any other drops in through ViewpointParams::identification.
namespace {
struct ConstantModel : IdentificationModel {
  double probability;
  explicit ConstantModel(double p) : probability(p) {}
  double successProbability(const ViewGeometry&) const override { return probability; }
};
struct NotTooCloseModel : IdentificationModel {  // nothing closer than min_range, nothing of label "box"
  double min_range;
  explicit NotTooCloseModel(double r) : min_range(r) {}
  double successProbability(const ViewGeometry& v) const override {
    return v.range < min_range || v.label == "box" ? 0.0 : 0.8;
  }
};

ProblemBuildOptions twoRoomsOptions() {
  ProblemBuildOptions o;
  o.traversability.robot_radius = 0.1;
  o.viewpoints.min_range = 0.4;
  o.viewpoints.max_range = 1.0;
  o.viewpoints.range_step = 0.3;
  o.octomap_resolution = 0.05;
  return o;
}

double rangeOf(const GeneratedViewpoint& g) {
  return std::sqrt(std::pow(g.target.x - g.eye.x, 2) + std::pow(g.target.y - g.eye.y, 2) +
                   std::pow(g.target.z - g.eye.z, 2));
}
}  // namespace

TEST(IdentificationModel, TheDefaultIsTheRangeElevationFormula) {
  const RangeElevationModel::Params params{0.9, 1.0, 0.6, true};
  const RangeElevationModel m(params);
  ViewGeometry best = viewGeometry({0, 0, 1.0}, {1.0, 0, 1.0}, 1.0, M_PI);
  EXPECT_DOUBLE_EQ(best.range, 1.0);
  EXPECT_DOUBLE_EQ(best.elevation, 0.0);
  EXPECT_DOUBLE_EQ(m.successProbability(best), 0.9);  // level, at the optimal range, score 1
  best.detection_score = 0.5;
  EXPECT_DOUBLE_EQ(m.successProbability(best), 0.45);
  best.detection_score = 1.7;  // clamped
  EXPECT_DOUBLE_EQ(m.successProbability(best), 0.9);
  EXPECT_DOUBLE_EQ(RangeElevationModel({0.9, 1.0, 0.6, false}).successProbability(ViewGeometry{best}), 0.9);
  // 45 degrees down at 1 m ground distance: range sqrt(2), cos 45.
  const ViewGeometry down = viewGeometry({0, 0, 1.0}, {1.0, 0, 0.0}, 1.0, M_PI);
  EXPECT_NEAR(down.elevation, M_PI / 4, 1e-15);
  EXPECT_NEAR(down.range, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(m.successProbability(down), 0.9 * std::exp(-std::pow(std::sqrt(2.0) - 1.0, 2) / 0.72) * std::sqrt(0.5),
              1e-15);

  // Every built viewpoint carries the default model's number for its own geometry.
  const OccupancyGrid rooms = twoRooms(true);
  const ProblemBuildOptions o = twoRoomsOptions();
  const OctomapWorld world = OctomapWorld::fromGrid(rooms, o.obstacle_height, o.octomap_resolution);
  const std::vector<Candidate> cands{{"a", "mug", 1.0, 1.0, 0.8, 0.9, 1.0}, {"b", "box", 3.0, 0.5, 0.5, 1.0, 2.0}};
  ProblemBuildReport report;
  std::vector<GeneratedViewpoint> gen;
  buildSearchProblem(rooms, world, {0.5, 1.0, 0.0}, cands, o, report, &gen);
  ASSERT_GE(gen.size(), 4u);
  const ViewpointParams& P = o.viewpoints;
  for (const GeneratedViewpoint& g : gen) {
    const double d = rangeOf(g), elevation = std::asin(std::abs(g.target.z - g.eye.z) / d);
    const double expected = P.p_max *
                            std::exp(-std::pow(d - P.optimal_range, 2) / (2 * P.range_sigma * P.range_sigma)) *
                            std::cos(elevation) * cands[g.object].score;
    EXPECT_NEAR(g.viewpoint.p_success, expected, 1e-12);
  }
}

TEST(IdentificationModel, ACustomModelDropsIn) {
  const OccupancyGrid rooms = twoRooms(true);
  ProblemBuildOptions o = twoRoomsOptions();
  const OctomapWorld world = OctomapWorld::fromGrid(rooms, o.obstacle_height, o.octomap_resolution);
  const std::vector<Candidate> cands{{"a", "mug", 1.0, 1.0, 0.8, 0.9, 1.0},
                                     {"b", "box", 3.0, 0.5, 0.5, 1.0, 2.0},
                                     {"c", "mug", 3.2, 1.5, 0.5, 0.7, 1.0}};
  o.viewpoints.identification = std::make_shared<ConstantModel>(0.5);
  ProblemBuildReport constant_report;
  std::vector<GeneratedViewpoint> constant;
  const SearchProblem p = buildSearchProblem(rooms, world, {0.5, 1.0, 0.0}, cands, o, constant_report, &constant);
  ASSERT_EQ(p.numObjects(), 3u);
  for (const SearchObject& obj : p.objects)
    for (const Viewpoint& v : obj.viewpoints) EXPECT_EQ(v.p_success, 0.5) << obj.id;
  // Probability 0 drops the viewpoint: none closer than 0.7 m, none of the box.
  o.viewpoints.identification = std::make_shared<NotTooCloseModel>(0.7);
  ProblemBuildReport report;
  std::vector<GeneratedViewpoint> far;
  const SearchProblem q = buildSearchProblem(rooms, world, {0.5, 1.0, 0.0}, cands, o, report, &far);
  ASSERT_EQ(q.numObjects(), 2u);
  EXPECT_EQ(q.objects[0].id, "a");
  EXPECT_EQ(q.objects[1].id, "c");
  ASSERT_EQ(report.skipped.size(), 1u);
  EXPECT_EQ(report.skipped[0].first, "b");
  for (const GeneratedViewpoint& g : far) {
    EXPECT_GE(rangeOf(g), 0.7 - 1e-12);
    EXPECT_EQ(g.viewpoint.p_success, 0.8);
  }
  std::size_t constant_close = 0;
  for (const GeneratedViewpoint& g : constant) constant_close += rangeOf(g) < 0.7;
  EXPECT_GT(constant_close, 0u) << "the constant model kept close viewpoints the other one must drop";
}

TEST(ViewpointSampling, RingsAroundTheCandidateAndVisibility) {
  ViewpointParams P;
  P.min_range = 0.5, P.max_range = 1.2, P.range_step = 0.35, P.angle_step_deg = 30;
  const std::vector<PoseSample> s = sampleViewPoses(2.0, 3.0, P);
  ASSERT_EQ(s.size(), 3u * 12u);  // rings 0.5, 0.85, 1.2
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_NEAR(std::hypot(s[k].x - 2.0, s[k].y - 3.0), s[k].ring, 1e-12);
    EXPECT_NEAR(angleDistance(std::atan2(s[k].y - 3.0, s[k].x - 2.0), s[k].bearing), 0.0, 1e-12);
    EXPECT_NEAR(s[k].ring, 0.5 + 0.35 * static_cast<double>(k / 12), 1e-12);
  }
  const OccupancyGrid rooms = twoRooms(false);
  const OctomapWorld world = OctomapWorld::fromGrid(rooms, 2.0, 0.05);
  P.max_elevation_deg = 60;
  EXPECT_TRUE(isVisible(world, viewGeometry({1.0, 1.0, 1.0}, {1.8, 1.0, 0.5}, 0.8, M_PI), P));
  EXPECT_FALSE(isVisible(world, viewGeometry({1.0, 1.0, 1.0}, {2.8, 1.0, 0.5}, 1.8, M_PI), P)) << "through the wall";
  EXPECT_FALSE(isVisible(world, viewGeometry({1.0, 1.0, 1.0}, {1.2, 1.0, 0.1}, 0.2, M_PI), P))
      << "steeper than 60 degrees";
}

TEST(ProblemBuilder, BadStartIsAClearError) {
  const OccupancyGrid rooms = twoRooms(true);
  const OctomapWorld world = OctomapWorld::fromGrid(rooms, 2.0, 0.1);
  ProblemBuildOptions o;
  ProblemBuildReport r;
  EXPECT_THROW(buildSearchProblem(rooms, world, {-5.0, 1.0, 0.0}, {}, o, r), InputError);
  EXPECT_THROW(buildSearchProblem(rooms, world, {2.05, 0.3, 0.0}, {}, o, r), InputError);
  EXPECT_THROW(buildSearchProblem(rooms, world, {std::nan(""), 1.0, 0.0}, {}, o, r), InputError);
  o.speed = -1;
  EXPECT_TRUE(test::throwsInputError([&] { buildSearchProblem(rooms, world, {0.5, 1.0, 0.0}, {}, o, r); }, {"speed"}));
}

TEST(PlannerParams, ReadsTheShippedConfigAndRejectsBadValues) {
  const ProblemBuildOptions o = readBuildOptions(std::string(OSP_CONFIG_DIR) + "/planner.yaml");
  EXPECT_DOUBLE_EQ(o.speed, 0.5);
  EXPECT_DOUBLE_EQ(o.angular_speed, 1.5);
  EXPECT_DOUBLE_EQ(o.viewpoints.observe_time, 3.0);
  EXPECT_EQ(o.viewpoints.max_viewpoints_per_object, 6);
  const fs::path d = tempDir();
  std::ofstream(d / "p.yaml") << "speed: -2\n";
  EXPECT_THROW(readBuildOptions((d / "p.yaml").string()), InputError);
  std::ofstream(d / "q.yaml") << "min_range: abc\n";
  EXPECT_THROW(readBuildOptions((d / "q.yaml").string()), InputError);
  std::ofstream(d / "w.yaml") << "angular_speed: 0.7\n";
  EXPECT_DOUBLE_EQ(readBuildOptions((d / "w.yaml").string()).angular_speed, 0.7);
  for (const char* bad : {"angular_speed: 0\n", "angular_speed: -1\n", "angular_speed: .inf\n"}) {
    std::ofstream(d / "w.yaml") << bad;
    EXPECT_TRUE(test::throwsInputError([&] { readBuildOptions((d / "w.yaml").string()); }, {"angular_speed"})) << bad;
  }
  const CandidatesFile c = readCandidatesFile(std::string(OSP_CONFIG_DIR) + "/candidates/office.yaml");
  EXPECT_EQ(c.candidates.size(), 6u);
  std::ofstream(d / "c.yaml") << "candidates:\n  - {id: a, x: 1, y: 1}\n  - {id: a, x: 2, y: 2}\n";
  EXPECT_THROW(readCandidatesFile((d / "c.yaml").string()), InputError);
}

TEST(ProblemBuilder, RealOfficeMapEndToEnd) {
  std::vector<std::string> warnings;
  const OccupancyGrid g =
      readMapServerYaml(std::string(OSP_TEST_DATA_DIR) + "/maps/turtlebot3_office_real/map_office_raw.yaml", &warnings);
  const ProblemBuildOptions o = readBuildOptions(std::string(OSP_CONFIG_DIR) + "/planner.yaml");
  const CandidatesFile c = readCandidatesFile(std::string(OSP_CONFIG_DIR) + "/candidates/office.yaml");
  const OctomapWorld world = OctomapWorld::fromGrid(g, o.obstacle_height, o.octomap_resolution);
  ProblemBuildReport r;
  const SearchProblem p = buildSearchProblem(g, world, c.start, c.candidates, o, r);
  EXPECT_EQ(p.numObjects(), 6u);
  EXPECT_TRUE(r.skipped.empty());
  for (std::size_t i = 1; i < p.numNodes(); ++i) {
    EXPECT_GE(p.travel(0, i) * o.speed, std::hypot(p.poseOf(i).x - c.start.x, p.poseOf(i).y - c.start.y));
    for (std::size_t j = 1; j < p.numNodes(); ++j)
      EXPECT_GE(p.travel(i, j) * o.speed, std::hypot(p.poseOf(i).x - p.poseOf(j).x, p.poseOf(i).y - p.poseOf(j).y))
          << i << " -> " << j;
  }
}
