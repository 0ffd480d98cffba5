#include "object_search_planner/ros/conversions.h"

#include <algorithm>
#include <cmath>

#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>

#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "object_search_planner/session/planning_session.h"

namespace osp {

geometry_msgs::Pose toPoseMsg(const Pose2D& pose, double z) {
  geometry_msgs::Pose m;
  m.position.x = pose.x;
  m.position.y = pose.y;
  m.position.z = z;
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, pose.yaw);
  m.orientation = tf2::toMsg(q);
  return m;
}

Pose2D fromPoseMsg(const geometry_msgs::Pose& m) { return {m.position.x, m.position.y, tf2::getYaw(m.orientation)}; }

object_search_planner::Viewpoint toViewpointMsg(const SearchProblem& p, int obj, int vp, double arrival) {
  const Viewpoint& v = p.objects[obj].viewpoints[vp];
  object_search_planner::Viewpoint vm;
  vm.object_id = p.objects[obj].id;
  vm.viewpoint_id = viewIdOf(vm.object_id, v);
  vm.pose = toPoseMsg(v.pose);
  vm.observe_time = v.observe_time;
  vm.p_success = v.p_success;
  vm.arrival_time = arrival;
  vm.departure_time = arrival + v.observe_time;
  return vm;
}

object_search_planner::ViewpointPlan toPlanMsg(const SearchProblem& p, const SolveOptions& o, const SolveResult& r) {
  object_search_planner::ViewpointPlan msg;
  const PlanEvaluation ev = evaluatePlan(p, r.plan);
  for (std::size_t k = 0; k < r.plan.steps.size(); ++k)
    msg.viewpoints.push_back(toViewpointMsg(p, r.plan.steps[k].object, r.plan.steps[k].viewpoint, ev.arrival[k]));
  msg.time_budget = o.budget;
  msg.mission_time = r.mission_time;
  msg.expected_reward = r.reward;
  msg.objects = static_cast<std::uint32_t>(r.plan.steps.size());
  msg.solver = r.solver;
  msg.status = toString(r.status);
  return msg;
}

OccupancyGrid fromGridMsg(const nav_msgs::OccupancyGrid& m) {
  OccupancyGrid g;
  g.width = static_cast<int>(m.info.width);
  g.height = static_cast<int>(m.info.height);
  g.resolution = m.info.resolution;
  g.origin = fromPoseMsg(m.info.origin);
  g.data.assign(m.data.begin(), m.data.end());
  validateGrid(g);
  return g;
}

nav_msgs::OccupancyGrid toGridMsg(const OccupancyGrid& g, const std::string& frame_id) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame_id;
  m.info.width = static_cast<std::uint32_t>(g.width);
  m.info.height = static_cast<std::uint32_t>(g.height);
  m.info.resolution = static_cast<float>(g.resolution);
  m.info.origin = toPoseMsg(g.origin);
  m.data.assign(g.data.begin(), g.data.end());
  return m;
}

Candidate fromCandidateMsg(const object_search_planner::CandidateObject& c) {
  Candidate k;
  k.id = c.id;
  k.label = c.label;
  k.x = c.position.x;
  k.y = c.position.y;
  k.z = c.position.z;
  k.score = std::isfinite(c.score) ? std::clamp(static_cast<double>(c.score), 0.0, 1.0) : 0.0;
  k.reward = c.reward == 0 ? 1.0 : c.reward;  // 0 means 1; anything else is checked by the caller
  return k;
}

object_search_planner::CandidateObject toCandidateMsg(const Candidate& c) {
  object_search_planner::CandidateObject m;
  m.id = c.id;
  m.label = c.label;
  m.position.x = c.x, m.position.y = c.y, m.position.z = c.z;
  m.score = static_cast<float>(c.score);
  m.reward = static_cast<float>(c.reward);
  return m;
}

ObservationOutcome fromObservationResult(std::uint8_t result) {
  if (result == object_search_planner::ObservationResult::IDENTIFIED) return ObservationOutcome::Identified;
  if (result == object_search_planner::ObservationResult::REJECTED) return ObservationOutcome::Rejected;
  return ObservationOutcome::Failed;
}

const char* observationResultToString(std::uint8_t result) { return toString(fromObservationResult(result)); }

nav_msgs::Path gridPathMsg(const GridPlanner& planner, const std::vector<Point2>& stops,
                           const std_msgs::Header& header) {
  nav_msgs::Path path;
  path.header = header;
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) {
    const auto leg = planner.path(stops[i], stops[i + 1]);
    for (std::size_t k = i == 0 ? 0 : 1; k < leg.size(); ++k) {
      geometry_msgs::PoseStamped ps;
      ps.header = header;
      ps.pose = toPoseMsg({leg[k].x, leg[k].y, 0.0});
      path.poses.push_back(ps);
    }
  }
  return path;
}

std_msgs::ColorRGBA toColorMsg(const cv::Scalar& bgr, float alpha) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(bgr[2] / 255.0);
  c.g = static_cast<float>(bgr[1] / 255.0);
  c.b = static_cast<float>(bgr[0] / 255.0);
  c.a = alpha;
  return c;
}

}  // namespace osp
