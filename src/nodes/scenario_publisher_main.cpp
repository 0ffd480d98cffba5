#include <ros/ros.h>

#include "object_search_planner/ros/scenario_publisher_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "object_search_scenario_publisher");
  try {
    osp::ScenarioPublisherNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("object_search_scenario_publisher: %s", e.what());
    return 1;
  }
  return 0;
}
