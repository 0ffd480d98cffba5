#include "object_search_planner/mapping/sensor_model.h"

#include <algorithm>
#include <cmath>

namespace osp {

ViewGeometry viewGeometry(const Point3& eye, const Point3& target, double horizontal, double bearing) {
  ViewGeometry v;
  v.eye = eye;
  v.target = target;
  v.horizontal = horizontal;
  v.vertical = target.z - eye.z;
  v.elevation = std::atan2(std::abs(v.vertical), horizontal);
  v.range = std::hypot(horizontal, v.vertical);
  v.bearing = bearing;
  return v;
}

double RangeElevationModel::successProbability(const ViewGeometry& v) const {
  const Params& P = params_;
  double p =
      P.p_max * std::exp(-0.5 * std::pow((v.range - P.optimal_range) / P.range_sigma, 2)) * std::cos(v.elevation);
  if (P.use_detection_score) p *= std::clamp(v.detection_score, 0.0, 1.0);
  return p;
}

}  // namespace osp
