// The plain geometry types every layer shares (map frame, metres, radians) and the two angle
// helpers they need. Header-only and dependency-free so that problem, mapping, perception and
// sim code can exchange points without pulling in each other's headers.
#pragma once

#include <cmath>

namespace osp {

/// A planar pose: position and heading (rad, counter-clockwise from +x).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct Point3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// Grid cell indices (column x, row y) of an OccupancyGrid.
struct Cell {
  int x = 0;
  int y = 0;
};

inline double distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// An angle wrapped to [-pi, pi].
inline double wrapAngle(double a) { return std::remainder(a, 2 * M_PI); }

/// |a - b| wrapped to [0, pi]: how far apart two headings are.
inline double angleDistance(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

}  // namespace osp
