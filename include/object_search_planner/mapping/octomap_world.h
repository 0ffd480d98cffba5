// The 3D world used for line of sight: an octomap::OcTree built from the 2D grid extruded to
// obstacle_height (the default), read from a .bt/.ot file, or filled from point clouds with a
// sensor origin (as octomap_server does).
#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <string>

#include "object_search_planner/core/geometry.h"
#include "object_search_planner/mapping/occupancy_grid.h"

namespace osp {

class OctomapWorld {
 public:
  explicit OctomapWorld(double resolution);
  /// Every occupied grid cell (and, by default, every unknown cell bordering free space)
  /// becomes a column of occupied voxels from 0 to obstacle_height.
  static OctomapWorld fromGrid(const OccupancyGrid& grid, double obstacle_height, double resolution,
                               int occupied_value = kOccupiedValue, bool unknown_boundary_blocks = true);
  /// About how many voxels fromGrid marks, counted without building the tree (one pass over the
  /// grid): ceil(obstacle_height / resolution) per voxel column holding a blocking cell (columns
  /// taken as blocks of cells aligned with the grid). For mapMemoryBytes.
  static double voxelsFromGrid(const OccupancyGrid& grid, double obstacle_height, double resolution,
                               int occupied_value = kOccupiedValue, bool unknown_boundary_blocks = true);
  /// Reads a binary (.bt) or full (.ot) OcTree; throws InputError naming the file.
  static OctomapWorld fromFile(const std::string& path);

  /// Inserts a cloud (map frame) seen from sensor_origin: rays clear, end points occupy.
  void insertCloud(const std::vector<Point3>& points, const Point3& sensor_origin, double max_range = -1.0);

  /// True when the segment from eye to target meets no occupied voxel farther than
  /// ignore_radius from the target (the object itself); with ignore_unknown false an unknown
  /// voxel on the way blocks the view too.
  bool lineOfSight(const Point3& eye, const Point3& target, double ignore_radius, bool ignore_unknown) const;

  /// A deep copy (copies of OctomapWorld share their tree).
  OctomapWorld clone() const;

 private:
  std::shared_ptr<octomap::OcTree> tree_;
};

}  // namespace osp
