// The simulated robots, ROS-free: one robot's kinematic drive along a grid path, and the
// deterministic start poses of a team around the world's start.
#pragma once

#include <cstdint>
#include <vector>

#include "object_search_planner/core/geometry.h"
#include "object_search_planner/mapping/occupancy_grid.h"

namespace osp {

/// A kinematic robot following waypoints: it turns on the spot while the next waypoint is more
/// than 60 degrees off its heading, else heads straight for it at `speed`; after the last one it
/// turns to the goal's yaw at `angular_speed`. Not thread-safe (the node locks around it).
class KinematicDrive {
 public:
  KinematicDrive(Pose2D pose, double speed, double angular_speed)
      : pose_(pose), speed_(speed), angular_speed_(angular_speed) {}

  /// Starts a drive (replacing any drive in progress); an empty path only turns to `yaw`.
  void drive(std::vector<Point2> waypoints, double yaw);
  /// Ends the drive where the robot is (a preempted goal).
  void stop() { moving_ = false; }
  /// Moves the robot by dt seconds of its drive.
  void advance(double dt);

  const Pose2D& pose() const { return pose_; }
  bool moving() const { return moving_; }
  /// True once the last drive reached its goal pose (false while driving or after stop()).
  bool arrived() const { return arrived_; }

 private:
  Pose2D pose_;
  double speed_, angular_speed_;
  std::vector<Point2> waypoints_;
  std::size_t next_ = 0;
  double goal_yaw_ = 0;
  bool moving_ = false, arrived_ = false;
};

/// `count` start poses for a team: the first is `start`; each next one is the traversable cell
/// nearest to `start` along the grid (breadth first over 8-connected traversable cells, so every
/// robot can reach every other) that is at least `separation` m (straight line) from every pose
/// chosen before; all face start.yaw. Deterministic. Throws InputError when the start is outside
/// the grid, `count` < 1, `separation` is not finite or < 0, or the reachable free space holds
/// fewer than `count` such cells.
std::vector<Pose2D> spreadStarts(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                 const Pose2D& start, int count, double separation);

}  // namespace osp
