// object_search_scenario_publisher: publishes a saved map (map_server YAML) on `map` (latched),
// the candidates of a candidates YAML on `candidates`, and optionally the static transform
// map_frame -> base_frame at the file's start pose. A stand-in for map_server + detector in tests,
// demos and bag recording (Debian packages no map_server).
#include "object_search_planner/ros/scenario_publisher_node.h"

#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/ros/conversions.h"

namespace osp {

ScenarioPublisherNode::ScenarioPublisherNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  std::string map_yaml, candidates_file, map_frame, base_frame;
  bool publish_tf = true;
  pnh.param<std::string>("map_yaml", map_yaml, "");
  pnh.param<std::string>("candidates_file", candidates_file, "");
  pnh.param<std::string>("map_frame", map_frame, "map");
  pnh.param<std::string>("base_frame", base_frame, "base_link");
  pnh.param("rate", rate_, 1.0);
  pnh.param("publish_start_tf", publish_tf, true);
  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  cand_pub_ = nh.advertise<object_search_planner::CandidateObjectArray>("candidates", 1, true);
  if (!map_yaml.empty()) {
    std::vector<std::string> warnings;
    nav_msgs::OccupancyGrid grid = toGridMsg(readMapServerYaml(map_yaml, &warnings), map_frame);
    for (const auto& w : warnings) ROS_WARN("%s", w.c_str());
    grid.header.stamp = ros::Time::now();
    grid.info.map_load_time = grid.header.stamp;
    map_pub_.publish(grid);
    ROS_INFO("scenario: published map %s (%ux%u)", map_yaml.c_str(), grid.info.width, grid.info.height);
  }
  if (!candidates_file.empty()) {
    const CandidatesFile f = readCandidatesFile(candidates_file);
    have_candidates_ = true;
    candidates_.header.frame_id = f.frame_id;
    for (const auto& c : f.candidates) candidates_.candidates.push_back(toCandidateMsg(c));
    if (publish_tf) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = map_frame;
      t.child_frame_id = base_frame;
      t.transform.translation.x = f.start.x;
      t.transform.translation.y = f.start.y;
      t.transform.rotation = toPoseMsg(f.start).orientation;
      tf_pub_.sendTransform(t);
    }
  }
}

void ScenarioPublisherNode::run() {
  ros::Rate r(rate_ > 0 ? rate_ : 1.0);
  while (ros::ok()) {
    if (have_candidates_) {
      candidates_.header.stamp = ros::Time::now();
      cand_pub_.publish(candidates_);
    }
    ros::spinOnce();
    r.sleep();
  }
}

}  // namespace osp
