// object_search_detector_node: colour-histogram candidates from an RGB-D camera, fused over
// frames in the map frame, published as CandidateObjectArray.
#include "object_search_planner/ros/detector_node.h"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PointStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <iostream>
#include <mutex>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/perception/candidate_fusion.h"
#include "object_search_planner/perception/colour_histogram.h"
#include "object_search_planner/ros/conversions.h"

namespace osp {
namespace {

using ImageMsg = sensor_msgs::Image;
using SyncPolicy = message_filters::sync_policies::ApproximateTime<ImageMsg, ImageMsg, sensor_msgs::CameraInfo>;

}  // namespace

class DetectorNode::Impl {
 public:
  Impl(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh),
        tf_listener_(tf_),
        image_sub_(nh, "image", 5),
        depth_sub_(nh, "depth", 5),
        info_sub_(nh, "camera_info", 5),
        sync_(SyncPolicy(10), image_sub_, depth_sub_, info_sub_) {
    std::string objects;
    pnh.param<std::string>("objects", objects,
                           ros::package::getPath("object_search_planner") + "/config/objects/red_cup.yaml");
    pnh.param<std::string>("map_frame", map_frame_, "map");
    pnh.param("fusion_radius", fusion_radius_, 0.3);
    pnh.param("min_hits", min_hits_, 3);
    const std::string base = ros::package::getPath("object_search_planner");
    std::vector<osp::ColourModel> models;
    std::vector<std::string> files;
    if (pnh.getParam("object_files", files)) {
      for (const auto& f : files) {
        auto m = osp::readColourModels(f, base);
        models.insert(models.end(), m.begin(), m.end());
      }
    } else {
      models = osp::readColourModels(objects, base);
    }
    detector_ = std::make_unique<osp::ColourHistogramDetector>(models);
    fusion_ = osp::CandidateFusion(fusion_radius_);
    cand_pub_ = nh_.advertise<object_search_planner::CandidateObjectArray>("candidates", 1, true);
    debug_pub_ = pnh.advertise<ImageMsg>("debug_image", 1);
    sync_.registerCallback(&Impl::onFrame, this);
    ROS_INFO("object_search_detector: %zu object models", models.size());
  }

 private:
  void onFrame(const ImageMsg::ConstPtr& image, const ImageMsg::ConstPtr& depth,
               const sensor_msgs::CameraInfo::ConstPtr& info) {
    cv::Mat bgr, depth_img;
    try {
      if (image->width == 0 || image->height == 0) throw std::runtime_error("empty image");
      bgr = cv_bridge::toCvShare(image, "bgr8")->image;
      if (depth->encoding != "16UC1" && depth->encoding != "32FC1")
        throw std::runtime_error("depth encoding '" + depth->encoding + "'");
      depth_img = cv_bridge::toCvShare(depth)->image;
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5, "detector: frame skipped: %s", e.what());
      return;
    }
    const osp::PinholeIntrinsics K{info->K[0], info->K[4], info->K[2], info->K[5]};
    std::vector<osp::ColourDetection> found;
    try {
      found = detector_->detect(bgr, &depth_img, &K);
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5, "detector: frame skipped: %s", e.what());
      return;
    }
    geometry_msgs::TransformStamped tf;
    try {
      tf = tf_.lookupTransform(map_frame_, image->header.frame_id, image->header.stamp, ros::Duration(0.2));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5, "detector: frame skipped: no transform %s -> %s: %s", image->header.frame_id.c_str(),
                        map_frame_.c_str(), e.what());
      return;
    }
    for (const auto& d : found) {
      if (!d.point) continue;
      geometry_msgs::Point p, q;
      p.x = d.point->x, p.y = d.point->y, p.z = d.point->z;
      tf2::doTransform(p, q, tf);
      fusion_.add(d.label, {q.x, q.y, q.z}, d.score);
    }
    object_search_planner::CandidateObjectArray out;
    out.header.frame_id = map_frame_;
    out.header.stamp = image->header.stamp;
    for (const auto& c : fusion_.stable(min_hits_)) {
      Candidate k;
      k.id = c.id;
      k.label = c.label;
      k.x = c.position.x, k.y = c.position.y, k.z = c.position.z;
      k.score = c.score;
      k.reward = 1.0;
      out.candidates.push_back(toCandidateMsg(k));
    }
    cand_pub_.publish(out);
    if (debug_pub_.getNumSubscribers() > 0) {
      cv::Mat vis = bgr.clone();
      for (const auto& d : found) {
        cv::rectangle(vis, d.bbox, cv::Scalar(0, 255, 0), 2);
        cv::putText(vis, d.label, d.bbox.tl() + cv::Point(2, 12), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 255, 0),
                    1);
      }
      debug_pub_.publish(cv_bridge::CvImage(image->header, "bgr8", vis).toImageMsg());
    }
  }

  ros::NodeHandle nh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  message_filters::Subscriber<ImageMsg> image_sub_, depth_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  message_filters::Synchronizer<SyncPolicy> sync_;
  ros::Publisher cand_pub_, debug_pub_;
  std::unique_ptr<osp::ColourHistogramDetector> detector_;
  osp::CandidateFusion fusion_;
  std::string map_frame_;
  double fusion_radius_ = 0.3;
  int min_hits_ = 3;
};

DetectorNode::DetectorNode(ros::NodeHandle nh, ros::NodeHandle pnh) : impl_(std::make_unique<Impl>(nh, pnh)) {}
DetectorNode::~DetectorNode() = default;

}  // namespace osp
