#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_support.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/perception/colour_histogram.h"
#include "object_search_planner/perception/sift_identifier.h"

using namespace osp;

namespace {

const std::string kImages = std::string(OSP_TEST_DATA_DIR) + "/images/";

cv::Mat load(const std::string& name) {
  cv::Mat m = cv::imread(kImages + name, cv::IMREAD_COLOR);
  EXPECT_FALSE(m.empty()) << name;
  return m;
}

// Hand-measured box of the red cup on its (same glaze) saucer in coffee.png, white rim included.
const cv::Rect kCupBox(76, 18, 404, 374);

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

ColourHistogramDetector cupDetector() {
  const std::string base = std::string(OSP_CONFIG_DIR) + "/..";
  return ColourHistogramDetector(readColourModels(std::string(OSP_CONFIG_DIR) + "/objects/red_cup.yaml", base));
}

}  // namespace

TEST(ColourHistogram, FindsTheRealRedCupWithIoUAboveHalf) {
  const auto det = cupDetector();
  const auto found = det.detect(load("coffee.png"));
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found[0].label, "red_cup");
  EXPECT_GE(iou(found[0].bbox, kCupBox), 0.5) << found[0].bbox;
  EXPECT_GT(found[0].score, 0.3);
}

TEST(ColourHistogram, SurvivesScaleRotationAndBrightness) {
  const auto det = cupDetector();
  const cv::Mat img = load("coffee.png");
  for (double s : {0.5, 1.5}) {
    cv::Mat scaled;
    cv::resize(img, scaled, cv::Size(), s, s, cv::INTER_AREA);
    const auto f = det.detect(scaled);
    ASSERT_FALSE(f.empty()) << "scale " << s;
    const cv::Rect truth(cvRound(kCupBox.x * s), cvRound(kCupBox.y * s), cvRound(kCupBox.width * s),
                         cvRound(kCupBox.height * s));
    EXPECT_GE(iou(f[0].bbox, truth), 0.5) << "scale " << s << " " << f[0].bbox;
  }
  cv::Mat rot;
  cv::rotate(img, rot, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H - 1 - y, x)
  const auto fr = det.detect(rot);
  ASSERT_FALSE(fr.empty());
  const cv::Rect truth_rot(img.rows - kCupBox.y - kCupBox.height, kCupBox.x, kCupBox.height, kCupBox.width);
  EXPECT_GE(iou(fr[0].bbox, truth_rot), 0.5) << fr[0].bbox;
  for (double gain : {0.8, 1.2}) {
    cv::Mat b;
    img.convertTo(b, -1, gain, 0);
    const auto f = det.detect(b);
    ASSERT_FALSE(f.empty()) << "gain " << gain;
    EXPECT_GE(iou(f[0].bbox, kCupBox), 0.5) << "gain " << gain << " " << f[0].bbox;
  }
}

TEST(ColourHistogram, ReportsNothingInPhotosWithoutTheCup) {
  const auto det = cupDetector();
  EXPECT_TRUE(det.detect(load("box.png")).empty());
  EXPECT_TRUE(det.detect(load("box_in_scene.png")).empty());
}

// A rendered frame: a red square at a known place, a depth plane at 2 m: the 3D point must be
// within one OcTree voxel (0.1 m) of the truth, and the size prior must reject a wrong depth.
TEST(ColourHistogram, PointFromDepthAndSizePrior) {
  cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::rectangle(frame, cv::Rect(200, 80, 40, 40), cv::Scalar(30, 30, 220), cv::FILLED);  // BGR red
  ColourModel m;
  m.label = "red";
  m.images.push_back(cv::Mat(20, 20, CV_8UC3, cv::Scalar(30, 30, 220)));
  m.params.size_m = 0.4;  // 40 px at 2 m with f = 200
  const ColourHistogramDetector det({m});
  const PinholeIntrinsics K{200, 200, 160, 120};
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(2000));
  const auto f = det.detect(frame, &depth, &K);
  ASSERT_EQ(f.size(), 1u);
  ASSERT_TRUE(f[0].point.has_value());
  const cv::Point3d truth((220 - 160) * 2.0 / 200, (100 - 120) * 2.0 / 200, 2.0);
  EXPECT_LT(cv::norm(*f[0].point - truth), 0.1) << *f[0].point;
  cv::Mat depth_m;
  depth.convertTo(depth_m, CV_32F, 1e-3);
  ASSERT_EQ(det.detect(frame, &depth_m, &K).size(), 1u);  // 32FC1 metres works too
  cv::Mat far(240, 320, CV_16UC1, cv::Scalar(8000));      // 1.6 m wide at 8 m: impossible
  EXPECT_TRUE(det.detect(frame, &far, &K).empty());
}

TEST(ColourHistogram, BadFramesAreClearErrors) {
  const auto det = cupDetector();
  const cv::Mat img = load("coffee.png");
  const PinholeIntrinsics K{500, 500, 300, 200};
  cv::Mat small(10, 10, CV_16UC1, cv::Scalar(1000));
  EXPECT_THROW(det.detect(img, &small, &K), InputError);
  cv::Mat wrong(img.rows, img.cols, CV_8UC1, cv::Scalar(1));
  EXPECT_THROW(det.detect(img, &wrong, &K), InputError);
  EXPECT_THROW(det.detect(cv::Mat()), InputError);
  EXPECT_THROW(det.detect(cv::Mat(10, 10, CV_8UC1)), InputError);
  ColourModel grey;
  grey.label = "grey";
  grey.images.push_back(cv::Mat(10, 10, CV_8UC3, cv::Scalar(128, 128, 128)));
  EXPECT_THROW(ColourHistogramDetector({grey}), InputError);  // no coloured pixel
  EXPECT_THROW(readColourModels("/nonexistent.yaml", "/"), InputError);
}

namespace {

using test::inputErrorMessage;

}  // namespace

TEST(ColourHistogram, ModelParametersOutOfRangeAreInputErrorsNamingTheField) {
  const std::string dir = ::testing::TempDir();
  auto modelFile = [&](const std::string& line) {
    const std::string f = dir + "/osp_model.yaml";
    std::ofstream(f) << "label: cup\nmodel_images: [" << kImages << "red_cup_crop.png]\n" << line << "\n";
    return f;
  };
  for (const auto& [line, field] : std::vector<std::pair<std::string, std::string>>{
           {"histogram: {hue_bins: 1000000000}", "hue_bins"},  // a 128 GB histogram before
           {"histogram: {hue_bins: 0}", "hue_bins"},
           {"histogram: {saturation_bins: 257}", "saturation_bins"},
           {"histogram: {saturation_bins: lots}", "saturation_bins"},  // silently the default before
           {"histogram: {min_value: 256}", "min_value"},
           {"threshold: 1.5", "threshold"},
           {"min_area: .nan", "min_area"},
           {"max_area: 1.0e+300", "max_area"},
           {"size: -1", "size"},
           {"size_tolerance: .inf", "size_tolerance"}}) {
    const std::string f = modelFile(line);
    const std::string err = inputErrorMessage([&] { readColourModels(f, "/"); });
    EXPECT_NE(err.find(f + ": "), std::string::npos) << line << ": " << err;
    EXPECT_NE(err.find(field + ": "), std::string::npos) << line << ": " << err;
  }
  EXPECT_EQ(
      inputErrorMessage([&] { readColourModels(modelFile("histogram: {hue_bins: 180, saturation_bins: 256}"), "/"); }),
      "");
  EXPECT_EQ(inputErrorMessage([&] { readColourModels(dir, "/"); }), dir + ": is a directory");

  // Models built in code are checked by the detector itself (the detect CLI's --model path).
  ColourModel m;
  m.label = "cup";
  m.images.push_back(load("red_cup_crop.png"));
  m.params.hue_bins = 1000000000;
  EXPECT_NE(inputErrorMessage([&] { ColourHistogramDetector({m}); }).find("model 'cup': hue_bins"), std::string::npos);
  m.params.hue_bins = 30;
  m.params.threshold = -1;  // every pixel above it: the whole image was one detection
  EXPECT_NE(inputErrorMessage([&] { ColourHistogramDetector({m}); }).find("threshold"), std::string::npos);
  m.params.threshold = 0.3;
  m.params.smooth_kernel = -4;
  EXPECT_NE(inputErrorMessage([&] { ColourHistogramDetector({m}); }).find("smooth_kernel"), std::string::npos);
}

TEST(SiftIdentifier, FindsTheBoxInClutterAndRejectsOtherScenes) {
  const cv::Mat box = load("box.png"), scene = load("box_in_scene.png");
  const SiftIdentifier id(std::vector<cv::Mat>{box});
  const Identification hit = id.identify(scene);
  EXPECT_TRUE(hit.identified);
  EXPECT_GE(hit.inliers, 12);
  ASSERT_EQ(hit.outline.size(), 4u);
  EXPECT_TRUE(cv::isContourConvex(hit.outline));
  // The box lies in the left half of the scene (hand check of box_in_scene.png).
  const cv::Rect outline = cv::boundingRect(hit.outline);
  EXPECT_LT(outline.x + outline.width / 2, scene.cols / 2);
  cv::Mat rotated;
  cv::rotate(scene, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  EXPECT_TRUE(id.identify(rotated).identified);
  EXPECT_FALSE(id.identify(load("coffee.png")).identified);
  cv::Mat noise(384, 512, CV_8UC1);
  cv::randu(noise, 0, 255);
  EXPECT_FALSE(id.identify(noise).identified);
  EXPECT_FALSE(id.identify(cv::Mat()).identified);
  EXPECT_THROW(SiftIdentifier(std::vector<cv::Mat>{cv::Mat()}), InputError);
  EXPECT_THROW(SiftIdentifier(std::vector<cv::Mat>{cv::Mat(50, 50, CV_8UC1, cv::Scalar(0))}),
               InputError);  // no features
}

#include "object_search_planner/perception/candidate_fusion.h"

TEST(CandidateFusion, MergesNearbySameLabelDetectionsWithStableIds) {
  CandidateFusion f(0.3);
  EXPECT_EQ(f.add("mug", {1.0, 1.0, 0.8}, 0.6), "mug_1");
  EXPECT_EQ(f.add("mug", {1.1, 1.0, 0.8}, 0.8), "mug_1");
  EXPECT_EQ(f.add("mug", {3.0, 1.0, 0.8}, 0.5), "mug_2");
  EXPECT_EQ(f.add("box", {1.05, 1.0, 0.8}, 0.9), "box_1");  // other label: its own candidate
  EXPECT_EQ(f.add("mug", {1.2, 1.0, 0.8}, 0.7), "mug_1");
  const auto s = f.stable(3);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].id, "mug_1");
  EXPECT_NEAR(s[0].position.x, 1.1, 1e-12);
  EXPECT_NEAR(s[0].score, 0.7, 1e-12);
  EXPECT_EQ(s[0].hits, 3);
  EXPECT_EQ(f.stable(1).size(), 3u);
}
