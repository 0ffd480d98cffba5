#include "object_search_planner/io/planner_params.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {

YAML::Node load(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
}

template <typename T>
void get(const YAML::Node& root, const char* key, T& value, const std::string& path) {
  const YAML::Node n = root[key];
  if (!n) return;
  try {
    value = n.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(path + ":" + std::to_string(n.Mark().line + 1) + ": " + key + ": wrong type");
  }
  if constexpr (std::is_floating_point_v<T>)
    if (!std::isfinite(value)) throw InputError(path + ": " + key + ": must be finite");
}

}  // namespace

ProblemBuildOptions readBuildOptions(const std::string& path) {
  const YAML::Node r = load(path);
  if (!r.IsMap()) throw InputError(path + ": expected a mapping of parameters");
  ProblemBuildOptions o;
  get(r, "speed", o.speed, path);
  get(r, "angular_speed", o.angular_speed, path);
  get(r, "robot_radius", o.traversability.robot_radius, path);
  get(r, "allow_unknown", o.traversability.allow_unknown, path);
  get(r, "planning_resolution", o.paths.planning_resolution, path);
  double cells = static_cast<double>(o.paths.max_planning_cells);
  get(r, "max_planning_cells", cells, path);
  if (!(cells >= 1)) throw InputError(path + ": max_planning_cells: must be >= 1");
  o.paths.max_planning_cells = static_cast<std::size_t>(cells);
  get(r, "obstacle_height", o.obstacle_height, path);
  get(r, "octomap_resolution", o.octomap_resolution, path);
  ViewpointParams& v = o.viewpoints;
  get(r, "min_range", v.min_range, path);
  get(r, "max_range", v.max_range, path);
  get(r, "range_step", v.range_step, path);
  get(r, "angle_step", v.angle_step_deg, path);
  get(r, "sensor_height", v.sensor_height, path);
  get(r, "object_radius", v.object_radius, path);
  get(r, "ignore_unknown", v.ignore_unknown, path);
  get(r, "optimal_range", v.optimal_range, path);
  get(r, "range_sigma", v.range_sigma, path);
  get(r, "max_elevation", v.max_elevation_deg, path);
  get(r, "p_max", v.p_max, path);
  get(r, "min_p_success", v.min_p_success, path);
  get(r, "use_detection_score", v.use_detection_score, path);
  get(r, "observe_time", v.observe_time, path);
  get(r, "max_viewpoints_per_object", v.max_viewpoints_per_object, path);
  get(r, "max_viewpoints_total", v.max_viewpoints_total, path);
  get(r, "min_separation", v.min_separation_deg, path);
  get(r, "skip_candidates_in_obstacles", v.skip_candidates_in_obstacles, path);
  try {
    validateBuildOptions(o);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return o;
}

CandidatesFile readCandidatesFile(const std::string& path) {
  const YAML::Node r = load(path);
  if (!r.IsMap()) throw InputError(path + ": expected a mapping with frame_id, start and candidates");
  CandidatesFile f;
  get(r, "frame_id", f.frame_id, path);
  if (const YAML::Node s = r["start"]) {
    if (!s.IsMap()) throw InputError(path + ": start: expected {x, y, yaw}");
    get(s, "x", f.start.x, path);
    get(s, "y", f.start.y, path);
    get(s, "yaw", f.start.yaw, path);
  }
  const YAML::Node cs = r["candidates"];
  if (!cs || !cs.IsSequence()) throw InputError(path + ": candidates: expected a list");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const YAML::Node c = cs[i];
    const std::string where = "candidates[" + std::to_string(i) + "]";
    if (!c.IsMap() || !c["id"]) throw InputError(path + ": " + where + ".id: missing");
    Candidate k;
    k.id = c["id"].as<std::string>();
    if (!ids.insert(k.id).second) throw InputError(path + ": " + where + ".id: duplicate id '" + k.id + "'");
    k.label = c["label"] ? c["label"].as<std::string>() : k.id;
    // Non-finite positions are kept: the builder reports and skips such a candidate.
    auto num = [&](const char* key, double fallback) {
      const YAML::Node n = c[key];
      if (!n) return fallback;
      try {
        return n.as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(path + ": " + where + "." + key + ": expected a number");
      }
    };
    if (!c["x"] || !c["y"]) throw InputError(path + ": " + where + ": x and y are required");
    k.x = num("x", 0);
    k.y = num("y", 0);
    k.z = num("z", 0.5);
    k.score = num("score", 1.0);
    k.reward = num("reward", 1.0);
    if (!(k.score >= 0 && k.score <= 1)) throw InputError(path + ": " + where + ".score: must be in [0, 1]");
    if (!(k.reward > 0) || !std::isfinite(k.reward)) throw InputError(path + ": " + where + ".reward: must be > 0");
    f.candidates.push_back(k);
  }
  return f;
}

}  // namespace osp
