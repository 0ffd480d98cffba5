// rostest: the identifier node on real photos through its topics and ~identify service.
#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <object_search_planner/Identify.h>
#include <object_search_planner/ObservationResult.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <opencv2/imgcodecs.hpp>

#include "ros_test_support.h"

using object_search_planner::Identify;
using object_search_planner::ObservationResult;

namespace {

Identify::Response identify(const std::string& id, const std::string& label) {
  ros::NodeHandle nh;
  ros::ServiceClient c = nh.serviceClient<Identify>("/identifier/identify");
  EXPECT_TRUE(c.waitForExistence(ros::Duration(30)));
  Identify srv;
  srv.request.object_id = id;
  srv.request.label = label;
  EXPECT_TRUE(c.call(srv));
  return srv.response;
}

void publishFor(ros::Publisher& pub, const cv::Mat& img, double seconds) {
  EXPECT_TRUE(osp_test::waitFor([&] { return pub.getNumSubscribers() > 0; }, 30.0));
  for (double t = 0; t < seconds; t += 0.1) {
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = "camera";
    pub.publish(*cv_bridge::CvImage(h, "bgr8", img).toImageMsg());
    ros::Duration(0.1).sleep();
  }
}

}  // namespace

TEST(IdentifierNode, IdentifiesRejectsAndFails) {
  ros::NodeHandle nh;
  osp_test::Shared<std::vector<ObservationResult>> results;  // appended by the spinner
  const boost::function<void(const ObservationResult::ConstPtr&)> keep = [&](const ObservationResult::ConstPtr& m) {
    results.update([&](std::vector<ObservationResult>& r) { r.push_back(*m); });
  };
  ros::Subscriber sub = nh.subscribe<ObservationResult>("/observation_results", 10, keep);
  ASSERT_TRUE(osp_test::waitFor([&] { return sub.getNumPublishers() > 0; }, 30.0));  // connected first
  // No image yet: FAILED.
  const Identify::Response none = identify("box_1", "box");
  EXPECT_EQ(none.result, ObservationResult::FAILED) << none.message;
  ros::Publisher pub = nh.advertise<sensor_msgs::Image>("/image", 1);
  const std::string images = ros::package::getPath("object_search_planner") + "/test/data/images/";
  publishFor(pub, cv::imread(images + "box_in_scene.png"), 0.5);
  const Identify::Response hit = identify("box_1", "");  // label from the id
  EXPECT_EQ(hit.result, ObservationResult::IDENTIFIED) << hit.message;
  EXPECT_GE(hit.inliers, 12);
  publishFor(pub, cv::imread(images + "coffee.png"), 0.5);
  const Identify::Response miss = identify("box_2", "box");
  EXPECT_EQ(miss.result, ObservationResult::REJECTED) << miss.message;
  const Identify::Response unknown = identify("vase_1", "");
  EXPECT_EQ(unknown.result, ObservationResult::FAILED);
  EXPECT_NE(unknown.message.find("no identifier model"), std::string::npos);
  osp_test::waitFor([&] { return results.get().size() >= 4; }, 30.0);
  const std::vector<ObservationResult> published = results.get();
  ASSERT_EQ(published.size(), 4u);  // every answer is also published
  EXPECT_EQ(published[1].object_id, "box_1");
  EXPECT_EQ(published[1].result, ObservationResult::IDENTIFIED);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_identifier_node");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
