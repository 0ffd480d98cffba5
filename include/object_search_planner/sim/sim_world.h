// The simulated world of a mission: a map_server map (walls), the robot's start, and objects
// (targets the identifier should confirm, decoys that share a target's colour but not its
// texture). Read from config/worlds/*.yaml; ROS-free.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/mapping/occupancy_grid.h"
#include "object_search_planner/mapping/octomap_world.h"

namespace osp {

struct SimObject {
  enum class Shape { Box, Cylinder };
  std::string id;
  std::string label;   ///< the object model it looks like (config/objects/<label>.yaml)
  bool decoy = false;  ///< same colour as `label`, not its texture: must be rejected
  Shape shape = Shape::Box;
  Point3 position;                  ///< centre of the base (m, map frame): the object stands on z
  double yaw = 0.0;                 ///< rad
  Point3 size{0.3, 0.3, 0.3};       ///< box: x, y, z extents; cylinder: diameter = x, height = z
  cv::Vec3b colour{128, 128, 128};  ///< BGR, used where there is no texture (and on top faces)
  cv::Mat texture;                  ///< BGR: each vertical face of a box; a cylinder shows it from every side

  Point3 centre() const { return {position.x, position.y, position.z + size.z / 2}; }
};

struct SimWorld {
  std::string name;
  std::string map_yaml;  ///< resolved path
  OccupancyGrid grid;
  Pose2D start;
  double wall_height = 2.0;  ///< m; also the ceiling
  std::vector<SimObject> objects;

  const SimObject* find(const std::string& id) const;
};

/// Reads a world file. Relative paths (map, textures) are tried against the file's folder and
/// then `package_dir`. Throws InputError naming the field for anything malformed: unknown
/// shape, non-finite or non-positive sizes, unreadable textures, objects or the start outside
/// the map, duplicate ids.
SimWorld readSimWorld(const std::string& path, const std::string& package_dir);

}  // namespace osp
