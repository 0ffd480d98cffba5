// The identifier node: SIFT identification of candidates, on request (~identify) or on arrival
// at a planned viewpoint; publishes every answer as an ObservationResult.
#pragma once

#include <ros/ros.h>

#include <memory>

namespace osp {

class IdentifierNode {
 public:
  IdentifierNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~IdentifierNode();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace osp
