// Stage timings from a real SLAM map to a problem (grid load, inflation, OcTree build, viewpoint
// sampling + ray casting, travel-time matrix) for 10, 50 and 200 candidates, and the travel-time
// target: 300 viewpoints on a 2000 x 2000 grid. `bench_mapping ROOT OUT deadline` runs only the
// deadline case: 5000 candidates, max_viewpoints_total 6000, the build share (2.5 s) of a 5 s call.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sys/resource.h>

#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/mapping/viewpoint_generator.h"

using namespace osp;
using Clock = std::chrono::steady_clock;
static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// `count` candidates on traversable cells reachable from `start` (fixed seed).
static std::vector<Candidate> reachableCandidates(const ProblemBuilder& builder, const Pose2D& start, std::size_t count,
                                                  unsigned seed) {
  const OccupancyGrid& g = builder.grid();
  const auto reach = builder.planner().reachableFrom({start.x, start.y});
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(0, g.width - 1), uy(0, g.height - 1);
  std::vector<Candidate> cands;
  while (cands.size() < count) {
    const int x = ux(rng), y = uy(rng);
    double wx, wy;
    g.cellCenter(x, y, wx, wy);
    if (!builder.traversable()[static_cast<std::size_t>(y) * g.width + x] ||
        !builder.planner().isReachable(reach, {wx, wy}))
      continue;
    cands.push_back({"c" + std::to_string(cands.size()), "obj", wx, wy, 0.8, 0.9, 1.0});
  }
  return cands;
}

// The node's case of issue 25: 5000 candidates, max_viewpoints_total 6000, a 5 s call whose build
// may use half (2.5 s). Cold (a new builder: sampling and grid searches stop at the deadline) and
// warm (a replan on the kept builder, the robot elsewhere: poses and grid distances cached, so
// the travel-time matrix of 6000 viewpoints is what is left); each with and without the deadline.
static void deadlineCase(const std::string& map, ProblemBuildOptions opts, std::ofstream& csv) {
  opts.viewpoints.max_viewpoints_total = 6000;
  const OccupancyGrid g = readMapServerYaml(map);
  auto world = std::make_shared<OctomapWorld>(OctomapWorld::fromGrid(g, opts.obstacle_height, opts.octomap_resolution));
  const Pose2D start{20.65, 22.85, 0.0};
  const std::vector<Candidate> cands = reachableCandidates(ProblemBuilder(g, world, opts), start, 5000, 5000);
  auto run = [&](const ProblemBuilder& builder, const Pose2D& robot, double limit, const char* what) {
    ProblemBuildReport report;
    const auto t0 = Clock::now();
    const auto deadline = limit > 0
                              ? t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit))
                              : ProblemBuilder::Deadline::max();
    const SearchProblem p = builder.build(robot, cands, Point2{start.x, start.y}, report, nullptr, deadline);
    const double s = since(t0);
    const std::string limit_text = limit > 0 ? std::to_string(limit).substr(0, 3) + " s" : "none";
    std::printf(
        "  %s, deadline %s: %.3f s, %zu viewpoints of %zu objects (viewpoints %.3f s, grid searches %.3f s, matrix "
        "%.3f s)\n",
        what, limit_text.c_str(), s, p.numViewpoints(), p.numObjects(), report.seconds["viewpoints"],
        report.seconds["grid_searches"], report.seconds["matrix"]);
    csv << "willow_builder_" << what << "_deadline_" << limit_text << ",5000,0,0,0," << report.seconds["viewpoints"]
        << "," << report.seconds["travel_times"] << "," << p.numViewpoints() << "," << s << "\n";
  };
  std::printf("\nProblemBuilder, willow, 5000 candidates, max_viewpoints_total 6000, build deadline 2.5 s or none:\n");
  const Pose2D robot{start.x + 1.0, start.y, 0.5};
  {
    const ProblemBuilder fresh(g, world, opts);
    run(fresh, start, 2.5, "cold");
  }
  const ProblemBuilder builder(g, world, opts);
  run(builder, start, 0.0, "cold");
  run(builder, robot, 2.5, "warm");
  run(builder, robot, 0.0, "warm");
}

// Peak memory of a map's planning parts (OcTree, ProblemBuilder: masks, planning grid) per cell
// on square maps at 0.05 m with 10% of the cells occupied at random (no two walls share a voxel
// column less than this), the planner's defaults: the constants of mapMemoryBytes.
static void mapMemoryCase(const ProblemBuildOptions& opts) {
  std::printf("\n| map | cells | estimate MiB | peak RSS growth MiB |\n|---|---|---|---|\n");
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const long before = ru.ru_maxrss;  // each map is larger than the last: the peak is its own
  for (int side : {1000, 2000, 3000}) {
    OccupancyGrid g;
    g.width = g.height = side;
    g.resolution = 0.05;
    g.data.assign(static_cast<std::size_t>(side) * side, 0);
    std::mt19937 rng(side);
    std::uniform_real_distribution<double> u(0, 1);
    for (auto& c : g.data) c = u(rng) < 0.1 ? 100 : 0;
    const double estimate = mapMemoryBytes(g, opts) / (1 << 20);
    {
      auto world =
          std::make_shared<OctomapWorld>(OctomapWorld::fromGrid(g, opts.obstacle_height, opts.octomap_resolution));
      const ProblemBuilder builder(g, world, opts);
      getrusage(RUSAGE_SELF, &ru);
    }
    std::printf("| %dx%d @0.05, 10%% occupied | %d | %.0f | %.0f |\n", side, side, side * side, estimate,
                (ru.ru_maxrss - before) / 1024.0);
  }
}

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  const std::string out = argc > 2 ? argv[2] : root + "/bench/results/mapping.csv";
  std::ofstream csv(out);
  csv << "map,candidates,load_s,inflation_s,octree_s,viewpoints_s,travel_times_s,viewpoints,total_s\n";
  const std::string map = root + "/test/data/maps/willow_garage/willow-2010-02-18-0.10.yaml";
  const ProblemBuildOptions opts = readBuildOptions(root + "/config/planner.yaml");
  if (argc > 3 && std::string(argv[3]) == "map-memory") {
    mapMemoryCase(opts);
    return 0;
  }
  if (argc > 3 && std::string(argv[3]) == "deadline") {
    deadlineCase(map, opts, csv);
    return 0;
  }
  std::printf(
      "| map | candidates | load s | inflation s | OcTree s | viewpoints s | travel times s | viewpoints | total s "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (int n : {10, 50, 200}) {
    auto t0 = Clock::now();
    const OccupancyGrid g = readMapServerYaml(map);
    const double load = since(t0);
    t0 = Clock::now();
    const OctomapWorld world = OctomapWorld::fromGrid(g, opts.obstacle_height, opts.octomap_resolution);
    const double octree = since(t0);
    // Candidates on free cells reachable from a start in the main corridor (fixed seed).
    const auto mask = traversableMask(g, opts.traversability);
    const GridPlanner planner(g, mask, opts.paths);
    const Pose2D start{20.65, 22.85, 0.0};
    const auto reach = planner.reachableFrom({start.x, start.y});
    std::mt19937 rng(n);
    std::uniform_int_distribution<int> ux(0, g.width - 1), uy(0, g.height - 1);
    std::vector<Candidate> cands;
    while (static_cast<int>(cands.size()) < n) {
      const int x = ux(rng), y = uy(rng);
      double wx, wy;
      g.cellCenter(x, y, wx, wy);
      if (!mask[static_cast<std::size_t>(y) * g.width + x] || !planner.isReachable(reach, {wx, wy})) continue;
      cands.push_back({"c" + std::to_string(cands.size()), "obj", wx, wy, 0.8, 0.9, 1.0});
    }
    ProblemBuildReport report;
    t0 = Clock::now();
    const SearchProblem p = buildSearchProblem(g, world, start, cands, opts, report);
    const double total = since(t0) + load + octree;
    std::printf("| willow 566x608 @0.10 | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %zu | %.3f |\n", n, load,
                report.seconds["inflation"], octree, report.seconds["viewpoints"], report.seconds["travel_times"],
                p.numViewpoints(), total);
    csv << "willow," << n << "," << load << "," << report.seconds["inflation"] << "," << octree << ","
        << report.seconds["viewpoints"] << "," << report.seconds["travel_times"] << "," << p.numViewpoints() << ","
        << total << "\n";
  }
  // A kept ProblemBuilder: the cold build of 1000 candidates, then replans after an observation
  // (the robot elsewhere, one candidate fewer): only the robot's cell is searched again.
  {
    const OccupancyGrid g = readMapServerYaml(map);
    auto world =
        std::make_shared<OctomapWorld>(OctomapWorld::fromGrid(g, opts.obstacle_height, opts.octomap_resolution));
    const ProblemBuilder builder(g, world, opts);
    const Pose2D start{20.65, 22.85, 0.0};
    std::vector<Candidate> cands = reachableCandidates(builder, start, 1000, 1000);
    ProblemBuildReport cold;
    auto t0 = Clock::now();
    const SearchProblem p = builder.build(start, cands, Point2{start.x, start.y}, cold);
    const double cold_s = since(t0);
    std::printf(
        "\nProblemBuilder, willow, 1000 candidates (%zu viewpoints): cold build %.3f s (grid searches from %zu "
        "cells)\n",
        p.numViewpoints(), cold_s, cold.cells_searched);
    csv << "willow_builder_cold,1000,0,0,0," << cold.seconds["viewpoints"] << "," << cold.seconds["travel_times"] << ","
        << p.numViewpoints() << "," << cold_s << "\n";
    for (int k = 1; k <= 3; ++k) {
      cands.erase(cands.begin());
      const Pose2D robot{p.objects[k].viewpoints[0].pose.x, p.objects[k].viewpoints[0].pose.y, 0.3};
      ProblemBuildReport warm;
      t0 = Clock::now();
      const SearchProblem q = builder.build(robot, cands, Point2{start.x, start.y}, warm);
      const double warm_s = since(t0);
      std::printf(
          "  replan %d: %.3f s (%zu of %zu candidates cached, grid searches from %zu cells; viewpoints %.3f s, "
          "travel times %.3f s)\n",
          k, warm_s, warm.candidates_cached, cands.size(), warm.cells_searched, warm.seconds["viewpoints"],
          warm.seconds["travel_times"]);
      csv << "willow_builder_replan" << k << ",999,0,0,0," << warm.seconds["viewpoints"] << ","
          << warm.seconds["travel_times"] << "," << q.numViewpoints() << "," << warm_s << "\n";
    }
  }
  // 300 viewpoints on a 2000 x 2000 grid (0.05 m, 100 m x 100 m) with walls every 10 m, doors.
  OccupancyGrid big;
  big.width = big.height = 2000;
  big.resolution = 0.05;
  big.data.assign(2000u * 2000u, 0);
  for (int k = 200; k < 2000; k += 200)
    for (int i = 0; i < 2000; ++i) {
      const bool door = (i % 200) > 90 && (i % 200) < 110;
      if (!door)
        big.data[static_cast<std::size_t>(i) * 2000 + k] = big.data[static_cast<std::size_t>(k) * 2000 + i] = 100;
    }
  TraversabilityOptions t;
  auto t0 = Clock::now();
  const auto mask = traversableMask(big, t);
  const double infl = since(t0);
  for (double res : {0.0, 0.2}) {
    GridPathOptions o;
    o.planning_resolution = res;
    t0 = Clock::now();
    const GridPlanner planner(big, mask, o);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(1.0, 99.0);
    std::vector<Point2> pts;
    while (pts.size() < 301) {
      const Point2 p{u(rng), u(rng)};
      if (planner.cellOf(p) >= 0) pts.push_back(p);
    }
    const auto d = planner.distanceMatrix(pts);
    const double secs = since(t0);
    std::printf(
        "\n2000x2000 grid, 300 viewpoints + start, planning resolution %.2f m (factor %d): %.3f s (inflation %.3f s)\n",
        planner.planningResolution(), planner.factor(), secs, infl);
    csv << "grid2000_res" << planner.planningResolution() << ",300,0," << infl << ",0,0," << secs << ",300,"
        << secs + infl << "\n";
    (void)d;
  }
  deadlineCase(map, opts, csv);
  return 0;
}
