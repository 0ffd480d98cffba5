// The simulator node: a kinematic robot with an RGB-D camera in a world file's map; owns
// simulated time (/clock), publishes map, tf and camera, and serves move_base.
#pragma once

#include <ros/ros.h>

#include <memory>

namespace osp {

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~SimNode();
  /// The clock loop (blocks until shutdown; the move_base server needs a spinner in other threads).
  void run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace osp
