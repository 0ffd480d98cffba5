// The nav_msgs/OccupancyGrid model (ROS-free) and the ROS map_server file format.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "object_search_planner/core/geometry.h"

namespace osp {

/// Cells with a value >= this are obstacles: map_server's default occupied_thresh 0.65 on the
/// 0..100 scale of nav_msgs/OccupancyGrid (its trinary mode writes 100).
constexpr int kOccupiedValue = 65;

/// Row-major cells, (0, 0) at `origin`, rows going up (+y of the grid frame) as in nav_msgs:
/// -1 unknown, 0 free .. 100 occupied.
struct OccupancyGrid {
  int width = 0;
  int height = 0;
  double resolution = 0.05;  ///< m per cell
  Pose2D origin;             ///< pose of cell (0, 0)'s corner in the map frame (yaw supported)
  std::vector<std::int8_t> data;

  bool inBounds(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  std::int8_t at(int cx, int cy) const { return data[static_cast<std::size_t>(cy) * width + cx]; }
  /// Map-frame point -> cell; false when outside the grid.
  bool worldToCell(double x, double y, Cell& cell) const;
  /// Centre of a cell in the map frame.
  void cellCenter(int cx, int cy, double& x, double& y) const;
};

/// Map resolutions accepted (m per cell): loops sized by metres / resolution (snapping,
/// inflation, the OcTree's sampling) stay bounded.
constexpr double kMinMapResolution = 1e-3, kMaxMapResolution = 100.0;

/// Throws InputError naming the field when the grid is inconsistent or its resolution is
/// outside [kMinMapResolution, kMaxMapResolution].
void validateGrid(const OccupancyGrid& grid);

/// Reads a map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
/// mode: trinary | scale | raw) and its PGM/PNG image. A relative image path is relative to the
/// YAML; an absolute path that does not exist falls back to the file of that name beside the
/// YAML, with a warning appended to `warnings`.
OccupancyGrid readMapServerYaml(const std::string& yaml_path, std::vector<std::string>* warnings = nullptr);

/// Cells the robot's centre may occupy: free (value in [0, occupied_value)), or unknown when
/// allow_unknown, and farther than robot_radius from every occupied cell (a distance transform).
struct TraversabilityOptions {
  double robot_radius = 0.2;  ///< m
  bool allow_unknown = false;
  int occupied_value = kOccupiedValue;  ///< cells >= this are obstacles
};
std::vector<std::uint8_t> traversableMask(const OccupancyGrid& grid, const TraversabilityOptions& options);

}  // namespace osp
