#include <ros/ros.h>

#include <iostream>

#include "object_search_planner/ros/fusion_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "object_search_fusion");
  try {
    osp::FusionNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("object_search_fusion: %s", e.what());
    std::cerr << "object_search_fusion: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
