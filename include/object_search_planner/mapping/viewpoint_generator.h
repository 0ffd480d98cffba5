// Candidate objects -> viewpoints -> a SearchProblem with grid travel times.
//
// For each candidate, poses are sampled on rings between min_range and max_range (every
// range_step) at angle_step, facing the candidate (sampleViewPoses); a pose is kept when it is
// traversable in the inflated grid, reachable from the start, sees the candidate (isVisible:
// not steeper than max_elevation, OcTree ray cast from the camera at sensor_height, voxels
// within object_radius of the candidate ignored) and its identification probability is at
// least min_p_success. The probability comes from ViewpointParams::identification, by default
//
//   p_success = p_max * exp(-(d - optimal_range)^2 / (2 range_sigma^2)) * cos(elevation)
//               [* detection score when use_detection_score]
//
// with d the camera-to-candidate distance and elevation the angle of that ray above or below
// the horizontal (RangeElevationModel, mapping/sensor_model.h). The best poses are kept, at
// most max_viewpoints_per_object, at least min_separation apart in bearing around the candidate.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/team.h"
#include "object_search_planner/mapping/grid_paths.h"
#include "object_search_planner/mapping/motion_model.h"
#include "object_search_planner/mapping/octomap_world.h"
#include "object_search_planner/mapping/sensor_model.h"

namespace osp {

struct Candidate {
  std::string id;
  std::string label;
  double x = 0.0, y = 0.0, z = 0.0;
  double score = 1.0;   ///< detector confidence in [0, 1]
  double reward = 1.0;  ///< in [kMinCandidateReward, kMaxCandidateReward]
};

/// Candidate rewards accepted: a ratio above 1e6 made the optimum visit the largest alone (1e30
/// swallowed every other reward in floating point); NaN, <= 0 and inf are no rewards.
constexpr double kMinCandidateReward = 1e-3, kMaxCandidateReward = 1e3;
constexpr const char* kCandidateRewardRange = "[0.001, 1000]";
inline bool validCandidateReward(double r) { return r >= kMinCandidateReward && r <= kMaxCandidateReward; }

struct ViewpointParams {
  double min_range = 0.6;        ///< m
  double max_range = 2.0;        ///< m
  double range_step = 0.35;      ///< m between rings
  double angle_step_deg = 15.0;  ///< deg between poses on a ring
  double sensor_height = 1.0;    ///< m, camera above the floor
  double object_radius = 0.15;   ///< m, voxels this close to the candidate are the object
  bool ignore_unknown = true;    ///< unknown voxels do not block the view
  /// Identification probability of a view; null = RangeElevationModel from p_max,
  /// optimal_range, range_sigma and use_detection_score below.
  std::shared_ptr<const IdentificationModel> identification;
  double optimal_range = 1.0;       ///< m, best recognition distance
  double range_sigma = 0.6;         ///< m, fall-off of p with distance
  double max_elevation_deg = 60.0;  ///< deg
  double p_max = 0.95;
  double min_p_success = 0.05;
  bool use_detection_score = true;
  double observe_time = 3.0;  ///< s per observation
  int max_viewpoints_per_object = 6;
  /// Above this many viewpoints in one problem, objects keep their best ones in rounds (every
  /// object its best, then every object its second best, ...): the travel-time matrix grows with
  /// its square. 2000 keeps a 1000-candidate replan's build near 0.5 s and the cold build within
  /// a 10 s call's half (measured: 4000 took 9 s cold and 2.4-2.9 s per replan on the Willow map
  /// of bench_mapping, most of a replan assembling the 4000^2 matrix). Said in warnings.
  int max_viewpoints_total = 2000;
  double min_separation_deg = 30.0;
  bool skip_candidates_in_obstacles = true;
};

struct ProblemBuildOptions {
  TraversabilityOptions traversability;
  GridPathOptions paths;
  ViewpointParams viewpoints;
  double speed = 0.5;  ///< m/s
  /// rad/s, finite > 0 (the simulator's 1.5 by default; a large value makes turns ~free). A
  /// leg from node a to node b costs  path_length / speed + turnAngle(a, b) / angular_speed:
  /// the robot turns on the spot from yaw_a to face b, drives, and turns to yaw_b (the straight
  /// bearing a -> b stands for the path's headings, exact in open space). Measured on the demo
  /// (issue 14): the least rotation |yaw_b - yaw_a| alone planned 5.8 s of turning where the
  /// simulated robot took 19.3 s. The leg into node 0 (the start, or `home` when set) turns to
  /// face it and has no final yaw. Node 0's yaw is the start's (the robot's).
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
  std::size_t poses_blocked = 0;       ///< not traversable
  std::size_t poses_unreachable = 0;   ///< not reachable from the start
  std::size_t poses_occluded = 0;      ///< no line of sight
  std::size_t candidates_cached = 0;   ///< candidates whose poses came from the builder's cache
  std::size_t cells_searched = 0;      ///< planning cells this build ran a grid search from
  std::size_t viewpoints_dropped = 0;  ///< by max_viewpoints_total or the deadline
  bool cut_by_deadline = false;        ///< candidates or viewpoints left out because time ran out
};

/// The model ViewpointParams selects: `identification`, or the default built from its fields.
std::shared_ptr<const IdentificationModel> identificationModel(const ViewpointParams& params);

/// A camera position sampled around a candidate.
struct PoseSample {
  double x = 0.0, y = 0.0;  ///< m, map frame
  double bearing = 0.0;     ///< rad, direction candidate -> pose
  double ring = 0.0;        ///< m, ground distance to the candidate
};
/// Poses on rings around (cx, cy): ring radii from max(min_range, 1 mm) to max_range every
/// range_step, angle_step apart on each ring starting at bearing 0; rings inner first.
std::vector<PoseSample> sampleViewPoses(double cx, double cy, const ViewpointParams& params);

/// The view is usable: not steeper than max_elevation and in line of sight (voxels within
/// object_radius of the target ignored; unknown ones too when ignore_unknown).
bool isVisible(const OctomapWorld& world, const ViewGeometry& view, const ViewpointParams& params);

/// A viewpoint with its ray, for drawing.
struct GeneratedViewpoint {
  int object = 0;
  Viewpoint viewpoint;
  Point3 eye, target;
};

/// What problem building derives from one map, built once and kept across calls: the inflated
/// mask, the planning grid, the OcTree (given), each candidate's scored poses (cached by its
/// position, score and label: the parameters are the builder's) and the grid distances between
/// planning cells. A replan after one observation recomputes only what changed: the robot's new
/// cell (one grid search) and nothing of the candidates it has seen before. Thread-safe: build()
/// may run while another thread builds on the same builder.
class ProblemBuilder {
 public:
  ProblemBuilder(const OccupancyGrid& grid, std::shared_ptr<const OctomapWorld> world,
                 const ProblemBuildOptions& options);
  /// The same map with another OcTree (a point cloud was inserted): grid and distances shared,
  /// poses measured again.
  ProblemBuilder withWorld(std::shared_ptr<const OctomapWorld> world) const;

  /// Candidates -> viewpoints -> travel-time matrix (grid path length / speed + turn /
  /// angular_speed, see ProblemBuildOptions::angular_speed; a leg is never shorter than the
  /// straight line). `home` overrides options().home. Candidates without a valid viewpoint, with
  /// non-finite coordinates, outside the map or (optionally) in an obstacle are reported in
  /// `report.skipped`, never silently dropped. Throws InputError when the start is outside the
  /// map, not finite or not traversable, or home is not reachable.
  /// With a `deadline`, pose sampling, the grid searches and the travel-time matrix's assembly
  /// stop there: the start, home and one viewpoint are always measured and assembled, then every
  /// object's best viewpoint, then every object's second best, ... as far as the clock allows
  /// (said in `report.warnings`, report.cut_by_deadline); candidates left without a viewpoint
  /// are skipped with that reason. Without a deadline the problem is the same as with a deadline
  /// never reached. report.seconds["matrix"]: the assembly.
  using Deadline = std::chrono::steady_clock::time_point;
  SearchProblem build(const Pose2D& start, const std::vector<Candidate>& candidates, const std::optional<Point2>& home,
                      ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated = nullptr,
                      Deadline deadline = Deadline::max()) const;

  /// The team form (doc/DESIGN.md section 3a): the viewpoints once (reachable from the first
  /// robot's start; every start and home must be reachable from it), grid paths once, and the
  /// travel times once per motion profile plus each robot's start and home legs. A robot's model
  /// is `models[its motion_profile]`, else turn-then-drive at its speed and angular_speed; a
  /// model whose footprint is larger than the map's robot_radius is refused. Errors name the
  /// robot (robots[k].start, ...).
  TeamProblem buildTeam(const std::vector<RobotSpec>& robots, const std::vector<Candidate>& candidates,
                        const std::map<std::string, std::shared_ptr<const MotionModel>>& models,
                        ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated = nullptr,
                        Deadline deadline = Deadline::max()) const;

  const OccupancyGrid& grid() const { return shared_->grid; }
  const std::vector<std::uint8_t>& traversable() const { return shared_->traversable; }
  const GridPlanner& planner() const { return *shared_->planner; }
  const OctomapWorld& world() const { return *world_; }
  const ProblemBuildOptions& options() const { return options_; }

  struct ScoredPose {
    Viewpoint viewpoint;
    double bearing = 0.0;  ///< around the candidate, for min_separation
    Point3 eye;
    int cell = -1;  ///< planning cell, for reachability from the start
  };

 private:
  struct Shared {
    OccupancyGrid grid;
    std::vector<std::uint8_t> traversable;
    std::unique_ptr<GridPlanner> planner;
    CellDistanceCache distances;
    double inflation_s = 0.0, planning_grid_s = 0.0;
  };
  struct Poses {
    std::vector<ScoredPose> valid;  ///< best first
    std::string skip;               ///< why the candidate has none ("" = it has some)
    std::size_t sampled = 0, blocked = 0, occluded = 0;
  };
  struct PoseCache {
    std::mutex mutex;
    std::unordered_map<std::string, std::shared_ptr<const Poses>> by_candidate;
  };
  /// The candidate's poses, from the cache or sampled now; null when not cached and !sample.
  std::shared_ptr<const Poses> posesOf(const Candidate& c, bool& cached, bool sample = true) const;
  using Kept = std::vector<std::vector<const ScoredPose*>>;  ///< per candidate, best first
  void checkStart(const Pose2D& start, const std::string& field) const;
  void checkHome(const Point2& home, const std::vector<std::uint8_t>& reachable, const std::string& field,
                 const std::string& from) const;
  Kept selectViewpoints(const std::vector<Candidate>& candidates, const std::vector<std::uint8_t>& reachable,
                        ProblemBuildReport& report, Deadline deadline) const;
  void measureViewpoints(std::vector<Point2> fixed, const std::vector<Candidate>& candidates, Kept& kept,
                         ProblemBuildReport& report, Deadline deadline) const;
  std::vector<SearchObject> objectsOf(const std::vector<Candidate>& candidates, const Kept& kept,
                                      std::vector<Point2>& points, std::vector<GeneratedViewpoint>& vps) const;

  std::shared_ptr<Shared> shared_;
  std::shared_ptr<const OctomapWorld> world_;
  std::shared_ptr<const IdentificationModel> identification_;
  std::shared_ptr<PoseCache> poses_;
  ProblemBuildOptions options_;
};

/// One-shot form of ProblemBuilder (the CLI, tests): builds the map's parts and the problem.
SearchProblem buildSearchProblem(const OccupancyGrid& grid, const OctomapWorld& world, const Pose2D& start,
                                 const std::vector<Candidate>& candidates, const ProblemBuildOptions& options,
                                 ProblemBuildReport& report, std::vector<GeneratedViewpoint>* generated = nullptr);

/// Radians turned on a leg: from `from_yaw` to the bearing from -> to, then to `to_yaw` (none when
/// unset); |to_yaw - from_yaw| wrapped when the points coincide. Never below |to_yaw - from_yaw|.
double turnAngle(const Point2& from, double from_yaw, const Point2& to, std::optional<double> to_yaw);

/// Throws InputError naming the parameter when an option is out of range.
void validateBuildOptions(const ProblemBuildOptions& options);

/// What a map costs the planner, counted before its parts are built (doc/DESIGN.md section 5):
/// kMapBytesPerCell per grid cell (the grid and the node's copy of it, the inflation's distance
/// transform and masks, the planning grid) and, with `extruded` (the OcTree from the grid, not a
/// file), kOctreeBytesPerVoxel per voxel of OctomapWorld::voxelsFromGrid. Measured with
/// `bench_mapping ROOT OUT map-memory` (square maps at 0.05 m, 10% occupied at random, the
/// defaults: 125, 499 and 1121 MiB of peak RSS for 1, 4 and 9 M cells, 66-67 bytes a voxel).
constexpr double kMapBytesPerCell = 16.0, kOctreeBytesPerVoxel = 72.0;
double mapMemoryBytes(const OccupancyGrid& grid, const ProblemBuildOptions& options, bool extruded = true);
/// Throws InputError "<name>: W x H cells ... need ~X MiB, above max_memory_mb = N" when
/// mapMemoryBytes exceeds max_memory_mb MiB: the map is refused before anything is built.
void requireMapFitsMemory(const OccupancyGrid& grid, const ProblemBuildOptions& options, std::size_t max_memory_mb,
                          const std::string& name, bool extruded = true);

}  // namespace osp
