// rostest: the identifier node on real photos through its topics and ~identify service.
#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <object_search_planner/Identify.h>
#include <object_search_planner/ObservationResult.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <opencv2/imgcodecs.hpp>
#include <utility>
#include <vector>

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

// Every ~identify call (object id and answer), in order: each answer is also published on
// observation_results.
std::vector<std::pair<std::string, Identify::Response>> g_answers;

Identify::Response identifyAndKeep(const std::string& id, const std::string& label) {
  g_answers.emplace_back(id, identify(id, label));
  return g_answers.back().second;
}

bool noRecentImage(const Identify::Response& r) { return r.message == "no recent image"; }

// Publishes `img` until the identifier has an image: an answer other than "no recent image".
// After an empty image (which the node counts as none) that image is `img`, as messages from one
// publisher arrive in order.
Identify::Response identifyWithImage(ros::Publisher& pub, const cv::Mat& img, const std::string& id,
                                     const std::string& label) {
  EXPECT_TRUE(osp_test::waitFor([&] { return pub.getNumSubscribers() > 0; }, 30.0));
  Identify::Response r;
  const bool seen = osp_test::waitFor(
      [&] {
        std_msgs::Header h;
        h.stamp = ros::Time::now();
        h.frame_id = "camera";
        pub.publish(*cv_bridge::CvImage(h, "bgr8", img).toImageMsg());
        r = identifyAndKeep(id, label);
        return !noRecentImage(r);
      },
      30.0);
  EXPECT_TRUE(seen) << "the identifier never had the image";
  return r;
}

// Publishes an empty image until the identifier answers "no recent image": the image before it is gone.
void forgetTheImage(ros::Publisher& pub) {
  const bool gone = osp_test::waitFor(
      [&] {
        sensor_msgs::Image empty;
        empty.header.stamp = ros::Time::now();
        empty.header.frame_id = "camera";
        empty.encoding = "bgr8";
        pub.publish(empty);
        return noRecentImage(identifyAndKeep("box_1", "box"));
      },
      30.0);
  EXPECT_TRUE(gone) << "the identifier kept the old image";
}

}  // namespace

TEST(IdentifierNode, IdentifiesRejectsAndFails) {
  ros::NodeHandle nh;
  osp_test::Shared<std::vector<ObservationResult>> results;  // appended by the spinner
  const boost::function<void(const ObservationResult::ConstPtr&)> keep = [&](const ObservationResult::ConstPtr& m) {
    results.update([&](std::vector<ObservationResult>& r) { r.push_back(*m); });
  };
  ros::Subscriber sub = nh.subscribe<ObservationResult>("/observation_results", 100, keep);
  ASSERT_TRUE(osp_test::waitFor([&] { return sub.getNumPublishers() > 0; }, 30.0));  // connected first
  // No image yet: FAILED.
  const Identify::Response none = identifyAndKeep("box_1", "box");
  EXPECT_EQ(none.result, ObservationResult::FAILED) << none.message;
  EXPECT_TRUE(noRecentImage(none)) << none.message;
  ros::Publisher pub = nh.advertise<sensor_msgs::Image>("/image", 1);
  const std::string images = ros::package::getPath("object_search_planner") + "/test/data/images/";
  const Identify::Response hit = identifyWithImage(pub, cv::imread(images + "box_in_scene.png"), "box_1", "");
  EXPECT_EQ(hit.result, ObservationResult::IDENTIFIED) << hit.message;  // label from the id
  EXPECT_GE(hit.inliers, 12);
  forgetTheImage(pub);
  const Identify::Response miss = identifyWithImage(pub, cv::imread(images + "coffee.png"), "box_2", "box");
  EXPECT_EQ(miss.result, ObservationResult::REJECTED) << miss.message;
  const Identify::Response unknown = identifyAndKeep("vase_1", "");
  EXPECT_EQ(unknown.result, ObservationResult::FAILED);
  EXPECT_NE(unknown.message.find("no identifier model"), std::string::npos);
  // Every answer is also published, in order.
  osp_test::waitFor([&] { return results.get().size() >= g_answers.size(); }, 30.0);
  const std::vector<ObservationResult> published = results.get();
  ASSERT_EQ(published.size(), g_answers.size());
  for (std::size_t k = 0; k < published.size(); ++k) {
    EXPECT_EQ(published[k].object_id, g_answers[k].first) << k;
    EXPECT_EQ(published[k].result, g_answers[k].second.result) << k;
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_identifier_node");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
