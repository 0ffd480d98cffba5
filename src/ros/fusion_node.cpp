// object_search_fusion_node: subscribes to every CandidateObjectArray topic of `~inputs` (each
// robot's detector, wherever it runs: only these small messages cross the network, not images)
// and publishes their union on `candidates` (latched), a candidate that several robots saw
// once, with ids that stay fixed (CandidateMerger).
#include "object_search_planner/ros/fusion_node.h"

#include <object_search_planner/CandidateObjectArray.h>
#include <ros/ros.h>

#include <cmath>
#include <mutex>
#include <set>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/perception/candidate_fusion.h"
#include "object_search_planner/ros/conversions.h"

namespace osp {

class FusionNode::Impl {
 public:
  Impl(ros::NodeHandle nh, ros::NodeHandle pnh) {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam("inputs", v) || v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() == 0)
      throw osp::InputError("~inputs: expected a non-empty list of CandidateObjectArray topics");
    std::set<std::string> seen;
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString || static_cast<std::string>(v[i]).empty())
        throw osp::InputError("~inputs[" + std::to_string(i) + "]: expected a topic name");
      const std::string topic = nh.resolveName(static_cast<std::string>(v[i]));
      if (!seen.insert(topic).second)
        throw osp::InputError("~inputs[" + std::to_string(i) + "]: " + topic + " repeats");
      subs_.push_back(nh.subscribe<object_search_planner::CandidateObjectArray>(
          topic, 5,
          [this, topic](const object_search_planner::CandidateObjectArray::ConstPtr& m) { onInput(topic, *m); }));
    }
    pnh.param<std::string>("map_frame", map_frame_, "map");
    double radius = 0.4;
    pnh.param("merge_radius", radius, 0.4);
    if (!std::isfinite(radius) || radius < 0) throw osp::InputError("~merge_radius: must be finite and >= 0");
    merger_ = osp::CandidateMerger(radius);
    pub_ = nh.advertise<object_search_planner::CandidateObjectArray>("candidates", 1, true);
    ROS_INFO("object_search_fusion: %zu inputs -> %s (merge_radius %.2f m)", subs_.size(), pub_.getTopic().c_str(),
             radius);
  }

 private:
  void onInput(const std::string& topic, const object_search_planner::CandidateObjectArray& msg) {
    // Positions must already be in the map frame (the detectors publish there): a set in another
    // frame is dropped rather than merged in the wrong place.
    if (!msg.header.frame_id.empty() && msg.header.frame_id != map_frame_) {
      ROS_WARN_THROTTLE(5, "fusion: %s: candidates in frame '%s', not '%s': dropped", topic.c_str(),
                        msg.header.frame_id.c_str(), map_frame_.c_str());
      return;
    }
    std::vector<osp::FusedCandidate> in;
    for (const auto& m : msg.candidates) {
      const Candidate c = fromCandidateMsg(m);
      if (c.id.empty() || !std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) {
        ROS_WARN_THROTTLE(5, "fusion: %s: candidate '%s' without an id or a finite position: dropped", topic.c_str(),
                          c.id.c_str());
        continue;
      }
      osp::FusedCandidate f;
      f.id = c.id, f.label = c.label, f.position = {c.x, c.y, c.z}, f.score = c.score, f.reward = c.reward;
      in.push_back(f);
    }
    object_search_planner::CandidateObjectArray out;
    std::lock_guard<std::mutex> l(mutex_);
    merger_.update(topic, in);
    out.header.frame_id = map_frame_;
    out.header.stamp = msg.header.stamp;
    for (const auto& f : merger_.merged()) {
      Candidate k;
      k.id = f.id, k.label = f.label, k.x = f.position.x, k.y = f.position.y, k.z = f.position.z;
      k.score = f.score, k.reward = f.reward;
      out.candidates.push_back(toCandidateMsg(k));
    }
    pub_.publish(out);
  }

  std::vector<ros::Subscriber> subs_;
  ros::Publisher pub_;
  std::string map_frame_;
  std::mutex mutex_;  // merger_ (callbacks may run on several spinner threads)
  osp::CandidateMerger merger_;
};

FusionNode::FusionNode(ros::NodeHandle nh, ros::NodeHandle pnh) : impl_(std::make_unique<Impl>(nh, pnh)) {}
FusionNode::~FusionNode() = default;

}  // namespace osp
