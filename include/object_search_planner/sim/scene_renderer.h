// An RGB-D camera by ray casting: walls are the map's occupied and unknown cells extruded to
// the wall height (walked cell by cell, one 2D traversal per image column), floor and ceiling
// are planes, objects are oriented boxes and cylinders. Enough for the colour histogram and
// SIFT front ends to see what a real camera would; nothing here pretends to be photometric.
#pragma once

#include <optional>
#include <random>

#include "object_search_planner/sim/sim_world.h"

namespace osp {

struct CameraModel {
  int width = 320;
  int height = 240;
  double hfov_deg = 60.0;
  double mount_x = 0.1;        ///< m ahead of base_link
  double mount_height = 0.3;   ///< m above the floor; the optical axis is horizontal
  double max_range = 8.0;      ///< m; farther returns get depth 0 (invalid)
  double noise_sigma = 2.0;    ///< grey levels of Gaussian noise per channel
  double depth_noise = 0.005;  ///< relative Gaussian depth noise

  double fx() const;
  double fy() const { return fx(); }
  double cx() const { return width / 2.0; }
  /// Throws InputError naming the field when a value is out of range.
  void validate() const;
  double cy() const { return height / 2.0; }
};

struct RgbdFrame {
  cv::Mat bgr;    ///< CV_8UC3
  cv::Mat depth;  ///< CV_32FC1, metres along the optical axis, 0 = no return
};

struct RayHit {
  double t = 0.0;   ///< along the (unnormalised) ray
  int object = -1;  ///< index into SimWorld::objects, -1 = walls, floor or ceiling
  cv::Vec3b colour;
};

class SceneRenderer {
 public:
  /// Cells >= occupied_value or unknown are walls.
  explicit SceneRenderer(const SimWorld& world, int occupied_value = kOccupiedValue);

  /// Renders the camera of a robot at `robot`; `rng` null = no noise.
  RgbdFrame render(const Pose2D& robot, const CameraModel& camera, std::mt19937* rng = nullptr) const;

  /// First surface along origin + t * dir, t in (0, max_t]; none beyond.
  std::optional<RayHit> cast(const Point3& origin, const Point3& dir, double max_t) const;

  /// Where the camera of a robot at `robot` is (map frame).
  static Point3 cameraPosition(const Pose2D& robot, const CameraModel& camera);

 private:
  bool wall(int cx, int cy) const;
  // First wall crossing of the horizontal ray o + t d (t in [0, max_t]); false if none.
  bool firstWall(double ox, double oy, double dx, double dy, double max_t, double& t, bool& x_face) const;
  std::optional<RayHit> hitObject(std::size_t i, const Point3& o, const Point3& d) const;
  // Wall (when found at t_wall), floor or ceiling; t is infinite for a level ray that meets nothing.
  RayHit shadeEnvironment(const Point3& o, const Point3& d, double t_wall, bool wall_found, bool x_face) const;
  // The nearest of that and the objects: shared by cast() and the per-column walls of render().
  RayHit nearestHit(const Point3& o, const Point3& d, double t_wall, bool wall_found, bool x_face) const;

  const SimWorld& world_;
  int occupied_value_;
};

}  // namespace osp
