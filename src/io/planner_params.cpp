#include "object_search_planner/io/planner_params.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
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

/// One table entry's YAML value as the table's type (YAML scalars carry no type of their own).
template <typename P>
ParamValue yamlValue(const YAML::Node& n, const ParamSpecOf<P>& spec) {
  switch (spec.type) {
    case ParamType::Bool: return n.as<bool>();
    case ParamType::Int: try { return n.as<long long>();
      } catch (const YAML::Exception&) {
        return n.as<double>();  // 1.5e5; setParam refuses a fraction
      }
    case ParamType::Double: return n.as<double>();
    case ParamType::String: return n.as<std::string>();
  }
  throw InputError(std::string(spec.name) + ": unknown type");
}

// The node's ~start ([x, y] or [x, y, yaw]): a list, so outside the table, but a planner parameter.
void checkStart(const YAML::Node& n, const std::string& path) {
  const std::string where = path + ":" + std::to_string(n.Mark().line + 1) + ": start: ";
  if (!n.IsSequence() || n.size() < 2 || n.size() > 3) throw InputError(where + "expected [x, y] or [x, y, yaw]");
  for (const auto& v : n) {
    double d = 0;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where + "expected numbers");
    }
    if (!std::isfinite(d)) throw InputError(where + "must be finite");
  }
}

// The table's keys of `r` (a mapping) into P; keys of neither the table nor P's lists are listed
// in unknown_keys when given.
template <typename P>
P readTableKeys(const YAML::Node& r, const std::string& path, std::vector<std::string>* unknown_keys) {
  P params;
  for (const ParamSpecOf<P>& spec : paramTable<P>()) {
    const YAML::Node n = r[spec.name];
    if (!n) continue;
    const std::string where = path + ":" + std::to_string(n.Mark().line + 1) + ": ";
    ParamValue value;
    try {
      value = yamlValue(n, spec);
    } catch (const YAML::Exception&) {
      throw InputError(where + spec.name + ": wrong type");
    }
    try {
      setParam(params, spec, value);
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
  }
  if (unknown_keys) {
    const std::vector<std::string>& lists = listParamNames<P>();
    for (const auto& kv : r) {
      const std::string key = kv.first.as<std::string>();
      if (!findParamOf<P>(key) && std::find(lists.begin(), lists.end(), key) == lists.end())
        unknown_keys->push_back(key);
    }
  }
  return params;
}

// The file's mapping, or its `section` when it has one (a file of several nodes' parameters).
// yaml-cpp keeps the first of two equal keys: a bad value behind a good one would pass --check.
void requireUniqueKeys(const YAML::Node& map, const std::string& path) {
  std::set<std::string> seen;
  for (const auto& kv : map)
    if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second)
      throw InputError(path + ":" + std::to_string(kv.first.Mark().line + 1) + ": " + kv.first.Scalar() +
                       ": duplicate key");
}

YAML::Node nodeSection(const std::string& path, const char* section) {
  YAML::Node r = load(path);
  if (!r.IsMap()) throw InputError(path + ": expected a mapping of parameters");
  requireUniqueKeys(r, path);
  if (r[section] && r[section].IsMap()) {
    r = r[section];
    requireUniqueKeys(r, path);
  }
  return r;
}

template <typename P>
P readNodeParams(const std::string& path, const char* section, std::vector<std::string>* unknown_keys) {
  const P params = readTableKeys<P>(nodeSection(path, section), path, unknown_keys);
  try {
    validateParams(params);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return params;
}

}  // namespace

PlannerParams readPlannerParams(const std::string& path, std::vector<std::string>* unknown_keys) {
  // A file of several nodes' parameters (config/demo.yaml): the planner's own section.
  const YAML::Node r = nodeSection(path, "object_search_planner");
  PlannerParams params = readTableKeys<PlannerParams>(r, path, unknown_keys);
  if (const YAML::Node start = r["start"]) checkStart(start, path);
  try {
    validatePlannerParams(params);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return params;
}

ExecutorParams readExecutorParams(const std::string& path, std::vector<std::string>* unknown_keys) {
  return readNodeParams<ExecutorParams>(path, "object_search_executor", unknown_keys);
}

IdentifierParams readIdentifierParams(const std::string& path, std::vector<std::string>* unknown_keys) {
  return readNodeParams<IdentifierParams>(path, "object_search_identifier", unknown_keys);
}

ProblemBuildOptions readBuildOptions(const std::string& path) { return readPlannerParams(path).build; }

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
    if (!validCandidateReward(k.reward))
      throw InputError(path + ": " + where + ".reward: must be in " + kCandidateRewardRange);
    f.candidates.push_back(k);
  }
  return f;
}

}  // namespace osp
