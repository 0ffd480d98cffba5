#include <ros/ros.h>

#include "object_search_planner/ros/planner_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "object_search_planner");
  try {
    osp::PlannerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    // Several threads: a long solve in the service callback must not stop map, candidates and tf.
    ros::AsyncSpinner spinner(4);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("object_search_planner: %s", e.what());
    return 1;
  }
  return 0;
}
