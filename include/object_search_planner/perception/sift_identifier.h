// Short-range identification: SIFT features of the model images (computed once), Lowe's ratio
// test, RANSAC homography; identified when the inliers reach min_inliers and the projected model
// outline is sane (convex, not degenerate, not tiny).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

namespace osp {

struct SiftParams {
  double ratio = 0.75;  ///< Lowe's ratio test
  int min_inliers = 12;
  double ransac_reprojection = 5.0;  ///< px
  double min_outline_area = 400;     ///< px^2
};

struct Identification {
  bool identified = false;
  int inliers = 0;
  int matches = 0;                   ///< after the ratio test
  int model = -1;                    ///< index of the best model image
  std::vector<cv::Point2f> outline;  ///< model corners projected into the scene
};

class SiftIdentifier {
 public:
  /// Throws InputError when a model image is empty or has too few features.
  explicit SiftIdentifier(const std::vector<cv::Mat>& model_images, SiftParams params = {});
  Identification identify(const cv::Mat& scene) const;

 private:
  SiftParams params_;
  cv::Ptr<cv::SIFT> sift_;
  std::vector<std::vector<cv::KeyPoint>> keypoints_;
  std::vector<cv::Mat> descriptors_;
  std::vector<cv::Size> sizes_;
};

}  // namespace osp
