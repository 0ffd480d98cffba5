#include "object_search_planner/sim/sim_world.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& p, const fs::path& file_dir, const std::string& package_dir) {
  if (fs::path(p).is_absolute()) return p;
  if (fs::exists(file_dir / p)) return (file_dir / p).string();
  return (fs::path(package_dir) / p).string();
}

double finite(const YAML::Node& n, const std::string& field) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(field + ": expected a number");
  }
  if (!std::isfinite(v)) throw InputError(field + ": must be finite");
  return v;
}

}  // namespace

const SimObject* SimWorld::find(const std::string& id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

SimWorld readSimWorld(const std::string& path, const std::string& package_dir) {
  YAML::Node root;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory");
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
  if (!root.IsMap()) throw InputError(path + ": expected a map with map, start and objects");
  const fs::path dir = fs::path(path).parent_path();
  SimWorld w;
  w.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  if (!root["map"]) throw InputError(path + ": map: missing (a map_server YAML)");
  w.map_yaml = resolve(root["map"].as<std::string>(), dir, package_dir);
  if (fs::is_directory(w.map_yaml, ec)) throw InputError(path + ": map: " + w.map_yaml + ": is a directory");
  w.grid = readMapServerYaml(w.map_yaml);
  if (root["wall_height"]) w.wall_height = finite(root["wall_height"], path + ": wall_height");
  if (!(w.wall_height > 0)) throw InputError(path + ": wall_height: must be > 0");
  const YAML::Node s = root["start"];
  if (!s || !s["x"] || !s["y"]) throw InputError(path + ": start: expected {x, y, yaw}");
  w.start = {finite(s["x"], path + ": start.x"), finite(s["y"], path + ": start.y"),
             s["yaw"] ? finite(s["yaw"], path + ": start.yaw") : 0.0};
  Cell c;
  if (!w.grid.worldToCell(w.start.x, w.start.y, c)) throw InputError(path + ": start: outside the map");
  const YAML::Node objs = root["objects"];
  if (!objs || !objs.IsSequence()) throw InputError(path + ": objects: expected a list");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const YAML::Node n = objs[i];
    const std::string where = path + ": objects[" + std::to_string(i) + "]";
    SimObject o;
    try {
      o.id = n["id"].as<std::string>();
      o.label = n["label"].as<std::string>();
    } catch (const YAML::Exception&) {
      throw InputError(where + ": id and label are required strings");
    }
    if (!ids.insert(o.id).second) throw InputError(where + ": duplicate id '" + o.id + "'");
    const std::string role = n["role"] ? n["role"].as<std::string>() : "target";
    if (role != "target" && role != "decoy") throw InputError(where + ".role: 'target' or 'decoy', not '" + role + "'");
    o.decoy = role == "decoy";
    const std::string shape = n["shape"] ? n["shape"].as<std::string>() : "box";
    if (shape == "box")
      o.shape = SimObject::Shape::Box;
    else if (shape == "cylinder")
      o.shape = SimObject::Shape::Cylinder;
    else
      throw InputError(where + ".shape: 'box' or 'cylinder', not '" + shape + "'");
    o.position = {finite(n["x"], where + ".x"), finite(n["y"], where + ".y"),
                  n["z"] ? finite(n["z"], where + ".z") : 0.0};
    if (n["yaw"]) o.yaw = finite(n["yaw"], where + ".yaw");
    if (const YAML::Node sz = n["size"]) {
      if (!sz.IsSequence() || sz.size() != 3) throw InputError(where + ".size: expected [x, y, z] in m");
      o.size = {finite(sz[0], where + ".size"), finite(sz[1], where + ".size"), finite(sz[2], where + ".size")};
    }
    if (!(o.size.x > 0 && o.size.y > 0 && o.size.z > 0)) throw InputError(where + ".size: every extent must be > 0");
    if (!w.grid.worldToCell(o.position.x, o.position.y, c))
      throw InputError(where + ": (" + std::to_string(o.position.x) + ", " + std::to_string(o.position.y) +
                       ") is outside the map");
    if (const YAML::Node col = n["colour"]) {
      if (!col.IsSequence() || col.size() != 3) throw InputError(where + ".colour: expected [r, g, b] in 0..255");
      for (int k = 0; k < 3; ++k) {
        const double v = finite(col[k], where + ".colour");
        if (v < 0 || v > 255) throw InputError(where + ".colour: components in 0..255");
        o.colour[2 - k] = static_cast<unsigned char>(v);
      }
    }
    if (const YAML::Node t = n["texture"]) {
      const std::string f = resolve(t.as<std::string>(), dir, package_dir);
      o.texture = cv::imread(f, cv::IMREAD_COLOR);
      if (o.texture.empty()) throw InputError(where + ".texture: cannot read " + f);
      if (const YAML::Node tint = n["tint"]) {  // [r, g, b] gains, e.g. to colour a grey texture
        if (!tint.IsSequence() || tint.size() != 3) throw InputError(where + ".tint: expected [r, g, b] gains");
        const cv::Scalar gain(finite(tint[2], where + ".tint"), finite(tint[1], where + ".tint"),
                              finite(tint[0], where + ".tint"));
        cv::multiply(o.texture, gain, o.texture);
      }
      // A decoy wears a target's colours without its texture: blur them away.
      const int blur = n["texture_blur"] ? n["texture_blur"].as<int>() : 0;
      if (blur < 0) throw InputError(where + ".texture_blur: must be >= 0 px");
      if (blur > 0) cv::GaussianBlur(o.texture, o.texture, cv::Size(0, 0), blur);
      if (!n["colour"]) {
        const cv::Scalar mean = cv::mean(o.texture);
        o.colour = cv::Vec3b(static_cast<unsigned char>(mean[0]), static_cast<unsigned char>(mean[1]),
                             static_cast<unsigned char>(mean[2]));
      }
    }
    w.objects.push_back(std::move(o));
  }
  return w;
}

}  // namespace osp
