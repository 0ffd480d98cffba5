// Conversions between the core library's types and the package's ROS messages.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <object_search_planner/CandidateObject.h>
#include <object_search_planner/ObservationResult.h>
#include <object_search_planner/ViewpointPlan.h>
#include <std_msgs/ColorRGBA.h>

#include <opencv2/core.hpp>

#include "object_search_planner/mapping/occupancy_grid.h"

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/mapping/viewpoint_generator.h"
#include "object_search_planner/session/mission_state_machine.h"

namespace osp {

geometry_msgs::Pose toPoseMsg(const Pose2D& pose, double z = 0.0);
Pose2D fromPoseMsg(const geometry_msgs::Pose& pose);

/// The solved plan as a ViewpointPlan message (header left to the caller).
/// Viewpoint `vp` of object `obj` as a plan entry arriving at `arrival` (s after the plan starts).
object_search_planner::Viewpoint toViewpointMsg(const SearchProblem& problem, int obj, int vp, double arrival);
object_search_planner::ViewpointPlan toPlanMsg(const SearchProblem& problem, const SolveOptions& options,
                                               const SolveResult& result);

/// A candidate message in its own frame: score clamped to [0, 1] (0 when not finite), reward 1
/// when 0, else as sent (validCandidateReward says whether to keep it). The caller transforms
/// the position.
Candidate fromCandidateMsg(const object_search_planner::CandidateObject& msg);
/// The core candidate as a message (position as is, in the caller's frame).
object_search_planner::CandidateObject toCandidateMsg(const Candidate& candidate);

/// ObservationResult::result as the core's outcome; anything but IDENTIFIED or REJECTED is Failed.
ObservationOutcome fromObservationResult(std::uint8_t result);
/// ObservationResult::result in the mission report's words: "identified" | "rejected" | "failed".
const char* observationResultToString(std::uint8_t result);

/// nav_msgs/OccupancyGrid <-> the core grid (throws InputError naming the topic's fields).
OccupancyGrid fromGridMsg(const nav_msgs::OccupancyGrid& msg);
nav_msgs::OccupancyGrid toGridMsg(const OccupancyGrid& grid, const std::string& frame_id);

/// The grid paths through `stops` in order (a plan's path: from the robot, its viewpoints, home),
/// one pose per planning cell; empty for fewer than two stops.
nav_msgs::Path gridPathMsg(const GridPlanner& planner, const std::vector<Point2>& stops,
                           const std_msgs::Header& header);

/// An OpenCV BGR colour (the drawings' palettes) as a marker colour.
std_msgs::ColorRGBA toColorMsg(const cv::Scalar& bgr, float alpha = 1.0f);

}  // namespace osp
