// The executor node: runs a mission (look around, plan, drive, observe, replan, home) through
// ~plan_search, the identifier's ~identify and a move_base action client. The decisions are
// the ROS-free MissionStateMachine; this node turns messages and actions into its events and
// its commands into goals and calls, and owns the mission's log and report.
#pragma once

#include <ros/ros.h>

#include <memory>

namespace osp {

class ExecutorNode {
 public:
  ExecutorNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~ExecutorNode();
  /// The whole mission (blocks; callbacks need a spinner running in other threads).
  void run();
  /// ~shutdown_when_done: end the process after the mission.
  bool shutdownWhenDone() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace osp
