// The fusion node: the candidate sets of several detectors (one per robot) merged into one set
// with team-wide stable ids (CandidateMerger), published as CandidateObjectArray.
#pragma once

#include <ros/ros.h>

#include <memory>

namespace osp {

class FusionNode {
 public:
  /// Throws InputError naming the parameter when `~inputs` is missing, empty or repeats a topic,
  /// or `~merge_radius` is not finite and >= 0.
  FusionNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~FusionNode();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace osp
