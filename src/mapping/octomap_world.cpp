#include "object_search_planner/mapping/octomap_world.h"

#include <octomap/AbstractOcTree.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {
// Many SLAM maps draw walls in the grey between the thresholds (unknown in trinary mode, e.g.
// Willow Garage): unknown cells within two cells of free space block the view as walls do.
bool blocksView(const OccupancyGrid& g, int cx, int cy, int occupied_value, bool unknown_boundary_blocks) {
  const int v = g.at(cx, cy);
  if (v >= occupied_value) return true;
  if (v >= 0 || !unknown_boundary_blocks) return false;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      if (g.inBounds(cx + dx, cy + dy) && g.at(cx + dx, cy + dy) >= 0 && g.at(cx + dx, cy + dy) < occupied_value)
        return true;
  return false;
}
}  // namespace

double OctomapWorld::voxelsFromGrid(const OccupancyGrid& g, double obstacle_height, double resolution,
                                    int occupied_value, bool unknown_boundary_blocks) {
  validateGrid(g);
  if (!std::isfinite(obstacle_height) || !(obstacle_height > 0) || !std::isfinite(resolution) || !(resolution > 0))
    return 0.0;  // fromGrid refuses these
  const double layers = std::ceil(obstacle_height / resolution);
  const double ratio = g.resolution / resolution;  // cell side in voxels
  if (ratio >= 1) {                                // sub x sub columns per blocking cell
    const double sub = std::ceil(ratio);
    double blocking = 0;
    for (int cy = 0; cy < g.height; ++cy)
      for (int cx = 0; cx < g.width; ++cx) blocking += blocksView(g, cx, cy, occupied_value, unknown_boundary_blocks);
    return blocking * sub * sub * layers;
  }
  // Cells finer than voxels: the columns of k x k cell blocks holding a blocking cell.
  const int k = std::max(1, static_cast<int>(std::lround(1.0 / ratio)));
  const std::size_t bw = static_cast<std::size_t>(g.width / k + 1), bh = static_cast<std::size_t>(g.height / k + 1);
  std::vector<bool> column(bw * bh, false);
  double columns = 0;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy / k) * bw + static_cast<std::size_t>(cx / k);
      if (column[c] || !blocksView(g, cx, cy, occupied_value, unknown_boundary_blocks)) continue;
      column[c] = true;
      ++columns;
    }
  return columns * layers;
}

OctomapWorld::OctomapWorld(double resolution) {
  if (!std::isfinite(resolution) || !(resolution > 0))
    throw InputError("octomap resolution: must be a finite number > 0");
  tree_ = std::make_shared<octomap::OcTree>(resolution);
}

OctomapWorld OctomapWorld::fromGrid(const OccupancyGrid& g, double obstacle_height, double resolution,
                                    int occupied_value, bool unknown_boundary_blocks) {
  validateGrid(g);
  if (!std::isfinite(obstacle_height) || !(obstacle_height > 0))
    throw InputError("obstacle_height: must be a finite number > 0");
  OctomapWorld w(resolution);
  // Sample each occupied cell at the octree's resolution so thin walls stay closed; the samples
  // per cell are bounded, so a far finer voxel than cell is refused rather than run for hours.
  constexpr double kMaxSamplesPerAxis = 100;
  if (g.resolution / resolution > kMaxSamplesPerAxis || obstacle_height / resolution > kMaxSamplesPerAxis * 10)
    throw InputError("octomap_resolution: " + std::to_string(resolution) + " m is too fine for map cells of " +
                     std::to_string(g.resolution) + " m and obstacle_height " + std::to_string(obstacle_height) + " m");
  const int sub = std::max(1, static_cast<int>(std::ceil(g.resolution / resolution)));
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      if (!blocksView(g, cx, cy, occupied_value, unknown_boundary_blocks)) continue;
      for (int sy = 0; sy < sub; ++sy)
        for (int sx = 0; sx < sub; ++sx) {
          const double gx = (cx + (sx + 0.5) / sub) * g.resolution, gy = (cy + (sy + 0.5) / sub) * g.resolution;
          const double c = std::cos(g.origin.yaw), s = std::sin(g.origin.yaw);
          const double x = g.origin.x + c * gx - s * gy, y = g.origin.y + s * gx + c * gy;
          for (double z = resolution / 2; z < obstacle_height; z += resolution)
            w.tree_->updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)),
                                true, true);
        }
    }
  w.tree_->updateInnerOccupancy();
  return w;
}

OctomapWorld OctomapWorld::fromFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": cannot open octomap file");
  OctomapWorld w(0.1);
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".bt") {
    if (!w.tree_->readBinary(path)) throw InputError(path + ": not a readable binary OcTree (.bt)");
  } else if (ext == ".ot") {
    std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(path));
    auto* oc = dynamic_cast<octomap::OcTree*>(t.get());
    if (!oc) throw InputError(path + ": not an OcTree (.ot)");
    t.release();
    w.tree_.reset(oc);
  } else {
    throw InputError(path + ": unknown octomap format (expected .bt or .ot)");
  }
  return w;
}

OctomapWorld OctomapWorld::clone() const {
  OctomapWorld w(tree_->getResolution());
  w.tree_ = std::make_shared<octomap::OcTree>(*tree_);
  return w;
}

void OctomapWorld::insertCloud(const std::vector<Point3>& points, const Point3& o, double max_range) {
  octomap::Pointcloud cloud;
  for (const Point3& p : points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      cloud.push_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
  tree_->insertPointCloud(
      cloud, octomap::point3d(static_cast<float>(o.x), static_cast<float>(o.y), static_cast<float>(o.z)), max_range);
}

bool OctomapWorld::lineOfSight(const Point3& eye, const Point3& target, double ignore_radius,
                               bool ignore_unknown) const {
  const octomap::point3d from(static_cast<float>(eye.x), static_cast<float>(eye.y), static_cast<float>(eye.z));
  const octomap::point3d to(static_cast<float>(target.x), static_cast<float>(target.y), static_cast<float>(target.z));
  const octomap::point3d dir = to - from;
  const double length = dir.norm();
  const double reach = length - ignore_radius;  // voxels within ignore_radius of the target are the object
  if (reach <= 0) return true;
  octomap::point3d end;
  if (tree_->castRay(from, dir, end, ignore_unknown, reach)) return (end - to).norm() <= ignore_radius;
  if (ignore_unknown) return true;
  // castRay stopped early: at an unknown voxel (blocked) or at the range limit (clear).
  return (end - from).norm() >= reach - tree_->getResolution();
}

}  // namespace osp
