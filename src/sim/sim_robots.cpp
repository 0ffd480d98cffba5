#include "object_search_planner/sim/sim_robots.h"

#include <cmath>
#include <deque>
#include <string>

#include "object_search_planner/core/errors.h"

namespace osp {

void KinematicDrive::drive(std::vector<Point2> waypoints, double yaw) {
  waypoints_ = std::move(waypoints);
  next_ = 0;
  goal_yaw_ = yaw;
  arrived_ = false;
  moving_ = true;
}

void KinematicDrive::advance(double dt) {
  if (!moving_) return;
  double budget = dt;
  while (budget > 1e-12 && next_ < waypoints_.size()) {
    const Point2& w = waypoints_[next_];
    const double dx = w.x - pose_.x, dy = w.y - pose_.y, d = std::hypot(dx, dy);
    if (d < 1e-6) {
      ++next_;
      continue;
    }
    const double heading = std::atan2(dy, dx), turn = wrapAngle(heading - pose_.yaw);
    if (std::abs(turn) > M_PI / 3) {  // too far off: turn on the spot first
      const double step = std::min(std::abs(turn), angular_speed_ * budget);
      pose_.yaw = wrapAngle(pose_.yaw + std::copysign(step, turn));
      budget -= step / angular_speed_;
      continue;
    }
    pose_.yaw = heading;
    const double step = std::min(d, speed_ * budget);
    pose_.x += dx / d * step, pose_.y += dy / d * step;
    budget -= step / speed_;
    if (step >= d - 1e-9) ++next_;
  }
  if (next_ >= waypoints_.size() && budget > 1e-12) {
    const double turn = wrapAngle(goal_yaw_ - pose_.yaw);
    const double step = std::min(std::abs(turn), angular_speed_ * budget);
    pose_.yaw = wrapAngle(pose_.yaw + std::copysign(step, turn));
    if (std::abs(wrapAngle(goal_yaw_ - pose_.yaw)) < 1e-6) moving_ = false, arrived_ = true;
  }
}

std::vector<Pose2D> spreadStarts(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                 const Pose2D& start, int count, double separation) {
  if (count < 1) throw InputError("robots: at least one robot");
  if (!std::isfinite(separation) || separation < 0) throw InputError("start separation must be finite and >= 0");
  Cell s;
  if (!grid.worldToCell(start.x, start.y, s)) throw InputError("start: outside the map");
  std::vector<Pose2D> out{start};
  const auto index = [&](int cx, int cy) { return static_cast<std::size_t>(cy) * grid.width + cx; };
  std::vector<char> seen(static_cast<std::size_t>(grid.width) * grid.height, 0);
  std::deque<Cell> queue{s};
  seen[index(s.x, s.y)] = 1;  // the start itself may sit in inflation: search from it anyway
  while (!queue.empty() && static_cast<int>(out.size()) < count) {
    const Cell c = queue.front();
    queue.pop_front();
    if (traversable[index(c.x, c.y)] && (c.x != s.x || c.y != s.y)) {
      double x = 0, y = 0;
      grid.cellCenter(c.x, c.y, x, y);
      bool apart = true;
      for (const auto& p : out) apart = apart && std::hypot(p.x - x, p.y - y) >= separation;
      if (apart) out.push_back({x, y, start.yaw});
    }
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = c.x + dx, ny = c.y + dy;
        if ((dx == 0 && dy == 0) || !grid.inBounds(nx, ny) || seen[index(nx, ny)] || !traversable[index(nx, ny)])
          continue;
        seen[index(nx, ny)] = 1;
        queue.push_back({nx, ny});
      }
  }
  if (static_cast<int>(out.size()) < count)
    throw InputError("robots: only " + std::to_string(out.size()) + " start poses " + std::to_string(separation) +
                     " m apart fit in the free space reachable from the start; give ~starts");
  return out;
}

}  // namespace osp
