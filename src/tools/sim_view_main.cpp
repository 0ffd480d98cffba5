// object_search_sim_view: what the simulated camera sees from a pose (or facing an object of a
// world), as PNG colour and 16-bit millimetre depth images, plus the camera's intrinsics.
#include "cli_main.h"

#include <cmath>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "object_search_planner/sim/mission_report.h"
#include "object_search_planner/sim/scene_renderer.h"

int main(int argc, char** argv) {
  CLI::App app{"Renders the simulated RGB-D camera of a world file."};
  std::string world_path, package_dir = ".", out = "view.png", depth_out, facing, top_view;
  double x = NAN, y = NAN, yaw = 0, distance = 1.0, bearing = NAN;
  osp::CameraModel cam;
  app.add_option("--world", world_path, "config/worlds/*.yaml")->required();
  app.add_option("--package-dir", package_dir, "base of the world file's relative paths");
  app.add_option("--x", x);
  app.add_option("--y", y);
  app.add_option("--yaw", yaw, "rad");
  app.add_option("--facing", facing, "object id: look at it from --distance m, from the --bearing side (rad; default its yaw)");
  app.add_option("--distance", distance);
  app.add_option("--bearing", bearing);
  app.add_option("--width", cam.width);
  app.add_option("--height", cam.height);
  app.add_option("--hfov", cam.hfov_deg, "deg");
  app.add_option("--camera-height", cam.mount_height, "m");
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
      if (!cv::imwrite(top_view, osp::drawMission(w.grid, log, &w))) throw osp::InputError("--top-view: cannot write " + top_view);
    }
    std::cout << "pose " << pose.x << " " << pose.y << " " << pose.yaw << "  fx " << cam.fx() << " fy " << cam.fy() << " cx "
              << cam.cx() << " cy " << cam.cy() << "\n";
    return 0;
  });
}
