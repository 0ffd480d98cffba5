// Detector frame rate at 640x480 with 1, 5 and 10 object models, and identifier time per
// viewpoint (one SIFT identification of the box in clutter), on the bundled real photos.
#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/perception/colour_histogram.h"
#include "object_search_planner/perception/sift_identifier.h"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  cv::Mat frame = cv::imread(root + "/test/data/images/coffee.png", cv::IMREAD_COLOR);
  cv::resize(frame, frame, cv::Size(640, 480));
  const cv::Mat crop = cv::imread(root + "/test/data/images/red_cup_crop.png", cv::IMREAD_COLOR);
  const cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(1500));
  const osp::PinholeIntrinsics K{525, 525, 320, 240};
  std::printf("| detector models | ms / frame (640x480, with depth) | frames / s |\n|---|---|---|\n");
  for (int n : {1, 5, 10}) {
    std::vector<osp::ColourModel> models;
    for (int i = 0; i < n; ++i) {
      osp::ColourModel m;
      m.label = "m" + std::to_string(i);
      cv::Mat shifted;  // different hues so that the models differ
      cv::cvtColor(crop, shifted, cv::COLOR_BGR2HSV);
      shifted.forEach<cv::Vec3b>([&](cv::Vec3b& p, const int*) { p[0] = static_cast<uchar>((p[0] + 18 * i) % 180); });
      cv::cvtColor(shifted, shifted, cv::COLOR_HSV2BGR);
      m.images.push_back(shifted);
      models.push_back(m);
    }
    const osp::ColourHistogramDetector det(models);
    det.detect(frame, &depth, &K);  // warm-up
    const int reps = 50;
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) det.detect(frame, &depth, &K);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / reps;
    std::printf("| %d | %.2f | %.1f |\n", n, ms, 1000.0 / ms);
  }
  const cv::Mat box = cv::imread(root + "/test/data/images/box.png"),
                scene = cv::imread(root + "/test/data/images/box_in_scene.png");
  const auto t0 = Clock::now();
  const osp::SiftIdentifier id(std::vector<cv::Mat>{box});
  const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const int reps = 20;
  const auto t1 = Clock::now();
  int ok = 0;
  for (int r = 0; r < reps; ++r) ok += id.identify(scene).identified;
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count() / reps;
  std::printf(
      "\nSIFT identifier: model features %.1f ms once; %.1f ms per viewpoint (512x384 scene), identified %d/%d\n",
      build_ms, ms, ok, reps);
  return 0;
}
