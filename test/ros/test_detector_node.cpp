// rostest: feeds a real photo with a depth plane, camera_info and tf to the detector (plus garbage
// frames) and checks that the fused candidate arrives in the map frame where the core puts it.
#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <opencv2/imgcodecs.hpp>

#include "object_search_planner/perception/colour_histogram.h"
#include "ros_test_support.h"

namespace {
osp_test::Shared<object_search_planner::CandidateObjectArray::ConstPtr> g_last;  // written by the spinner
}

TEST(DetectorNode, PublishesFusedCandidatesInTheMapFrameAndSurvivesGarbage) {
  ros::NodeHandle nh;
  ros::Publisher img_pub = nh.advertise<sensor_msgs::Image>("image", 5),
                 depth_pub = nh.advertise<sensor_msgs::Image>("depth", 5);
  ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>("camera_info", 5);
  const boost::function<void(const object_search_planner::CandidateObjectArray::ConstPtr&)> keep =
      [](const object_search_planner::CandidateObjectArray::ConstPtr& m) { g_last.set(m); };
  ros::Subscriber sub = nh.subscribe<object_search_planner::CandidateObjectArray>("candidates", 5, keep);
  const std::string pkg = ros::package::getPath("object_search_planner");
  const cv::Mat img = cv::imread(pkg + "/test/data/images/coffee.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const cv::Mat depth(img.rows, img.cols, CV_16UC1, cv::Scalar(400));  // 0.4 m: a 0.25 m cup fills the view
  sensor_msgs::CameraInfo info;
  info.width = img.cols, info.height = img.rows;
  info.K = {500, 0, 300, 0, 500, 200, 0, 0, 1};
  ASSERT_TRUE(
      osp_test::waitFor([&] { return img_pub.getNumSubscribers() > 0 && depth_pub.getNumSubscribers() > 0; }, 30.0));
  // Frames until the detector has fused enough of them into a candidate (min_hits 3), the third
  // one garbage.
  int frame = 0;
  ASSERT_TRUE(osp_test::waitFor(
      [&] {
        std_msgs::Header h;
        h.stamp = ros::Time::now();
        h.frame_id = "camera";
        info.header = h;
        if (frame++ == 2) {  // garbage: an empty image and a wrongly encoded depth
          sensor_msgs::Image empty;
          empty.header = h;
          empty.encoding = "bgr8";
          img_pub.publish(empty);
          depth_pub.publish(
              *cv_bridge::CvImage(h, "mono8", cv::Mat(img.rows, img.cols, CV_8UC1, cv::Scalar(1))).toImageMsg());
          info_pub.publish(info);
        } else {
          img_pub.publish(*cv_bridge::CvImage(h, "bgr8", img).toImageMsg());
          depth_pub.publish(*cv_bridge::CvImage(h, "16UC1", depth).toImageMsg());
          info_pub.publish(info);
        }
        const auto m = g_last.get();
        return m && !m->candidates.empty();
      },
      60.0))
      << "no candidates after " << frame << " frames";
  const auto last = g_last.get();
  EXPECT_EQ(last->header.frame_id, "map");
  const auto& c = last->candidates.front();
  EXPECT_EQ(c.label, "red_cup");
  EXPECT_EQ(c.id, "red_cup_1");
  // Expected: the core's blob centroid at 0.4 m, camera at (2, 3, 1) in the map, axes aligned.
  const osp::ColourHistogramDetector det(osp::readColourModels(pkg + "/config/objects/red_cup.yaml", pkg));
  const osp::PinholeIntrinsics K{500, 500, 300, 200};
  const auto found = det.detect(img, &depth, &K);
  ASSERT_FALSE(found.empty());
  ASSERT_TRUE(found[0].point.has_value());
  EXPECT_NEAR(c.position.x, 2.0 + found[0].point->x, 0.1);
  EXPECT_NEAR(c.position.y, 3.0 + found[0].point->y, 0.1);
  EXPECT_NEAR(c.position.z, 1.0 + found[0].point->z, 0.1);
  EXPECT_GT(c.score, 0.0f);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_detector_node");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
