// The detector node: colour-histogram candidates from an RGB-D camera, fused over frames in the
// map frame, published as CandidateObjectArray.
#pragma once

#include <ros/ros.h>

#include <memory>

namespace osp {

class DetectorNode {
 public:
  DetectorNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~DetectorNode();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace osp
