#include "object_search_planner/perception/sift_identifier.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {
cv::Mat grey(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  cv::Mat g;
  cv::cvtColor(img, g, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}
}  // namespace

SiftIdentifier::SiftIdentifier(const std::vector<cv::Mat>& models, SiftParams params)
    : params_(params), sift_(cv::SIFT::create()) {
  if (models.empty()) throw InputError("identifier: no model image");
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (models[i].empty()) throw InputError("identifier: model image " + std::to_string(i) + " is empty");
    std::vector<cv::KeyPoint> kp;
    cv::Mat desc;
    sift_->detectAndCompute(grey(models[i]), cv::noArray(), kp, desc);
    if (static_cast<int>(kp.size()) < params_.min_inliers)
      throw InputError("identifier: model image " + std::to_string(i) + " has only " + std::to_string(kp.size()) +
                       " SIFT features");
    keypoints_.push_back(kp);
    descriptors_.push_back(desc);
    sizes_.push_back(models[i].size());
  }
}

Identification SiftIdentifier::identify(const cv::Mat& scene) const {
  Identification best;
  if (scene.empty()) return best;
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  sift_->detectAndCompute(grey(scene), cv::noArray(), kp, desc);
  if (desc.rows < 2) return best;
  cv::BFMatcher matcher(cv::NORM_L2);
  for (std::size_t m = 0; m < descriptors_.size(); ++m) {
    std::vector<std::vector<cv::DMatch>> knn;
    matcher.knnMatch(descriptors_[m], desc, knn, 2);
    std::vector<cv::Point2f> src, dst;
    for (const auto& pair : knn)
      if (pair.size() == 2 && pair[0].distance < params_.ratio * pair[1].distance) {
        src.push_back(keypoints_[m][pair[0].queryIdx].pt);
        dst.push_back(kp[pair[0].trainIdx].pt);
      }
    Identification id;
    id.model = static_cast<int>(m);
    id.matches = static_cast<int>(src.size());
    if (src.size() >= 4) {
      std::vector<std::uint8_t> inlier_mask;
      const cv::Mat H = cv::findHomography(src, dst, cv::RANSAC, params_.ransac_reprojection, inlier_mask);
      if (!H.empty()) {
        id.inliers = cv::countNonZero(inlier_mask);
        const float w = static_cast<float>(sizes_[m].width), h = static_cast<float>(sizes_[m].height);
        const std::vector<cv::Point2f> corners{{0, 0}, {w, 0}, {w, h}, {0, h}};
        cv::perspectiveTransform(corners, id.outline, H);
        const bool convex = cv::isContourConvex(id.outline);
        const double area = cv::contourArea(id.outline);
        const double det = H.at<double>(0, 0) * H.at<double>(1, 1) - H.at<double>(0, 1) * H.at<double>(1, 0);
        const bool sane = convex && area >= params_.min_outline_area && det > 0;  // det <= 0: mirrored or collapsed
        id.identified = sane && id.inliers >= params_.min_inliers;
      }
    }
    if (id.identified > best.identified || (id.identified == best.identified && id.inliers > best.inliers)) best = id;
  }
  return best;
}

}  // namespace osp
