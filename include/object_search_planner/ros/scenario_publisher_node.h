// The scenario publisher: a saved map (latched), a candidates file's candidates at ~rate and the
// static transform to the file's start pose. A stand-in for map_server + detector in tests and demos.
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <string>

namespace osp {

class ScenarioPublisherNode {
 public:
  /// Reads the files and publishes the map and the transform (throws on bad files).
  ScenarioPublisherNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// Publishes the candidates at ~rate until shutdown.
  void run();

 private:
  ros::Publisher map_pub_, cand_pub_;
  tf2_ros::StaticTransformBroadcaster tf_pub_;
  object_search_planner::CandidateObjectArray candidates_;
  bool have_candidates_ = false;
  double rate_ = 1.0;
};

}  // namespace osp
