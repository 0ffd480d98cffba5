// object_search_sim_view: what the simulated camera sees from a pose (or facing an object of a
// world), as PNG colour and 16-bit millimetre depth images, plus the camera's intrinsics.
#include "cli_main.h"

#include <cmath>
#include <iostream>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include "object_search_planner/sim/mission_report.h"
#include "object_search_planner/sim/scene_renderer.h"

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);  // errors are ours, one line
  CLI::App app{"Renders the simulated RGB-D camera of a world file."};
  std::string world_path, package_dir = ".", out = "view.png", depth_out, facing, top_view;
  double x = NAN, y = NAN, yaw = 0, distance = 1.0, bearing = NAN;
  osp::CameraModel cam;
  app.add_option("--world", world_path, "config/worlds/*.yaml")->required()->check(osp::inputFile());
  app.add_option("--package-dir", package_dir, "base of the world file's relative paths");
  auto* ox = app.add_option("--x", x, "m, with --y: inside the world's map")->check(osp::finiteIn(-1e6, 1e6));
  auto* oy = app.add_option("--y", y, "m, with --x")->check(osp::finiteIn(-1e6, 1e6));
  ox->needs(oy);
  oy->needs(ox);
  app.add_option("--yaw", yaw, "rad")->check(osp::finiteIn(-10, 10));
  app.add_option("--facing", facing,
                 "object id: look at it from --distance m, from the --bearing side (rad; default its yaw)")
      ->excludes(ox)
      ->excludes(oy);
  app.add_option("--distance", distance, "m")->check(osp::finiteIn(0, 100, true));
  app.add_option("--bearing", bearing, "rad")->check(osp::finiteIn(-10, 10));
  app.add_option("--width", cam.width, "px")->check(osp::integerIn(1, 4096));
  app.add_option("--height", cam.height, "px")->check(osp::integerIn(1, 4096));
  app.add_option("--hfov", cam.hfov_deg, "deg")->check(osp::finiteIn(1, 170, true, true));
  app.add_option("--camera-height", cam.mount_height, "m")->check(osp::finiteIn(0, 10, true));
  app.add_option("--out", out, "colour image");
  app.add_option("--depth-out", depth_out, "16-bit depth image (mm)");
  app.add_option("--top-view", top_view, "also draw the world's map and objects here");
  return osp::runCli("object_search_sim_view", app, argc, argv, [&]() -> int {
    const osp::SimWorld w = osp::readSimWorld(world_path, package_dir);
    osp::Pose2D pose = w.start;
    if (!facing.empty()) {
      const osp::SimObject* o = w.find(facing);
      if (!o) throw osp::InputError("--facing: no object '" + facing + "' in " + world_path);
      const double b = std::isnan(bearing) ? o->yaw : bearing;
      pose = {o->position.x + distance * std::cos(b), o->position.y + distance * std::sin(b), b + M_PI};
    } else if (!std::isnan(x) && !std::isnan(y)) {
      pose = {x, y, yaw};
    }
    osp::Cell cell;
    if (!w.grid.worldToCell(pose.x, pose.y, cell))
      throw osp::InputError(std::string(facing.empty() ? "--x/--y" : "--distance") + ": the camera at (" +
                            std::to_string(pose.x) + ", " + std::to_string(pose.y) + ") is outside the map of " +
                            world_path);
    const osp::SceneRenderer r(w);
    const osp::RgbdFrame f = r.render(pose, cam);
    if (!cv::imwrite(out, f.bgr)) throw osp::InputError("--out: cannot write " + out);
    if (!depth_out.empty()) {
      cv::Mat mm;
      f.depth.convertTo(mm, CV_16U, 1000.0);
      if (!cv::imwrite(depth_out, mm)) throw osp::InputError("--depth-out: cannot write " + depth_out);
    }
    if (!top_view.empty()) {
      osp::MissionLog log;
      log.world = w.name;
      log.start = pose;
      if (!cv::imwrite(top_view, osp::drawMission(w.grid, log, &w)))
        throw osp::InputError("--top-view: cannot write " + top_view);
    }
    std::cout << "pose " << pose.x << " " << pose.y << " " << pose.yaw << "  fx " << cam.fx() << " fy " << cam.fy()
              << " cx " << cam.cx() << " cy " << cam.cy() << "\n";
    return 0;
  });
}
