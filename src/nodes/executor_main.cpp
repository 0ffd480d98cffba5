#include <ros/ros.h>

#include <iostream>

#include "object_search_planner/ros/executor_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "object_search_executor");
  try {
    osp::ExecutorNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);  // tf, candidates and map while run() drives the mission
    spinner.start();
    node.run();
    if (node.shutdownWhenDone()) {
      ros::Duration(0.5).sleep();  // let the latched report go out
      ros::shutdown();
    } else {
      ros::waitForShutdown();
    }
  } catch (const std::exception& e) {
    ROS_FATAL("object_search_executor: %s", e.what());
    std::cerr << "object_search_executor: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
