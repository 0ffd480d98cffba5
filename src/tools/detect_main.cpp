// object_search_detect: colour-histogram candidates in an image, as JSON.
#include "cli_main.h"

#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/perception/colour_histogram.h"

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);  // errors are ours, one line
  CLI::App app{"Finds candidate objects by colour histogram back-projection."};
  std::string objects, model, label = "object", image_path, depth_path, out_image;
  double fx = 0, fy = 0, cx = 0, cy = 0, threshold = 0.25;
  app.add_option("image", image_path, "image (any format OpenCV reads)")->required()->check(osp::inputFile());
  app.add_option("--objects", objects, "object models YAML (config/objects/*.yaml)")->check(osp::inputFile());
  app.add_option("--model", model, "crop of the object (instead of --objects)")->check(osp::inputFile());
  app.add_option("--label", label, "label for --model");
  app.add_option("--threshold", threshold, "back-projection threshold for --model, in (0, 1)")
      ->check(osp::finiteIn(0, 1, true, true))
      ->capture_default_str();
  app.add_option("--depth", depth_path, "aligned depth image (16-bit mm PNG)")->check(osp::inputFile());
  app.add_option("--fx", fx, "focal length (px), > 0; required with --depth")->check(osp::finiteIn(0, 1e6, true));
  app.add_option("--fy", fy, "focal length (px), > 0; required with --depth")->check(osp::finiteIn(0, 1e6, true));
  app.add_option("--cx", cx, "principal point (px)")->check(osp::finiteIn(-1e6, 1e6));
  app.add_option("--cy", cy, "principal point (px)")->check(osp::finiteIn(-1e6, 1e6));
  app.add_option("--image", out_image, "write the frame with boxes and labels here");
  return osp::runCli("object_search_detect", app, argc, argv, [&]() -> int {
    std::vector<osp::ColourModel> models;
    if (!objects.empty()) {
      const std::string base = objects.substr(0, objects.find_last_of('/') + 1) + "../..";
      models = osp::readColourModels(objects, base);
    } else if (!model.empty()) {
      osp::ColourModel m;
      m.label = label;
      m.images.push_back(cv::imread(model, cv::IMREAD_COLOR));
      if (m.images[0].empty()) throw osp::InputError(model + ": cannot read image");
      m.params.threshold = threshold;
      osp::validateColourModelParams(m.params, "--model");
      models.push_back(m);
    } else {
      throw osp::InputError("give --objects or --model");
    }
    const cv::Mat img = cv::imread(image_path, cv::IMREAD_COLOR);
    if (img.empty()) throw osp::InputError(image_path + ": cannot read image");
    cv::Mat depth;
    osp::PinholeIntrinsics K{fx, fy, cx, cy};
    if (!depth_path.empty()) {
      depth = cv::imread(depth_path, cv::IMREAD_ANYDEPTH);
      if (depth.empty()) throw osp::InputError(depth_path + ": cannot read depth image");
      if (!(fx > 0) || !(fy > 0)) throw osp::InputError("--fx, --fy: required (> 0) with --depth");
    }
    const osp::ColourHistogramDetector det(models);
    const auto found = det.detect(img, depth.empty() ? nullptr : &depth, depth.empty() ? nullptr : &K);
    nlohmann::json j = nlohmann::json::array();
    cv::Mat vis = img.clone();
    for (const auto& d : found) {
      nlohmann::json e{{"label", d.label},
                       {"bbox", {d.bbox.x, d.bbox.y, d.bbox.width, d.bbox.height}},
                       {"score", d.score},
                       {"centroid", {d.centroid.x, d.centroid.y}}};
      if (d.point) e["point"] = {d.point->x, d.point->y, d.point->z};
      j.push_back(e);
      cv::rectangle(vis, d.bbox, cv::Scalar(0, 255, 0), 2);
      cv::putText(vis, d.label + " " + std::to_string(d.score).substr(0, 4), d.bbox.tl() + cv::Point(2, 14),
                  cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 0), 1);
    }
    if (!out_image.empty() && !cv::imwrite(out_image, vis)) throw osp::InputError(out_image + ": cannot write");
    std::cout << j.dump(2) << "\n";
    return 0;
  });
}
