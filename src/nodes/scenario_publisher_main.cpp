// object_search_scenario_publisher: publishes a saved map (map_server YAML) on `map` (latched),
// the candidates of a candidates YAML on `candidates`, and optionally the static transform
// map_frame -> base_frame at the file's start pose. A stand-in for map_server + detector in tests,
// demos and bag recording (Debian packages no map_server).
#include <geometry_msgs/TransformStamped.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "object_search_planner/io/planner_params.h"
#include "object_search_planner/ros/conversions.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "object_search_scenario_publisher");
  ros::NodeHandle nh, pnh("~");
  std::string map_yaml, candidates_file, map_frame, base_frame;
  double rate = 1.0;
  bool publish_tf = true;
  pnh.param<std::string>("map_yaml", map_yaml, "");
  pnh.param<std::string>("candidates_file", candidates_file, "");
  pnh.param<std::string>("map_frame", map_frame, "map");
  pnh.param<std::string>("base_frame", base_frame, "base_link");
  pnh.param("rate", rate, 1.0);
  pnh.param("publish_start_tf", publish_tf, true);
  try {
    ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    ros::Publisher cand_pub = nh.advertise<object_search_planner::CandidateObjectArray>("candidates", 1, true);
    tf2_ros::StaticTransformBroadcaster tf_pub;
    if (!map_yaml.empty()) {
      std::vector<std::string> warnings;
      nav_msgs::OccupancyGrid grid = osp::toGridMsg(osp::readMapServerYaml(map_yaml, &warnings), map_frame);
      for (const auto& w : warnings) ROS_WARN("%s", w.c_str());
      grid.header.stamp = ros::Time::now();
      grid.info.map_load_time = grid.header.stamp;
      map_pub.publish(grid);
      ROS_INFO("scenario: published map %s (%ux%u)", map_yaml.c_str(), grid.info.width, grid.info.height);
    }
    object_search_planner::CandidateObjectArray cands;
    if (!candidates_file.empty()) {
      const osp::CandidatesFile f = osp::readCandidatesFile(candidates_file);
      cands.header.frame_id = f.frame_id;
      for (const auto& c : f.candidates) {
        object_search_planner::CandidateObject m;
        m.id = c.id;
        m.label = c.label;
        m.position.x = c.x, m.position.y = c.y, m.position.z = c.z;
        m.score = static_cast<float>(c.score);
        m.reward = static_cast<float>(c.reward);
        cands.candidates.push_back(m);
      }
      if (publish_tf) {
        geometry_msgs::TransformStamped t;
        t.header.stamp = ros::Time::now();
        t.header.frame_id = map_frame;
        t.child_frame_id = base_frame;
        t.transform.translation.x = f.start.x;
        t.transform.translation.y = f.start.y;
        t.transform.rotation = osp::toPoseMsg(f.start).orientation;
        tf_pub.sendTransform(t);
      }
    }
    ros::Rate r(rate > 0 ? rate : 1.0);
    while (ros::ok()) {
      if (!candidates_file.empty()) {
        cands.header.stamp = ros::Time::now();
        cand_pub.publish(cands);
      }
      ros::spinOnce();
      r.sleep();
    }
  } catch (const std::exception& e) {
    ROS_FATAL("object_search_scenario_publisher: %s", e.what());
    return 1;
  }
  return 0;
}
