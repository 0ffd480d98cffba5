// object_search_make_problem: a map_server map + candidates -> problem YAML with viewpoints and
// the full grid travel-time matrix (and optionally a PNG of it).
#include "cli_main.h"

#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/io/problem_yaml.h"
#include "object_search_planner/sim/map_image.h"

namespace {

void drawProblem(const osp::OccupancyGrid& g, const osp::SearchProblem& p, const std::vector<osp::Candidate>& cands,
                 const std::vector<osp::GeneratedViewpoint>& vps, int occupied_value, const std::string& out) {
  const int scale = g.width < 400 ? 2 : 1;
  cv::Mat img(g.height * scale, g.width * scale, CV_8UC3);
  osp::drawGridCells(img, g, 0, 0, g.width - 1, g.height - 1, scale, occupied_value);
  auto px = [&](double wx, double wy) {
    osp::Cell c;
    g.worldToCell(wx, wy, c);
    return cv::Point(c.x * scale + scale / 2, (g.height - 1 - c.y) * scale + scale / 2);
  };
  for (const auto& v : vps) {
    const cv::Scalar col = osp::objectColour(v.object);
    cv::line(img, px(v.eye.x, v.eye.y), px(v.target.x, v.target.y), col * 0.5 + cv::Scalar(127, 127, 127), 1,
             cv::LINE_AA);
    cv::circle(img, px(v.viewpoint.pose.x, v.viewpoint.pose.y), 3 * scale, col, 2, cv::LINE_AA);
  }
  for (std::size_t i = 0; i < cands.size(); ++i)
    cv::drawMarker(img, px(cands[i].x, cands[i].y), osp::objectColour(static_cast<int>(i)), cv::MARKER_CROSS, 8 * scale,
                   2);
  cv::drawMarker(img, px(p.start.x, p.start.y), cv::Scalar(0, 0, 0), cv::MARKER_SQUARE, 10 * scale, 2);
  if (!cv::imwrite(out, img)) throw osp::InputError(out + ": cannot write image");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Turns a SLAM map and candidate objects into a planning problem (viewpoints + travel times)."};
  std::string map_path, cands_path, params_path, octomap_path, out_path, image_path;
  app.add_option("--map", map_path, "map_server YAML")->required()->check(osp::inputFile());
  app.add_option("--candidates", cands_path, "candidates YAML")->required()->check(osp::inputFile());
  app.add_option("--params", params_path, "planner parameters (config/planner.yaml)")->check(osp::inputFile());
  app.add_option("--octomap", octomap_path, "OcTree (.bt/.ot) for line of sight instead of the extruded map")
      ->check(osp::inputFile());
  app.add_option("--out", out_path, "problem YAML (default: stdout)");
  app.add_option("--image", image_path, "PNG of the map, candidates, viewpoints and rays");
  std::size_t max_memory_mb = osp::kDefaultCliMaxMemoryMb;
  app.add_option("--max-memory-mb", max_memory_mb,
                 "memory limit in MiB: a map whose planning parts would need more is refused (mapMemoryBytes)")
      ->check(osp::integerIn(1, 1LL << 30))
      ->capture_default_str();
  return osp::runCli("object_search_make_problem", app, argc, argv, [&]() -> int {
    std::vector<std::string> warnings;
    const osp::OccupancyGrid grid = osp::readMapServerYaml(map_path, &warnings);
    const osp::ProblemBuildOptions opts =
        params_path.empty() ? osp::ProblemBuildOptions{} : osp::readBuildOptions(params_path);
    osp::requireMapFitsMemory(grid, opts, max_memory_mb, map_path, octomap_path.empty());
    const osp::CandidatesFile cands = osp::readCandidatesFile(cands_path);
    if (cands.frame_id != "map")
      throw osp::InputError(cands_path + ": frame_id: '" + cands.frame_id +
                            "' (the CLI works in the map frame only; the node transforms with tf2)");
    const osp::OctomapWorld world =
        octomap_path.empty() ? osp::OctomapWorld::fromGrid(grid, opts.obstacle_height, opts.octomap_resolution,
                                                           opts.traversability.occupied_value)
                             : osp::OctomapWorld::fromFile(octomap_path);
    osp::ProblemBuildReport report;
    std::vector<osp::GeneratedViewpoint> vps;
    osp::SearchProblem p = osp::buildSearchProblem(grid, world, cands.start, cands.candidates, opts, report, &vps);
    p.name = cands_path.substr(cands_path.find_last_of('/') + 1);
    p.name = p.name.substr(0, p.name.find_last_of('.'));
    for (const auto& w : warnings) std::cerr << "object_search_make_problem: warning: " << w << "\n";
    for (const auto& [id, why] : report.skipped)
      std::cerr << "object_search_make_problem: skipped candidate " << id << ": " << why << "\n";
    std::cerr << "object_search_make_problem: " << p.numObjects() << " objects, " << p.numViewpoints()
              << " viewpoints (" << report.poses_sampled << " poses sampled: " << report.poses_blocked
              << " not traversable, " << report.poses_unreachable << " unreachable, " << report.poses_occluded
              << " occluded)\n";
    if (out_path.empty()) {
      osp::writeProblemYaml(p, std::cout);
    } else {
      osp::writeProblemYamlFile(p, out_path);
    }
    if (!image_path.empty())
      drawProblem(grid, p, cands.candidates, vps, opts.traversability.occupied_value, image_path);
    return 0;
  });
}
