#include "object_search_planner/io/parameter_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/solver.h"

namespace osp {

namespace {

constexpr double kInf = 1e300;
const NumberRange kAny{};
const NumberRange kPositive{0, kInf, true, false};
const NumberRange kNonNegative{0, kInf, false, false};
const NumberRange kAtLeastOne{1, kInf, false, false};

// "solver: unknown ..."; the node refuses dmdp-lp (an offline diagnostic), so its default may not be that.
void checkSolver(const std::string& name) {
  makeSolver(name);
  if (name == "dmdp-lp")
    throw InputError("solver: dmdp-lp is an offline diagnostic (object_search_solve), not a planner node solver");
}

void checkCbcFault(const std::string& fault) {
  SolveOptions o;
  o.inject_cbc_fault = fault;
  validateOptions(o);
}

#define OSP_FIELD(path) #path, [](PlannerParams & p) -> FieldRef { return &p.path; }

std::vector<ParamSpec> makeTable() {
  using T = ParamType;
  return {
      {"map_frame", T::String, "", kAny, "frame of the map; candidates are transformed into it", OSP_FIELD(map_frame)},
      {"base_frame", T::String, "", kAny, "robot frame; `map_frame -> base_frame` from tf2 is the start",
       OSP_FIELD(base_frame)},
      {"start_from_tf", T::Bool, "", kAny,
       "false: the start is `~start` ([x, y, yaw], not in this table) or the map origin", OSP_FIELD(start_from_tf)},
      {"solver", T::String, "", kAny, "the solver of a call whose `solver` is \"\"", OSP_FIELD(solver), checkSolver,
       "auto, dp, compact-milp, heuristic, dmdp-milp, adaptive, adaptive-milp"},
      {"planning_timeout", T::Double, "s", NumberRange{0, kMaxTimeLimitS, true, false},
       "wall-clock limit of a whole call: waiting, building the problem, solving and publishing",
       OSP_FIELD(planning_timeout)},
      {"max_memory_mb", T::Int, "MiB", kAtLeastOne,
       "memory limit of a call: the solvers' storage (DP labels, adaptive value pieces, DMDP, CBC/CLP children) and "
       "the map (refused when its planning parts would exceed it); a solver stopped by it answers its best plan, "
       "marked not proven",
       OSP_FIELD(max_memory_mb)},
      {"candidate_tf_timeout", T::Double, "s", kNonNegative,
       "how long a candidates message waits for its transform (one lookup per message)",
       OSP_FIELD(candidate_tf_timeout)},
      {"inject_cbc_fault", T::String, "", kAny,
       "tests only: `abort`, `segfault` or `hang` makes every CBC child do that", OSP_FIELD(inject_cbc_fault),
       checkCbcFault, "\"\", abort, segfault, hang"},
      {"replan_on_result", T::Bool, "", kAny,
       "replan on every ObservationResult with budget minus (ROS) time since the last call, ending where that call's "
       "plan ended",
       OSP_FIELD(replan_on_result)},
      {"dump_dir", T::String, "", kAny, "write problem YAML + plan JSON of every plan here (\"\" = off)",
       OSP_FIELD(dump_dir)},
      {"adaptive_viewpoints_per_object", T::Int, "", kAtLeastOne,
       "`adaptive`/`adaptive-milp` keep each object's most probable viewpoints (their state space grows ~2^viewpoints)",
       OSP_FIELD(adaptive_viewpoints_per_object)},
      {"max_looks", T::Int, "", kNonNegative,
       "`adaptive`/`adaptive-milp`: observations of one object at most (0 = no cap)", OSP_FIELD(max_looks)},
      {"speed", T::Double, "m/s", kPositive,
       "travel time = grid path length / speed + turn / `angular_speed`; the length is never below the straight line",
       OSP_FIELD(build.speed)},
      {"angular_speed", T::Double, "rad/s", kPositive,
       "each leg turns on the spot to face the next point (the straight bearing), then to the viewpoint's yaw (the "
       "robot's yaw "
       "for the start; into the end only the first turn)",
       OSP_FIELD(build.angular_speed)},
      {"robot_radius", T::Double, "m", kNonNegative, "obstacle inflation (distance transform)",
       OSP_FIELD(build.traversability.robot_radius)},
      {"allow_unknown", T::Bool, "", kAny, "unknown cells traversable", OSP_FIELD(build.traversability.allow_unknown)},
      {"planning_resolution", T::Double, "m", kNonNegative,
       "planning grid; 0: the map's, coarsened by an integer factor above `max_planning_cells`",
       OSP_FIELD(build.paths.planning_resolution)},
      {"max_planning_cells", T::Int, "", kAtLeastOne, "automatic coarsening keeps the planning grid below this",
       OSP_FIELD(build.paths.max_planning_cells)},
      {"obstacle_height", T::Double, "m", kPositive,
       "walls of the 2D map extruded into the OcTree (unknown cells bordering free space too)",
       OSP_FIELD(build.obstacle_height)},
      {"octomap_resolution", T::Double, "m", kPositive, "OcTree voxel size", OSP_FIELD(build.octomap_resolution)},
      {"min_range", T::Double, "m", kNonNegative, "innermost viewpoint ring around a candidate (<= `max_range`)",
       OSP_FIELD(build.viewpoints.min_range)},
      {"max_range", T::Double, "m", kPositive, "outermost viewpoint ring", OSP_FIELD(build.viewpoints.max_range)},
      {"range_step", T::Double, "m", kPositive, "between viewpoint rings", OSP_FIELD(build.viewpoints.range_step)},
      {"angle_step", T::Double, "deg", kPositive, "between poses on a ring",
       OSP_FIELD(build.viewpoints.angle_step_deg)},
      {"sensor_height", T::Double, "m", kAny, "camera height, origin of the line-of-sight ray",
       OSP_FIELD(build.viewpoints.sensor_height)},
      {"object_radius", T::Double, "m", kNonNegative, "voxels this close to the candidate are the object itself",
       OSP_FIELD(build.viewpoints.object_radius)},
      {"ignore_unknown", T::Bool, "", kAny, "unknown voxels do not block the view",
       OSP_FIELD(build.viewpoints.ignore_unknown)},
      {"optimal_range", T::Double, "m", kAny,
       "`p = p_max exp(-(d - optimal_range)^2 / (2 range_sigma^2)) cos(elevation)` [* score]",
       OSP_FIELD(build.viewpoints.optimal_range)},
      {"range_sigma", T::Double, "m", kPositive, "fall-off of p with distance (see `optimal_range`)",
       OSP_FIELD(build.viewpoints.range_sigma)},
      {"max_elevation",
       T::Double,
       "deg",
       {0, 90, true, false},
       "steeper views rejected",
       OSP_FIELD(build.viewpoints.max_elevation_deg)},
      {"p_max",
       T::Double,
       "",
       {0, 1, true, false},
       "p of a view at `optimal_range`, level",
       OSP_FIELD(build.viewpoints.p_max)},
      {"min_p_success",
       T::Double,
       "",
       {0, 1, false, false},
       "weaker viewpoints dropped",
       OSP_FIELD(build.viewpoints.min_p_success)},
      {"use_detection_score", T::Bool, "", kAny, "multiply p by the detector's score",
       OSP_FIELD(build.viewpoints.use_detection_score)},
      {"observe_time", T::Double, "s", kNonNegative, "per observation", OSP_FIELD(build.viewpoints.observe_time)},
      {"max_viewpoints_per_object", T::Int, "", kAtLeastOne, "best ones kept, at least `min_separation` apart",
       OSP_FIELD(build.viewpoints.max_viewpoints_per_object)},
      {"max_viewpoints_total", T::Int, "", kAtLeastOne,
       "per problem; above it every object keeps its best viewpoint, then its second best, ... (said in `message`): "
       "the "
       "travel-time matrix grows with its square",
       OSP_FIELD(build.viewpoints.max_viewpoints_total)},
      {"min_separation", T::Double, "deg", kNonNegative, "bearing between two kept viewpoints of one candidate",
       OSP_FIELD(build.viewpoints.min_separation_deg)},
      {"skip_candidates_in_obstacles", T::Bool, "", kAny, "candidates in an occupied map cell are skipped (reported)",
       OSP_FIELD(build.viewpoints.skip_candidates_in_obstacles)},
  };
}

#undef OSP_FIELD

std::string fail(const ParamSpec& s, const std::string& why) { return std::string(s.name) + ": " + why; }

const char* typeName(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "true or false";
    case ParamType::Int: return "an integer";
    case ParamType::Double: return "a number";
    case ParamType::String: return "a string";
  }
  return "";
}

void checkNumber(const ParamSpec& s, double v) {
  if (!s.range.contains(v)) {
    const bool interval = s.range.lo > -kInf && s.range.hi < kInf;
    throw InputError(fail(s, "must be " +
                                 std::string(interval                     ? "in "
                                             : s.range.text() == "finite" ? ""
                                                                          : "a finite number ") +
                                 s.range.text()));
  }
}

}  // namespace

bool NumberRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  return hi_open ? v < hi : v <= hi;
}

std::string NumberRange::text() const {
  auto num = [](double v) { return formatParamValue(v); };
  const bool has_lo = lo > -kInf, has_hi = hi < kInf;
  if (has_lo && has_hi) return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + num(hi);
  return "finite";
}

const std::vector<ParamSpec>& plannerParamTable() {
  static const std::vector<ParamSpec> table = makeTable();
  return table;
}

std::vector<std::string> unknownPrivateParams(const std::vector<std::string>& names, const std::string& ns) {
  const std::string prefix = ns + (ns.empty() || ns.back() != '/' ? "/" : "");
  std::vector<std::string> unknown;
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string key = full.substr(prefix.size(), full.find('/', prefix.size()) - prefix.size());
    if (key.empty() || key == "start" || findParam(key)) continue;
    if (std::find(unknown.begin(), unknown.end(), key) == unknown.end()) unknown.push_back(key);
  }
  return unknown;
}

const ParamSpec* findParam(const std::string& name) {
  for (const ParamSpec& s : plannerParamTable())
    if (name == s.name) return &s;
  return nullptr;
}

ParamValue paramValue(const PlannerParams& params, const ParamSpec& spec) {
  // ref only names the field; reading through it does not modify params.
  const FieldRef f = spec.ref(const_cast<PlannerParams&>(params));
  if (auto b = std::get_if<bool*>(&f)) return **b;
  if (auto i = std::get_if<int*>(&f)) return static_cast<long long>(**i);
  if (auto z = std::get_if<std::size_t*>(&f)) return static_cast<long long>(**z);
  if (auto d = std::get_if<double*>(&f)) return **d;
  return *std::get<std::string*>(f);
}

void setParam(PlannerParams& params, const ParamSpec& spec, const ParamValue& value) {
  const FieldRef f = spec.ref(params);
  const auto wrong = [&] {
    return InputError(fail(spec, std::string("wrong type (expected ") + typeName(spec.type) + ")"));
  };
  switch (spec.type) {
    case ParamType::Bool:
      if (!std::holds_alternative<bool>(value)) throw wrong();
      *std::get<bool*>(f) = std::get<bool>(value);
      return;
    case ParamType::String:
      if (!std::holds_alternative<std::string>(value)) throw wrong();
      if (spec.check_text) {
        try {
          spec.check_text(std::get<std::string>(value));
        } catch (const InputError& e) {
          const std::string what = e.what();
          throw InputError(what.rfind(spec.name, 0) == 0 ? what : fail(spec, what));
        }
      }
      *std::get<std::string*>(f) = std::get<std::string>(value);
      return;
    case ParamType::Double:
    case ParamType::Int: {
      double v;
      if (const auto i = std::get_if<long long>(&value))
        v = static_cast<double>(*i);
      else if (const auto d = std::get_if<double>(&value))
        v = *d;
      else
        throw wrong();
      if (!std::isfinite(v)) throw InputError(fail(spec, "must be finite"));
      checkNumber(spec, v);
      if (spec.type == ParamType::Double) {
        *std::get<double*>(f) = v;
        return;
      }
      if (v != std::floor(v) || std::abs(v) > 9e15) throw wrong();
      if (auto i = std::get_if<int*>(&f)) {
        if (std::abs(v) > 2e9) throw InputError(fail(spec, "too large"));
        **i = static_cast<int>(v);
      } else {
        *std::get<std::size_t*>(f) = static_cast<std::size_t>(v);  // range >= 1 checked above
      }
      return;
    }
  }
}

std::string formatParamValue(const ParamValue& value) {
  if (const auto b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const auto i = std::get_if<long long>(&value)) return std::to_string(*i);
  if (const auto d = std::get_if<double>(&value)) {
    std::ostringstream os;
    os.precision(12);
    os << *d;
    return os.str();
  }
  const std::string& s = std::get<std::string>(value);
  return s.empty() ? "\"\"" : s;
}

void validatePlannerParams(const PlannerParams& params) {
  PlannerParams copy = params;
  for (const ParamSpec& s : plannerParamTable()) setParam(copy, s, paramValue(params, s));  // type, range, check
  validateBuildOptions(params.build);  // and the rules across fields (min_range <= max_range)
}

std::string parameterTableMarkdown() {
  const PlannerParams defaults;
  std::string md =
      "| parameter | default | unit | valid | meaning | field (`PlannerParams`) |\n|---|---|---|---|---|---|\n";
  for (const ParamSpec& s : plannerParamTable()) {
    std::string valid;
    if (s.type == ParamType::Bool)
      valid = "true, false";
    else if (s.type == ParamType::String)
      valid = s.valid_text;
    else
      valid = std::string(s.type == ParamType::Int ? "integer " : "") + s.range.text();
    md += "| `" + std::string(s.name) + "` | " + formatParamValue(paramValue(defaults, s)) + " | " + s.unit + " | " +
          valid + " | " + s.doc + " | `" + s.field + "` |\n";
  }
  return md;
}

}  // namespace osp
