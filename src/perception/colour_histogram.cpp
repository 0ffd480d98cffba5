#include "object_search_planner/perception/colour_histogram.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <type_traits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {

cv::Mat colourMask(const cv::Mat& hsv, const ColourModelParams& p) {
  cv::Mat mask;
  cv::inRange(hsv, cv::Scalar(0, p.min_saturation, p.min_value), cv::Scalar(180, 256, 256), mask);
  return mask;
}

// A present field must convert (yaml-cpp's as<T>(fallback) would silently keep the default).
template <typename T>
void field(const YAML::Node& parent, const char* key, T& value, const std::string& path) {
  const YAML::Node n = parent[key];
  if (!n) return;
  try {
    value = n.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(path + ": " + key + ": expected " + (std::is_integral_v<T> ? "an integer" : "a number") +
                     ", got '" +
                     (n.IsScalar() ? n.Scalar() : std::string("a ") + (n.IsSequence() ? "list" : "mapping")) + "'");
  }
}

}  // namespace

void validateColourModelParams(const ColourModelParams& p, const std::string& where) {
  auto bad = [&](const char* name, const std::string& what) { throw InputError(where + ": " + name + ": " + what); };
  // Bounds keep the histogram small (hue_bins x saturation_bins floats) and the kernels sane.
  if (p.hue_bins < 1 || p.hue_bins > 180) bad("hue_bins", "must be in 1..180 (got " + std::to_string(p.hue_bins) + ")");
  if (p.saturation_bins < 1 || p.saturation_bins > 256)
    bad("saturation_bins", "must be in 1..256 (got " + std::to_string(p.saturation_bins) + ")");
  if (p.min_saturation < 0 || p.min_saturation > 255) bad("min_saturation", "must be in 0..255");
  if (p.min_value < 0 || p.min_value > 255) bad("min_value", "must be in 0..255");
  if (!(p.threshold > 0 && p.threshold < 1)) bad("threshold", "must be in (0, 1)");
  if (!(p.min_area >= 0 && p.min_area < 1e9)) bad("min_area", "must be a finite number >= 0 (px)");
  if (!(p.max_area >= p.min_area && p.max_area <= 1e9)) bad("max_area", "must be in [min_area, 1e9] (px)");
  if (!(p.size_m >= 0 && p.size_m <= 100)) bad("size", "must be in [0, 100] m (0: no size prior)");
  if (!(p.size_tolerance > 0 && p.size_tolerance <= 100)) bad("size_tolerance", "must be in (0, 100]");
  if (p.smooth_kernel < 0 || p.smooth_kernel > 99) bad("smooth_kernel", "must be in 0..99 px");
  if (p.morph_kernel < 0 || p.morph_kernel > 99) bad("morph_kernel", "must be in 0..99 px");
}

ColourHistogramDetector::ColourHistogramDetector(std::vector<ColourModel> models) : models_(std::move(models)) {
  for (const ColourModel& m : models_) {
    validateColourModelParams(m.params, "model '" + m.label + "'");
    const int channels[] = {0, 1};
    const int sizes[] = {m.params.hue_bins, m.params.saturation_bins};
    const float h_range[] = {0, 180}, s_range[] = {0, 256};
    const float* ranges[] = {h_range, s_range};
    cv::Mat hist;
    bool any = false;
    for (std::size_t i = 0; i < m.images.size(); ++i) {
      const cv::Mat& img = m.images[i];
      if (img.empty() || img.type() != CV_8UC3)
        throw InputError("model '" + m.label + "': image " + std::to_string(i) + " is not a BGR image");
      cv::Mat hsv;
      cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
      cv::Mat mask = colourMask(hsv, m.params);
      if (i < m.masks.size() && !m.masks[i].empty()) {
        if (m.masks[i].size() != img.size())
          throw InputError("model '" + m.label + "': mask " + std::to_string(i) + " size differs from its image");
        cv::Mat given = m.masks[i];
        if (given.channels() > 1) cv::cvtColor(given, given, cv::COLOR_BGR2GRAY);
        mask &= given > 0;
      }
      if (cv::countNonZero(mask) == 0) continue;
      any = true;
      cv::calcHist(&hsv, 1, channels, mask, hist, 2, sizes, ranges, true, !hist.empty());
    }
    if (!any)
      throw InputError("model '" + m.label + "': no coloured pixel in its images (all below min_saturation/min_value)");
    cv::normalize(hist, hist, 0, 255, cv::NORM_MINMAX);
    histograms_.push_back(hist);
  }
}

cv::Mat ColourHistogramDetector::backProjectHsv(const cv::Mat& hsv, std::size_t k) const {
  const ColourModel& m = models_[k];
  cv::Mat bp;
  const int channels[] = {0, 1};
  const float h_range[] = {0, 180}, s_range[] = {0, 256};
  const float* ranges[] = {h_range, s_range};
  cv::calcBackProject(&hsv, 1, channels, histograms_[k], bp, ranges, 1.0, true);
  bp &= colourMask(hsv, m.params);
  return bp;
}

std::vector<ColourDetection> ColourHistogramDetector::detect(const cv::Mat& bgr, const cv::Mat* depth,
                                                             const PinholeIntrinsics* K) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw InputError("image: expected a non-empty 8-bit BGR image");
  cv::Mat depth_m;
  if (depth && !depth->empty()) {
    if (depth->size() != bgr.size()) throw InputError("depth: size differs from the image");
    if (depth->type() == CV_16UC1)
      depth->convertTo(depth_m, CV_32F, 1e-3);
    else if (depth->type() == CV_32FC1)
      depth_m = *depth;
    else
      throw InputError("depth: expected 16UC1 (mm) or 32FC1 (m)");
    if (!K || !(K->fx > 0) || !(K->fy > 0)) throw InputError("intrinsics: fx and fy must be > 0 with a depth image");
  }
  std::vector<ColourDetection> out;
  cv::Mat hsv;  // converted once for all models
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  for (std::size_t k = 0; k < models_.size(); ++k) {
    const ColourModelParams& p = models_[k].params;
    cv::Mat bp = backProjectHsv(hsv, k);
    if (p.smooth_kernel > 1) cv::GaussianBlur(bp, bp, cv::Size(p.smooth_kernel | 1, p.smooth_kernel | 1), 0);
    cv::Mat bin;
    cv::threshold(bp, bin, p.threshold * 255.0, 255, cv::THRESH_BINARY);
    if (p.morph_kernel > 1) {
      const cv::Mat se = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(p.morph_kernel, p.morph_kernel));
      cv::morphologyEx(bin, bin, cv::MORPH_OPEN, se);
      cv::morphologyEx(bin, bin, cv::MORPH_CLOSE, se, cv::Point(-1, -1), 2);
    }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 8, CV_32S);
    for (int c = 1; c < n; ++c) {
      const double area = stats.at<int>(c, cv::CC_STAT_AREA);
      if (area < p.min_area || area > p.max_area) continue;
      const cv::Rect box(stats.at<int>(c, cv::CC_STAT_LEFT), stats.at<int>(c, cv::CC_STAT_TOP),
                         stats.at<int>(c, cv::CC_STAT_WIDTH), stats.at<int>(c, cv::CC_STAT_HEIGHT));
      const cv::Mat blob = labels(box) == c;
      ColourDetection d;
      d.label = models_[k].label;
      d.bbox = box;
      d.area = area;
      d.centroid = {centroids.at<double>(c, 0), centroids.at<double>(c, 1)};
      d.score = cv::mean(bp(box), blob)[0] / 255.0;
      if (!depth_m.empty()) {
        std::vector<float> zs;
        const cv::Mat dz = depth_m(box);
        for (int y = 0; y < box.height; ++y)
          for (int x = 0; x < box.width; ++x) {
            const float z = dz.at<float>(y, x);
            if (blob.at<std::uint8_t>(y, x) && std::isfinite(z) && z > 0) zs.push_back(z);
          }
        if (!zs.empty()) {
          std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
          const double z = zs[zs.size() / 2];
          d.point = cv::Point3d((d.centroid.x - K->cx) * z / K->fx, (d.centroid.y - K->cy) * z / K->fy, z);
          if (p.size_m > 0) {
            const double extent = std::max(box.width * z / K->fx, box.height * z / K->fy);
            const double ratio = extent / p.size_m, limit = 1 + 2 * p.size_tolerance;
            if (ratio > limit || ratio < 1 / limit) continue;  // impossibly big or small at that depth
            d.score *= std::exp(-0.5 * std::pow(std::log(ratio) / std::log(1 + p.size_tolerance), 2));
          }
        }
      }
      out.push_back(d);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const ColourDetection& a, const ColourDetection& b) { return a.score > b.score; });
  return out;
}

std::vector<ColourModel> readColourModels(const std::string& yaml_path, const std::string& base_dir) {
  YAML::Node root;
  std::error_code ec;
  if (std::filesystem::is_directory(yaml_path, ec)) throw InputError(yaml_path + ": is a directory");
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path + ": " + e.what());
  }
  const YAML::Node list = root["objects"] ? root["objects"] : root;
  std::vector<YAML::Node> items;
  if (list.IsSequence())
    for (const auto& n : list) items.push_back(n);
  else if (list.IsMap())
    items.push_back(list);
  else
    throw InputError(yaml_path + ": expected an object model or a list of them under 'objects'");
  std::vector<ColourModel> models;
  auto path = [&](const std::string& p) {
    return std::filesystem::path(p).is_absolute() ? p : (std::filesystem::path(base_dir) / p).string();
  };
  for (const YAML::Node& n : items) {
    ColourModel m;
    try {
      m.label = n["label"].as<std::string>();
      for (const auto& img : n["model_images"]) {
        const std::string f = path(img.as<std::string>());
        cv::Mat im = cv::imread(f, cv::IMREAD_COLOR);
        if (im.empty()) throw InputError(yaml_path + ": model_images: cannot read " + f);
        m.images.push_back(im);
      }
      if (n["masks"])
        for (const auto& mk : n["masks"])
          m.masks.push_back(cv::imread(path(mk.as<std::string>()), cv::IMREAD_GRAYSCALE));
      ColourModelParams& p = m.params;
      if (const YAML::Node h = n["histogram"]) {
        field(h, "hue_bins", p.hue_bins, yaml_path);
        field(h, "saturation_bins", p.saturation_bins, yaml_path);
        field(h, "min_saturation", p.min_saturation, yaml_path);
        field(h, "min_value", p.min_value, yaml_path);
      }
      field(n, "threshold", p.threshold, yaml_path);
      field(n, "min_area", p.min_area, yaml_path);
      field(n, "max_area", p.max_area, yaml_path);
      field(n, "size", p.size_m, yaml_path);
      field(n, "size_tolerance", p.size_tolerance, yaml_path);
      if (n["identifier_images"])
        for (const auto& img : n["identifier_images"]) m.identifier_images.push_back(path(img.as<std::string>()));
    } catch (const YAML::Exception& e) {
      throw InputError(yaml_path + ": object model: " + e.what());
    }
    if (m.label.empty()) throw InputError(yaml_path + ": label: missing");
    if (m.images.empty()) throw InputError(yaml_path + ": model_images: at least one image for '" + m.label + "'");
    validateColourModelParams(m.params, yaml_path + ": '" + m.label + "'");
    models.push_back(std::move(m));
  }
  return models;
}

}  // namespace osp
