#include "object_search_planner/mapping/motion_model.h"

#include <cmath>

#include "object_search_planner/core/errors.h"

namespace osp {

TurnThenDriveModel::TurnThenDriveModel(double speed, double angular_speed, double footprint_radius) {
  if (!std::isfinite(speed) || !(speed > 0)) throw InputError("speed: must be a finite number > 0");
  if (!std::isfinite(angular_speed) || angular_speed < 0)
    throw InputError("angular_speed: must be a finite number >= 0");
  if (!std::isfinite(footprint_radius) || footprint_radius < 0)
    throw InputError("footprint_radius: must be a finite number >= 0");
  inv_speed_ = 1.0 / speed;
  inv_turn_ = angular_speed > 0 ? 1.0 / angular_speed : 0.0;
  radius_ = footprint_radius;
}

}  // namespace osp
