#include "object_search_planner/mapping/occupancy_grid.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace fs = std::filesystem;

bool OccupancyGrid::worldToCell(double x, double y, Cell& cell) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const double c = std::cos(origin.yaw), s = std::sin(origin.yaw);
  const double dx = x - origin.x, dy = y - origin.y;
  const double gx = c * dx + s * dy, gy = -s * dx + c * dy;  // into the grid frame
  cell.x = static_cast<int>(std::floor(gx / resolution));
  cell.y = static_cast<int>(std::floor(gy / resolution));
  return inBounds(cell.x, cell.y);
}

void OccupancyGrid::cellCenter(int cx, int cy, double& x, double& y) const {
  const double gx = (cx + 0.5) * resolution, gy = (cy + 0.5) * resolution;
  const double c = std::cos(origin.yaw), s = std::sin(origin.yaw);
  x = origin.x + c * gx - s * gy;
  y = origin.y + s * gx + c * gy;
}

void validateGrid(const OccupancyGrid& g) {
  if (g.width <= 0 || g.height <= 0) throw InputError("map: width and height must be > 0");
  if (!std::isfinite(g.resolution) || !(g.resolution > 0))
    throw InputError("map: resolution must be a finite number > 0");
  if (g.resolution < kMinMapResolution || g.resolution > kMaxMapResolution)
    throw InputError("map: resolution " + std::to_string(g.resolution) + " m is outside [0.001, 100] m per cell");
  if (!std::isfinite(g.origin.x) || !std::isfinite(g.origin.y) || !std::isfinite(g.origin.yaw))
    throw InputError("map: origin must be finite");
  if (g.data.size() != static_cast<std::size_t>(g.width) * g.height)
    throw InputError("map: data has " + std::to_string(g.data.size()) + " cells, expected width x height = " +
                     std::to_string(static_cast<std::size_t>(g.width) * g.height));
}

namespace {

double yamlNumber(const YAML::Node& root, const char* key, const std::string& file, bool required, double fallback) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required) throw InputError(file + ": " + key + ": missing");
    return fallback;
  }
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw InputError(file + ": " + key + ": must be finite");
    return v;
  } catch (const YAML::Exception&) {
    throw InputError(file + ": " + key + ": expected a number");
  }
}

}  // namespace

OccupancyGrid readMapServerYaml(const std::string& yaml_path, std::vector<std::string>* warnings) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw InputError(yaml_path + ": cannot open map file");
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(yaml_path + ": expected a map_server YAML mapping");
  if (!root["image"] || !root["image"].IsScalar()) throw InputError(yaml_path + ": image: missing");
  OccupancyGrid g;
  g.resolution = yamlNumber(root, "resolution", yaml_path, true, 0);
  if (!(g.resolution >= kMinMapResolution && g.resolution <= kMaxMapResolution))
    throw InputError(yaml_path + ": resolution: " + std::to_string(g.resolution) +
                     " m is outside [0.001, 100] m per cell");
  const YAML::Node origin = root["origin"];
  if (!origin || !origin.IsSequence() || origin.size() != 3)
    throw InputError(yaml_path + ": origin: expected [x, y, yaw]");
  try {
    g.origin = {origin[0].as<double>(), origin[1].as<double>(), origin[2].as<double>()};
  } catch (const YAML::Exception&) {
    throw InputError(yaml_path + ": origin: expected three numbers");
  }
  const bool negate = yamlNumber(root, "negate", yaml_path, false, 0) != 0;
  const double occ = yamlNumber(root, "occupied_thresh", yaml_path, false, 0.65);
  const double fre = yamlNumber(root, "free_thresh", yaml_path, false, 0.196);
  if (!(fre >= 0 && fre < occ && occ <= 1))
    throw InputError(yaml_path + ": free_thresh/occupied_thresh: need 0 <= free < occupied <= 1");
  const std::string mode = root["mode"] ? root["mode"].as<std::string>() : "trinary";
  if (mode != "trinary" && mode != "scale" && mode != "raw")
    throw InputError(yaml_path + ": mode: '" + mode + "' is not trinary, scale or raw");

  // Resolve the image as map_server does, with a fallback for absolute paths from other machines.
  fs::path image = root["image"].as<std::string>();
  const fs::path dir = fs::path(yaml_path).parent_path();
  if (image.is_relative()) {
    image = dir / image;
  } else if (!fs::exists(image)) {
    const fs::path beside = dir / image.filename();
    if (!fs::exists(beside))
      throw InputError(yaml_path + ": image: " + image.string() + " does not exist (nor " + beside.string() + ")");
    if (warnings)
      warnings->push_back(yaml_path + ": image " + image.string() + " does not exist; using " + beside.string());
    image = beside;
  }
  // OpenCV's decoders print their complaint on std::cerr before returning an empty image: it
  // goes into the one-line error instead of before it.
  std::ostringstream decoder_says;
  cv::Mat img;
  {
    static std::mutex cerr_mutex;
    const std::lock_guard<std::mutex> lock(cerr_mutex);
    std::streambuf* const cerr_buf = std::cerr.rdbuf(decoder_says.rdbuf());
    try {
      img = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {  // e.g. a header claiming more pixels than OpenCV reads
      std::cerr.rdbuf(cerr_buf);
      throw InputError(yaml_path + ": image: cannot read " + image.string() + " (OpenCV: " + e.err + ")");
    } catch (...) {
      std::cerr.rdbuf(cerr_buf);
      throw;
    }
    std::cerr.rdbuf(cerr_buf);
  }
  if (img.empty()) {
    std::string why = decoder_says.str();
    const auto error_at = why.find("error: ");
    if (error_at != std::string::npos) why = why.substr(error_at + 7);
    why = why.substr(0, why.find('\n'));
    throw InputError(yaml_path + ": image: cannot read " + image.string() + (why.empty() ? "" : " (" + why + ")"));
  }
  if (img.depth() != CV_8U) throw InputError(yaml_path + ": image: expected 8-bit pixels");
  g.width = img.cols;
  g.height = img.rows;
  g.data.assign(static_cast<std::size_t>(g.width) * g.height, -1);
  const int ch = img.channels();
  for (int r = 0; r < img.rows; ++r) {
    const std::uint8_t* row = img.ptr<std::uint8_t>(r);
    for (int c = 0; c < img.cols; ++c) {
      const std::uint8_t* px = row + c * ch;
      // Colour channels averaged (the alpha channel excluded); transparent pixels are unknown.
      const int colour_channels = ch == 4 || ch == 2 ? ch - 1 : ch;
      double sum = 0;
      for (int k = 0; k < colour_channels; ++k) sum += px[k];
      const double avg = sum / colour_channels;
      const bool transparent = (ch == 4 || ch == 2) && px[ch - 1] == 0;
      std::int8_t value;
      if (mode == "raw") {
        value = static_cast<std::int8_t>(std::lround(avg) > 100 ? -1 : std::lround(avg));
      } else {
        const double p = negate ? avg / 255.0 : (255.0 - avg) / 255.0;
        if (transparent)
          value = -1;
        else if (p > occ)
          value = 100;
        else if (p < fre)
          value = 0;
        else if (mode == "scale")
          value = static_cast<std::int8_t>(std::lround(99.0 * (p - fre) / (occ - fre)));
        else
          value = -1;
      }
      // Image row 0 is the top of the map; grid row 0 is the bottom.
      g.data[static_cast<std::size_t>(img.rows - 1 - r) * g.width + c] = value;
    }
  }
  validateGrid(g);
  return g;
}

std::vector<std::uint8_t> traversableMask(const OccupancyGrid& g, const TraversabilityOptions& o) {
  validateGrid(g);
  if (!std::isfinite(o.robot_radius) || o.robot_radius < 0)
    throw InputError("robot_radius: must be a finite number >= 0");
  cv::Mat free_space(g.height, g.width, CV_8U);  // 0 at obstacles: distanceTransform measures to them
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) free_space.at<std::uint8_t>(y, x) = g.at(x, y) >= o.occupied_value ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(free_space, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<std::uint8_t> mask(g.data.size(), 0);
  const float radius_cells = static_cast<float>(o.robot_radius / g.resolution);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const std::int8_t v = g.at(x, y);
      const bool known_ok = v >= 0 ? v < o.occupied_value : o.allow_unknown;
      mask[static_cast<std::size_t>(y) * g.width + x] = known_ok && dist.at<float>(y, x) > radius_cells;
    }
  return mask;
}

}  // namespace osp
