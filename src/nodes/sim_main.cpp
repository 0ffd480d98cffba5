#include <ros/ros.h>

#include <iostream>

#include "object_search_planner/ros/sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "object_search_sim");
  try {
    ros::NodeHandle nh, pnh("~");
    bool sim_time = false;
    if (!nh.getParam("/use_sim_time", sim_time) || !sim_time)
      ROS_WARN("object_search_sim: /use_sim_time is not true; the other nodes will not follow the simulated clock");
    osp::SimNode node(nh, pnh);
    ros::AsyncSpinner spinner(2);  // move_base goals while run() owns the clock
    spinner.start();
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("object_search_sim: %s", e.what());
    std::cerr << "object_search_sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
