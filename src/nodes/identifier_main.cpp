#include <ros/ros.h>

#include <iostream>

#include "object_search_planner/ros/identifier_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "object_search_identifier");
  try {
    osp::IdentifierNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("object_search_identifier: %s", e.what());
    std::cerr << "object_search_identifier: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
