// object_search_identifier_node: SIFT identification of candidates, on request (~identify) or
// when the robot reaches a planned viewpoint (within arrival_tolerance, from tf and ~plan);
// publishes an ObservationResult: IDENTIFIED, REJECTED (good view, no match, or a match away from
// where the candidate projects into the image), FAILED (no image, or inconclusive evidence).
#include "object_search_planner/ros/identifier_node.h"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PointStamped.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <object_search_planner/Identify.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <object_search_planner/ObservationResult.h>
#include <object_search_planner/ViewpointPlan.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <mutex>
#include <optional>
#include <set>

#include "object_search_planner/perception/colour_histogram.h"
#include "object_search_planner/perception/sift_identifier.h"
#include "object_search_planner/ros/conversions.h"
#include "object_search_planner/ros/node_params.h"

namespace osp {
namespace {

using object_search_planner::ObservationResult;

}  // namespace

class IdentifierNode::Impl {
 public:
  Impl(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), p_(readPrivateParams<IdentifierParams>(pnh, "object_search_identifier")), tf_listener_(tf_) {
    warnUnknownPrivateParams<IdentifierParams>(pnh, "object_search_identifier");
    const std::string base = ros::package::getPath("object_search_planner");
    std::vector<std::string> files;  // a list: not in the parameter table
    if (!pnh.getParam("object_files", files))
      files = {base + "/config/objects/red_cup.yaml", base + "/config/objects/box.yaml"};
    osp::SiftParams sp;
    sp.min_inliers = p_.min_inliers;
    for (const auto& f : files)
      for (const auto& m : osp::readColourModels(f, base)) {
        std::vector<cv::Mat> imgs;
        for (const auto& path : m.identifier_images) imgs.push_back(cv::imread(path, cv::IMREAD_GRAYSCALE));
        if (imgs.empty()) imgs = m.images;
        identifiers_.emplace(m.label, std::make_unique<osp::SiftIdentifier>(imgs, sp));
      }
    result_pub_ = nh_.advertise<ObservationResult>("observation_results", 10);
    image_sub_ = nh_.subscribe("image", 1, &Impl::onImage, this);
    plan_sub_ = nh_.subscribe("plan", 1, &Impl::onPlan, this);
    cand_sub_ = nh_.subscribe("candidates", 1, &Impl::onCandidates, this);
    info_sub_ = nh_.subscribe("camera_info", 1, &Impl::onInfo, this);
    srv_ = pnh.advertiseService("identify", &Impl::onIdentify, this);
    if (p_.identify_on_arrival) timer_ = nh_.createTimer(ros::Duration(p_.arrival_check_period), &Impl::onTimer, this);
    ROS_INFO("object_search_identifier: %zu object models", identifiers_.size());
  }

 private:
  void onImage(const sensor_msgs::Image::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    last_image_ = m;
  }

  void onCandidates(const object_search_planner::CandidateObjectArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    candidates_ = m;
  }

  void onInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    info_ = m;
  }

  // Where the candidate should appear in the image; nothing when its position, the camera model
  // or the transform is unknown (then any match in the image counts).
  std::optional<cv::Point2f> project(const std::string& object_id, const sensor_msgs::Image& img) {
    object_search_planner::CandidateObjectArray::ConstPtr cands;
    sensor_msgs::CameraInfo::ConstPtr info;
    {
      std::lock_guard<std::mutex> l(mutex_);
      cands = candidates_;
      info = info_;
    }
    if (!cands || !info || info->K[0] <= 0) return std::nullopt;
    for (const auto& c : cands->candidates) {
      if (c.id != object_id) continue;
      try {
        geometry_msgs::PointStamped in, out;
        in.header.frame_id = cands->header.frame_id.empty() ? p_.map_frame : cands->header.frame_id;
        in.point = c.position;
        const auto tf = tf_.lookupTransform(img.header.frame_id, in.header.frame_id, img.header.stamp,
                                            ros::Duration(p_.tf_timeout));
        tf2::doTransform(in, out, tf);
        if (out.point.z <= 0.05) return cv::Point2f(-1e6f, -1e6f);  // behind the camera
        return cv::Point2f(static_cast<float>(info->K[0] * out.point.x / out.point.z + info->K[2]),
                           static_cast<float>(info->K[4] * out.point.y / out.point.z + info->K[5]));
      } catch (const tf2::TransformException&) {
        return std::nullopt;
      }
    }
    return std::nullopt;
  }

  void onPlan(const object_search_planner::ViewpointPlan::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    plan_ = m;
  }

  // Labels come from the candidate ids of the detector (label_N) unless given.
  std::string labelOf(const std::string& object_id, const std::string& label) const {
    if (!label.empty()) return label;
    const auto us = object_id.find_last_of('_');
    return us == std::string::npos ? object_id : object_id.substr(0, us);
  }

  ObservationResult identify(const std::string& object_id, const std::string& label_in, int& inliers,
                             std::string& message, const std::string& robot_id = "",
                             const std::string& viewpoint_id = "") {
    ObservationResult r;
    r.header.stamp = ros::Time::now();
    r.object_id = object_id;
    r.robot_id = robot_id;
    r.viewpoint_id = viewpoint_id;
    const std::string label = labelOf(object_id, label_in);
    sensor_msgs::Image::ConstPtr img;
    {
      std::lock_guard<std::mutex> l(mutex_);
      img = last_image_;
    }
    auto it = identifiers_.find(label);
    if (it == identifiers_.end()) {
      r.result = ObservationResult::FAILED;
      message = "no identifier model for label '" + label + "'";
    } else if (!img || (ros::Time::now() - img->header.stamp).toSec() > p_.image_timeout || img->width == 0) {
      r.result = ObservationResult::FAILED;
      message = "no recent image";
    } else {
      try {
        const cv::Mat scene = cv_bridge::toCvShare(img, "bgr8")->image;
        const osp::Identification id = it->second->identify(scene);
        inliers = id.inliers;
        r.result = id.identified ? ObservationResult::IDENTIFIED : ObservationResult::REJECTED;
        message = std::to_string(id.inliers) + " inliers of " + std::to_string(id.matches) + " matches";
        // Some evidence but not enough: FAILED, so that the planner tries another viewpoint.
        if (!id.identified && p_.inconclusive_inliers > 0 && id.inliers >= p_.inconclusive_inliers) {
          r.result = ObservationResult::FAILED;
          message = "inconclusive: " + message;
        }
        // A match must be the candidate, not another object of its kind elsewhere in view.
        if (id.identified && id.outline.size() >= 3) {
          if (const auto p = project(object_id, *img)) {
            const double d = cv::pointPolygonTest(id.outline, *p, true);
            if (d < -p_.location_margin * img->width) {
              r.result = ObservationResult::REJECTED;
              message +=
                  ", but the match is not at the candidate (" + std::to_string(static_cast<int>(-d)) + " px away)";
            }
          }
        }
      } catch (const std::exception& e) {
        r.result = ObservationResult::FAILED;
        message = std::string("unusable image: ") + e.what();
      }
    }
    result_pub_.publish(r);
    ROS_INFO("object_search_identifier: %s: %s (%s)", object_id.c_str(), observationResultToString(r.result),
             message.c_str());
    return r;
  }

  bool onIdentify(object_search_planner::Identify::Request& req, object_search_planner::Identify::Response& res) {
    int inliers = 0;
    const ObservationResult r =
        identify(req.object_id, req.label, inliers, res.message, req.robot_id, req.viewpoint_id);
    res.result = r.result;
    res.inliers = inliers;
    return true;
  }

  // At a planned viewpoint: identify its object once.
  void onTimer(const ros::TimerEvent&) {
    object_search_planner::ViewpointPlan::ConstPtr plan;
    {
      std::lock_guard<std::mutex> l(mutex_);
      plan = plan_;
    }
    if (!plan || plan->viewpoints.empty()) return;
    geometry_msgs::TransformStamped tf;
    try {
      tf = tf_.lookupTransform(p_.map_frame, p_.base_frame, ros::Time(0));
    } catch (const tf2::TransformException&) {
      return;
    }
    for (const auto& v : plan->viewpoints) {
      if (done_.count(v.object_id)) continue;
      const double d =
          std::hypot(v.pose.position.x - tf.transform.translation.x, v.pose.position.y - tf.transform.translation.y);
      if (d > p_.arrival_tolerance) continue;
      done_.insert(v.object_id);
      int inliers = 0;
      std::string message;
      identify(v.object_id, "", inliers, message, "", v.viewpoint_id);
      break;
    }
  }

  ros::NodeHandle nh_;
  const IdentifierParams p_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher result_pub_;
  ros::Subscriber image_sub_, plan_sub_, cand_sub_, info_sub_;
  object_search_planner::CandidateObjectArray::ConstPtr candidates_;
  sensor_msgs::CameraInfo::ConstPtr info_;
  ros::ServiceServer srv_;
  ros::Timer timer_;
  std::map<std::string, std::unique_ptr<osp::SiftIdentifier>> identifiers_;
  std::mutex mutex_;
  sensor_msgs::Image::ConstPtr last_image_;
  object_search_planner::ViewpointPlan::ConstPtr plan_;
  std::set<std::string> done_;
};

IdentifierNode::IdentifierNode(ros::NodeHandle nh, ros::NodeHandle pnh) : impl_(std::make_unique<Impl>(nh, pnh)) {}
IdentifierNode::~IdentifierNode() = default;

}  // namespace osp
