// The identification model: how likely one look from a viewpoint identifies the candidate,
// given the geometry of the view. ProblemBuilder asks it for every pose that is free, reachable
// and in line of sight; a pose whose probability is below ViewpointParams::min_p_success (or not
// > 0) is dropped, the rest keep min(1, p) as their Viewpoint::p_success.
//
// A new sensor model is a subclass of IdentificationModel set as ViewpointParams::identification
// (null = RangeElevationModel from the ViewpointParams fields, today's model, doc/DESIGN.md section 7).
#pragma once

#include <string_view>

#include "object_search_planner/core/geometry.h"

namespace osp {

/// One candidate seen from one camera pose (map frame).
struct ViewGeometry {
  Point3 eye;                    ///< camera position
  Point3 target;                 ///< candidate position
  double horizontal = 0.0;       ///< m, ground distance camera -> candidate (the sampling ring's radius)
  double vertical = 0.0;         ///< m, candidate z - camera z
  double range = 0.0;            ///< m, camera -> candidate: hypot(horizontal, vertical)
  double elevation = 0.0;        ///< rad in [0, pi/2): angle of the ray above or below the horizontal
  double bearing = 0.0;          ///< rad, direction candidate -> camera
  double detection_score = 1.0;  ///< the detector's confidence (Candidate::score, not clamped)
  std::string_view label;        ///< the candidate's label (valid during the call only)
};

/// The geometry of a view from `eye` (at ground distance `horizontal`, bearing `bearing` around
/// the candidate) of a candidate at `target`.
ViewGeometry viewGeometry(const Point3& eye, const Point3& target, double horizontal, double bearing);

class IdentificationModel {
 public:
  virtual ~IdentificationModel() = default;
  /// Probability that one observation from this view identifies the object; values above 1 are
  /// taken as 1, values not above 0 (or NaN) drop the viewpoint. Called from several threads.
  virtual double successProbability(const ViewGeometry& view) const = 0;
};

/// The default model:
///   p = p_max * exp(-(range - optimal_range)^2 / (2 range_sigma^2)) * cos(elevation)
///       [* clamp(detection_score, 0, 1) when use_detection_score]
class RangeElevationModel : public IdentificationModel {
 public:
  struct Params {
    double p_max = 0.95;
    double optimal_range = 1.0;  ///< m
    double range_sigma = 0.6;    ///< m
    bool use_detection_score = true;
  };
  explicit RangeElevationModel(const Params& params) : params_(params) {}
  double successProbability(const ViewGeometry& view) const override;
  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace osp
