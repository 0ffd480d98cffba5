// The motion model: how long a robot type takes for one leg, beside the identification model
// (sensor_model.h). ProblemBuilder measures grid paths once per map and asks each robot type's
// model for its times, so a new robot type is a new MotionModel, not an edit of the builder.
// Robots of one model share the viewpoint-to-viewpoint times (one matrix per model, DESIGN 3a).
#pragma once

#include <memory>
#include <string>

namespace osp {

class MotionModel {
 public:
  virtual ~MotionModel() = default;
  /// Seconds for a leg of `length_m` along the grid path that turns `turn_rad` on the spot in all
  /// (to face the next point, then to the viewpoint's yaw). Called from several threads.
  virtual double legTime(double length_m, double turn_rad) const = 0;
  /// The radius the robot needs free around it: a map inflated by less cannot plan for it.
  virtual double footprintRadius() const = 0;
};

/// Turn on the spot, drive, turn: length / speed + turn / angular_speed (angular_speed 0: turns
/// take no time). Today's model of every robot (ProblemBuildOptions::speed, angular_speed).
class TurnThenDriveModel : public MotionModel {
 public:
  /// Throws InputError naming the field: speed finite > 0, angular_speed and footprint finite >= 0.
  TurnThenDriveModel(double speed, double angular_speed, double footprint_radius);
  double legTime(double length_m, double turn_rad) const override {
    return length_m * inv_speed_ + (inv_turn_ > 0 ? turn_rad * inv_turn_ : 0.0);
  }
  double footprintRadius() const override { return radius_; }

 private:
  double inv_speed_, inv_turn_, radius_;
};

}  // namespace osp
