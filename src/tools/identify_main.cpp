// object_search_identify: SIFT identification of a model in a scene, as JSON.
#include "cli_main.h"

#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/perception/sift_identifier.h"

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);  // errors are ours, one line
  CLI::App app{"Identifies a model object in a scene image with SIFT matching and a RANSAC homography."};
  std::string model, scene, out_image;
  int min_inliers = 12;
  app.add_option("--model", model, "model image")->required()->check(osp::inputFile());
  app.add_option("--scene", scene, "scene image")->required()->check(osp::inputFile());
  app.add_option("--min-inliers", min_inliers, "RANSAC homography inliers to identify (a homography needs 4)")
      ->check(osp::integerIn(4, 100000))
      ->capture_default_str();
  app.add_option("--image", out_image, "write the scene with the projected outline here");
  return osp::runCli("object_search_identify", app, argc, argv, [&]() -> int {
    const cv::Mat m = cv::imread(model, cv::IMREAD_COLOR), s = cv::imread(scene, cv::IMREAD_COLOR);
    if (m.empty()) throw osp::InputError(model + ": cannot read image");
    if (s.empty()) throw osp::InputError(scene + ": cannot read image");
    osp::SiftParams p;
    p.min_inliers = min_inliers;
    const osp::Identification id = osp::SiftIdentifier(std::vector<cv::Mat>{m}, p).identify(s);
    nlohmann::json j{{"identified", id.identified}, {"inliers", id.inliers}, {"matches", id.matches}};
    j["outline"] = nlohmann::json::array();
    for (const auto& c : id.outline) j["outline"].push_back({c.x, c.y});
    if (!out_image.empty()) {
      cv::Mat vis = s.clone();
      std::vector<cv::Point> poly;
      for (const auto& c : id.outline) poly.emplace_back(cvRound(c.x), cvRound(c.y));
      if (!poly.empty())
        cv::polylines(vis, poly, true, id.identified ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255), 2);
      if (!cv::imwrite(out_image, vis)) throw osp::InputError(out_image + ": cannot write");
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  });
}
