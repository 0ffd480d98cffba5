// Candidate objects -> viewpoints -> a SearchProblem with grid travel times.
//
// For each candidate, poses are sampled on rings between min_range and max_range (every
// range_step) at angle_step, facing the candidate; a pose is kept when it is traversable in the
// inflated grid, reachable from the start, sees the candidate (OcTree ray cast from the camera at
// sensor_height, voxels within object_radius of the candidate ignored) and its identification
// probability is at least min_p_success:
//
//   p_success = p_max * exp(-(d - optimal_range)^2 / (2 range_sigma^2)) * cos(elevation)
//               [* detection score when use_detection_score]
//
// with d the camera-to-candidate distance and elevation the angle of that ray above or below
// the horizontal (views steeper than max_elevation are rejected). The best poses are kept, at
// most max_viewpoints_per_object, at least min_separation apart in bearing around the candidate.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/mapping/grid_paths.h"
#include "object_search_planner/mapping/octomap_world.h"

namespace osp {

struct Candidate {
  std::string id;
  std::string label;
  double x = 0.0, y = 0.0, z = 0.0;
  double score = 1.0;   ///< detector confidence in [0, 1]
  double reward = 1.0;  ///< > 0
};

struct ViewpointParams {
  double min_range = 0.6;          ///< m
  double max_range = 2.0;          ///< m
  double range_step = 0.35;        ///< m between rings
  double angle_step_deg = 15.0;    ///< deg between poses on a ring
  double sensor_height = 1.0;      ///< m, camera above the floor
  double object_radius = 0.15;     ///< m, voxels this close to the candidate are the object
  bool ignore_unknown = true;      ///< unknown voxels do not block the view
  double optimal_range = 1.0;      ///< m, best recognition distance
  double range_sigma = 0.6;        ///< m, fall-off of p with distance
  double max_elevation_deg = 60.0; ///< deg
  double p_max = 0.95;
  double min_p_success = 0.05;
  bool use_detection_score = true;
  double observe_time = 3.0;       ///< s per observation
  int max_viewpoints_per_object = 6;
  double min_separation_deg = 30.0;
  bool skip_candidates_in_obstacles = true;
};

struct ProblemBuildOptions {
  TraversabilityOptions traversability;
  GridPathOptions paths;
  ViewpointParams viewpoints;
  double speed = 0.5;               ///< m/s
  /// rad/s, finite > 0 (the simulator's 1.5 by default; a large value makes turns ~free). The
  /// leg from node a to node b costs  path_length / speed + |yaw_b - yaw_a| / angular_speed
  /// (the angle wrapped to [0, pi]): the least rotation the robot needs, as it leaves a facing
  /// yaw_a and must arrive facing yaw_b. The grid path's headings are not used (the matrix keeps
  /// only lengths), so the model stays a lower bound of a turn-on-the-spot robot's time and the
  /// matrix stays metric (angular distance obeys the triangle inequality). Node 0's yaw is the
  /// start's (the robot's); the leg back to node 0 (the start, or `home` when set) has no yaw
  /// requirement and so no turn.
  double angular_speed = 1.5;
  double obstacle_height = 2.0;     ///< m, walls extruded from the grid
  double octomap_resolution = 0.1;  ///< m
  /// Where the plan ends; unset = back at the start. Replanning mid-mission sets the mission's
  /// start here: node 0's row is then "from the robot", its column "to home".
  std::optional<Point2> home;
};

struct ProblemBuildReport {
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, std::string>> skipped;  ///< candidate id, reason
  std::map<std::string, double> seconds;                     ///< stage timings
  std::size_t poses_sampled = 0;
  std::size_t poses_blocked = 0;      ///< not traversable
  std::size_t poses_unreachable = 0;  ///< not reachable from the start
  std::size_t poses_occluded = 0;     ///< no line of sight
};

/// A viewpoint with its ray, for drawing.
struct GeneratedViewpoint {
  int object = 0;
  Viewpoint viewpoint;
  Point3 eye, target;
};

/// Samples and scores the viewpoints of each candidate (see above). Candidates without any
/// valid viewpoint, with non-finite coordinates, outside the map or (optionally) in an obstacle
/// are reported in `report.skipped`, never silently dropped.
std::vector<GeneratedViewpoint> generateViewpoints(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                                   const GridPlanner& planner, const std::vector<std::uint8_t>& reachable,
                                                   const OctomapWorld& world, const std::vector<Candidate>& candidates,
                                                   const ViewpointParams& params, ProblemBuildReport& report);

/// Everything from the map to the SearchProblem: inflation, planning grid, (OcTree given),
/// viewpoints, travel-time matrix (grid path length / speed + turn / angular_speed, see
/// ProblemBuildOptions::angular_speed; a path is never shorter than the straight line). Throws InputError when the start is
/// outside the map, not finite or not traversable. `generated` receives the viewpoints kept.
SearchProblem buildSearchProblem(const OccupancyGrid& grid, const OctomapWorld& world, const Pose2D& start,
                                 const std::vector<Candidate>& candidates, const ProblemBuildOptions& options,
                                 ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated = nullptr);

/// Throws InputError naming the parameter when an option is out of range.
void validateBuildOptions(const ProblemBuildOptions& options);

}  // namespace osp
