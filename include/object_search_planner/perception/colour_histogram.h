// Long-range candidate detection by colour: hue-saturation histograms of model images,
// back-projected into a frame, smoothed, thresholded, cleaned up morphologically; connected
// components become detections scored by their mean back-projection and their fit to the
// object's physical size (when depth is given).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace osp {

struct ColourModelParams {
  int hue_bins = 30;
  int saturation_bins = 32;
  int min_saturation = 60;      ///< pixels below (greyish) are masked out, in models and frames
  int min_value = 40;           ///< pixels below (dark) are masked out
  double threshold = 0.25;      ///< on the normalised back-projection, in [0, 1]
  double min_area = 150;        ///< px
  double max_area = 1e7;        ///< px
  double size_m = 0.0;          ///< physical size (largest extent, m); 0 = no size prior
  double size_tolerance = 0.5;  ///< relative; blobs outside [size/(1+2t), size*(1+2t)] are rejected
  int smooth_kernel = 5;
  int morph_kernel = 5;
};

struct ColourModel {
  std::string label;
  std::vector<cv::Mat> images;  ///< BGR crops of the object
  std::vector<cv::Mat> masks;   ///< optional, same size as the images (non-zero = object)
  ColourModelParams params;
  std::vector<std::string> identifier_images;  ///< model images for the SIFT identifier
};

struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

struct ColourDetection {
  std::string label;
  cv::Rect bbox;
  double score = 0.0;  ///< mean back-projection x size fit, in [0, 1]
  cv::Point2d centroid;
  std::optional<cv::Point3d> point;  ///< camera frame (m): median valid depth in the blob
  double area = 0.0;
};

class ColourHistogramDetector {
 public:
  /// Throws InputError when a model has no usable pixel (empty image, all masked out).
  explicit ColourHistogramDetector(std::vector<ColourModel> models);

  /// Detections of every model, best first. `depth` (16UC1 mm or 32FC1 m, aligned with the
  /// image) with `intrinsics` gives each blob a 3D point and enables the size prior. Throws
  /// InputError for a size mismatch or an unknown depth encoding.
  std::vector<ColourDetection> detect(const cv::Mat& bgr, const cv::Mat* depth = nullptr,
                                      const PinholeIntrinsics* intrinsics = nullptr) const;

  const std::vector<ColourModel>& models() const { return models_; }

 private:
  cv::Mat backProjectHsv(const cv::Mat& hsv, std::size_t model) const;

  std::vector<ColourModel> models_;
  std::vector<cv::Mat> histograms_;
};

/// Throws InputError "WHERE: FIELD: ..." for a parameter out of its range: hue_bins 1..180,
/// saturation_bins 1..256, min_saturation/min_value 0..255, threshold (0, 1), 0 <= min_area <=
/// max_area <= 1e9 px, size [0, 100] m, size_tolerance (0, 100], kernels 0..99 px; NaN refused.
void validateColourModelParams(const ColourModelParams& params, const std::string& where);

/// Loads config/objects/*.yaml models (paths relative to `base_dir`); throws InputError.
std::vector<ColourModel> readColourModels(const std::string& yaml_path, const std::string& base_dir);

}  // namespace osp
