#include "object_search_planner/sim/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const cv::Vec3b kFloor(150, 170, 185), kCeiling(235, 235, 235), kWallX(200, 200, 205), kWallY(175, 175, 180);

cv::Vec3b sample(const cv::Mat& tex, double u, double v) {
  const int x = std::clamp(static_cast<int>(u * tex.cols), 0, tex.cols - 1);
  const int y = std::clamp(static_cast<int>(v * tex.rows), 0, tex.rows - 1);
  return tex.at<cv::Vec3b>(y, x);
}

}  // namespace

double CameraModel::fx() const { return (width / 2.0) / std::tan(hfov_deg * M_PI / 360.0); }

SceneRenderer::SceneRenderer(const SimWorld& world, int occupied_value)
    : world_(world), occupied_value_(occupied_value) {
  validateGrid(world.grid);
}

bool SceneRenderer::wall(int cx, int cy) const {
  if (!world_.grid.inBounds(cx, cy)) return true;
  const int v = world_.grid.at(cx, cy);
  return v < 0 || v >= occupied_value_;
}

Point3 SceneRenderer::cameraPosition(const Pose2D& r, const CameraModel& c) {
  return {r.x + c.mount_x * std::cos(r.yaw), r.y + c.mount_x * std::sin(r.yaw), c.mount_height};
}

bool SceneRenderer::firstWall(double ox, double oy, double dx, double dy, double max_t, double& t_hit,
                              bool& x_face) const {
  // Amanatides-Woo traversal in grid coordinates (rotated maps supported through the origin).
  const OccupancyGrid& g = world_.grid;
  const double c = std::cos(g.origin.yaw), s = std::sin(g.origin.yaw), res = g.resolution;
  const double gx = (c * (ox - g.origin.x) + s * (oy - g.origin.y)) / res,
               gy = (-s * (ox - g.origin.x) + c * (oy - g.origin.y)) / res;
  const double gdx = (c * dx + s * dy) / res, gdy = (-s * dx + c * dy) / res;
  int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
  const int sx = gdx > 0 ? 1 : -1, sy = gdy > 0 ? 1 : -1;
  const double tdx = gdx != 0 ? std::abs(1.0 / gdx) : kInf, tdy = gdy != 0 ? std::abs(1.0 / gdy) : kInf;
  double tx = gdx != 0 ? ((gdx > 0 ? cx + 1 - gx : gx - cx) * tdx) : kInf;
  double ty = gdy != 0 ? ((gdy > 0 ? cy + 1 - gy : gy - cy) * tdy) : kInf;
  if (wall(cx, cy)) {
    t_hit = 0;
    x_face = true;
    return true;
  }
  for (;;) {
    double t;
    if (tx < ty) {
      t = tx, tx += tdx, cx += sx, x_face = true;
    } else {
      t = ty, ty += tdy, cy += sy, x_face = false;
    }
    if (t > max_t) return false;
    if (wall(cx, cy)) {
      t_hit = t;
      return true;
    }
  }
}

std::optional<RayHit> SceneRenderer::hitObject(std::size_t i, const Point3& o, const Point3& d) const {
  const SimObject& ob = world_.objects[i];
  // Into the object's frame: base centre at the origin, yaw removed.
  const double c = std::cos(-ob.yaw), s = std::sin(-ob.yaw);
  const double lx = c * (o.x - ob.position.x) - s * (o.y - ob.position.y),
               ly = s * (o.x - ob.position.x) + c * (o.y - ob.position.y);
  const double lz = o.z - ob.position.z;
  const double dx = c * d.x - s * d.y, dy = s * d.x + c * d.y, dz = d.z;
  const double hx = ob.size.x / 2, hy = ob.size.y / 2, h = ob.size.z;
  double t0 = 1e-9, t1 = kInf;
  int axis = -1;  // 0: x face, 1: y face, 2: top/bottom, 3: cylinder side
  auto slab = [&](double p, double dp, double lo, double hi, int ax) {
    if (std::abs(dp) < 1e-15) return p >= lo && p <= hi;
    double a = (lo - p) / dp, b = (hi - p) / dp;
    if (a > b) std::swap(a, b);
    if (a > t0) t0 = a, axis = ax;
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (ob.shape == SimObject::Shape::Box) {
    if (!slab(lx, dx, -hx, hx, 0) || !slab(ly, dy, -hy, hy, 1) || !slab(lz, dz, 0, h, 2)) return std::nullopt;
  } else {
    const double r = hx, a = dx * dx + dy * dy, b = 2 * (lx * dx + ly * dy), cc = lx * lx + ly * ly - r * r;
    if (a < 1e-15) {
      if (cc > 0) return std::nullopt;
    } else {
      const double disc = b * b - 4 * a * cc;
      if (disc < 0) return std::nullopt;
      const double q = std::sqrt(disc);
      const double ta = (-b - q) / (2 * a), tb = (-b + q) / (2 * a);
      if (ta > t0) t0 = ta, axis = 3;
      t1 = std::min(t1, tb);
      if (t0 > t1) return std::nullopt;
    }
    if (!slab(lz, dz, 0, h, 2)) return std::nullopt;
  }
  if (axis < 0 || t0 > t1) return std::nullopt;  // origin inside: not a visible surface
  const double px = lx + t0 * dx, py = ly + t0 * dy, pz = lz + t0 * dz;
  RayHit hit;
  hit.t = t0;
  hit.object = static_cast<int>(i);
  hit.colour = ob.colour;
  const double v = (h - pz) / h;
  if (!ob.texture.empty() && axis != 2) {
    // u runs to the right of a viewer facing the face (mirror-free for SIFT).
    double u = 0.5;
    if (axis == 0)
      u = px > 0 ? 0.5 + py / ob.size.y : 0.5 - py / ob.size.y;
    else if (axis == 1)
      u = py > 0 ? 0.5 - px / ob.size.x : 0.5 + px / ob.size.x;
    else {
      // Cylinders stand for rotationally symmetric objects (cups, tins): every side looks like
      // the texture, so u is the offset across the silhouette as this ray's origin sees it.
      const double fx = -lx, fy = -ly, fn = std::hypot(fx, fy);
      if (fn > 1e-12) u = 0.5 + (px * fy - py * fx) / fn / ob.size.x;
    }
    hit.colour = sample(ob.texture, u, v);
  } else if (axis == 2) {
    hit.colour =
        cv::Vec3b(static_cast<unsigned char>(ob.colour[0] * 0.8), static_cast<unsigned char>(ob.colour[1] * 0.8),
                  static_cast<unsigned char>(ob.colour[2] * 0.8));
  }
  return hit;
}

RayHit SceneRenderer::shadeEnvironment(const Point3& o, const Point3& d, double t_wall, bool wall_found,
                                       bool x_face) const {
  RayHit hit;
  double t_plane = kInf;
  cv::Vec3b plane_colour;
  if (d.z < 0)
    t_plane = -o.z / d.z, plane_colour = kFloor;
  else if (d.z > 0)
    t_plane = (world_.wall_height - o.z) / d.z, plane_colour = kCeiling;
  if (wall_found && t_wall <= t_plane) {
    hit.t = t_wall;
    hit.colour = x_face ? kWallX : kWallY;
  } else {
    hit.t = t_plane;
    hit.colour = plane_colour;
    if (d.z < 0) {  // a faint 1 m floor grid: texture for the eye, not for the detectors
      const double px = o.x + t_plane * d.x, py = o.y + t_plane * d.y;
      if (std::abs(px - std::round(px)) < 0.02 || std::abs(py - std::round(py)) < 0.02)
        hit.colour = cv::Vec3b(135, 150, 165);
    }
  }
  return hit;
}

RayHit SceneRenderer::nearestHit(const Point3& o, const Point3& d, double t_wall, bool wall_found, bool x_face) const {
  RayHit hit = shadeEnvironment(o, d, t_wall, wall_found, x_face);
  for (std::size_t i = 0; i < world_.objects.size(); ++i)
    if (auto h = hitObject(i, o, d); h && h->t < hit.t) hit = *h;
  return hit;
}

std::optional<RayHit> SceneRenderer::cast(const Point3& o, const Point3& d, double max_t) const {
  double tw = 0;
  bool xf = false;
  const bool found = firstWall(o.x, o.y, d.x, d.y, max_t, tw, xf);
  const RayHit hit = nearestHit(o, d, tw, found, xf);
  if (!(hit.t <= max_t)) return std::nullopt;
  return hit;
}

void CameraModel::validate() const {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096)
    throw InputError("camera: width and height must be in 1..4096");
  if (!(hfov_deg > 1 && hfov_deg < 170)) throw InputError("camera: hfov must be in (1, 170) degrees");
  if (!(max_range > 0)) throw InputError("camera: max_range must be > 0");
  if (!std::isfinite(mount_x) || !std::isfinite(mount_height))
    throw InputError("camera: mount_x and mount_height must be finite");
  if (!(noise_sigma >= 0) || !(depth_noise >= 0)) throw InputError("camera: noise and depth_noise must be >= 0");
}

RgbdFrame SceneRenderer::render(const Pose2D& robot, const CameraModel& cam, std::mt19937* rng) const {
  cam.validate();
  RgbdFrame f;
  f.bgr.create(cam.height, cam.width, CV_8UC3);
  f.depth.create(cam.height, cam.width, CV_32FC1);
  const Point3 o = cameraPosition(robot, cam);
  const double fwd_x = std::cos(robot.yaw), fwd_y = std::sin(robot.yaw);
  const double right_x = std::sin(robot.yaw), right_y = -std::cos(robot.yaw);
  const double fx = cam.fx(), fy = cam.fy(), cx = cam.cx(), cy = cam.cy();
  // Rays are forward + a * right + b * down, so t is the depth along the optical axis.
  const double max_horizontal = cam.max_range * std::sqrt(1 + std::pow(cam.width / (2 * fx), 2)) + 1.0;
  std::vector<double> t_wall(cam.width);
  std::vector<char> found(cam.width), x_face(cam.width);
  for (int u = 0; u < cam.width; ++u) {
    const double a = (u + 0.5 - cx) / fx;
    bool xf = false;
    found[u] = firstWall(o.x, o.y, fwd_x + a * right_x, fwd_y + a * right_y, max_horizontal, t_wall[u], xf);
    x_face[u] = xf;
  }
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int v = 0; v < cam.height; ++v) {
    const double b = (v + 0.5 - cy) / fy;
    auto* px = f.bgr.ptr<cv::Vec3b>(v);
    auto* dp = f.depth.ptr<float>(v);
    for (int u = 0; u < cam.width; ++u) {
      const double a = (u + 0.5 - cx) / fx;
      const Point3 d{fwd_x + a * right_x, fwd_y + a * right_y, -b};
      const RayHit hit = nearestHit(o, d, t_wall[u], found[u], x_face[u]);
      cv::Vec3b c = hit.colour;
      if (rng && cam.noise_sigma > 0)
        for (int k = 0; k < 3; ++k) c[k] = cv::saturate_cast<unsigned char>(c[k] + cam.noise_sigma * noise(*rng));
      px[u] = c;
      double depth = hit.t;
      if (rng && cam.depth_noise > 0) depth *= 1.0 + cam.depth_noise * noise(*rng);
      dp[u] = depth <= cam.max_range ? static_cast<float>(depth) : 0.0f;
    }
  }
  return f;
}

}  // namespace osp
