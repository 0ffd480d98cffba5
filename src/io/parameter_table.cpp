#include "object_search_planner/io/parameter_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/solvers/team_solver.h"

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

void checkTeamSolver(const std::string& name) {
  try {
    makeTeamSolver(name);
  } catch (const InputError& e) {
    throw InputError(std::string("team_solver: ") + e.what());
  }
}

// The policies the node serves (session/online_plan.h); rollout decides one look at a time and
// open-loop never replans: object_search_evaluate's.
void checkOnlinePolicy(const std::string& name) {
  if (name != "replan" && name != "replan-multi")
    throw InputError("online_policy: '" + name +
                     "' is not served by the node (replan, replan-multi; rollout and open-loop are "
                     "object_search_evaluate policies)");
}

void checkCbcFault(const std::string& fault) {
  SolveOptions o;
  o.inject_cbc_fault = fault;
  validateOptions(o);
}

#define OSP_FIELD(path) #path, [](PlannerParams & p) -> FieldRef { return &p.path; }

std::vector<ParamSpec> makePlannerTable() {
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
      {"online_policy", T::String, "", kAny,
       "what a call plans after results: `replan` (one look per object: the solver's plan) or `replan-multi` (a "
       "route that may look at an object again, each look worth its marginal gain; adaptive solvers and "
       "min_reward calls plan as `replan`)",
       OSP_FIELD(online_policy), checkOnlinePolicy, "replan, replan-multi"},
      {"team_solver", T::String, "", kAny, "the team solver of a `plan_team` call whose `solver` is \"\"",
       OSP_FIELD(team_solver), checkTeamSolver, "auto, heuristic, branch-price"},
      {"robot_timeout", T::Double, "s", kNonNegative,
       "a team robot whose pose (tf `map_frame` -> its base frame) is older than this is lost: its objects go to "
       "the others (0 = never)",
       OSP_FIELD(robot_timeout)},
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

#define OSP_FIELD(path) #path, [](ExecutorParams & p) -> FieldRef { return &p.path; }

const NumberRange kTimeLimit{0, kMaxTimeLimitS, false, false};

std::vector<ParamSpecOf<ExecutorParams>> makeExecutorTable() {
  using T = ParamType;
  return {
      {"budget", T::Double, "s", kNonNegative, "mission time budget, from the end of the look-around",
       OSP_FIELD(budget)},
      {"look_around", T::Bool, "", kAny, "turn on the spot first, so that the detector sees the room",
       OSP_FIELD(look_around)},
      {"look_around_steps", T::Int, "", kNonNegative, "move_base goals of the look-around (one turn)",
       OSP_FIELD(look_around_steps)},
      {"plan", T::Bool, "", kAny, "false: look around and stop (for recording bags)", OSP_FIELD(plan)},
      {"settle_time", T::Double, "s", kNonNegative, "wait after the look-around, before the first plan",
       OSP_FIELD(settle_time)},
      {"observe_settle_time", T::Double, "s", kNonNegative,
       "wait at a viewpoint before `~identify` (a frame from the final pose)", OSP_FIELD(observe_settle_time)},
      {"planning_timeout", T::Double, "s", kTimeLimit,
       "the `planning_timeout` of every `plan_search` call (0: the planner's own)", OSP_FIELD(planning_timeout)},
      {"planner_wait", T::Double, "s", kNonNegative,
       "how long a planner that does not answer (restarting) is waited for before going home", OSP_FIELD(planner_wait)},
      {"budget_margin",
       T::Double,
       "",
       {0, 1, false, true},
       "each plan may use the budget left less this fraction of it (the drives' error against the plan)",
       OSP_FIELD(budget_margin)},
      {"budget_reserve", T::Double, "s", kNonNegative,
       "and less this (drive and observation latency of the next leg) and the longest plan call so far",
       OSP_FIELD(budget_reserve)},
      {"max_failures_per_object", T::Int, "", kAtLeastOne, "failed observations before an object is left out",
       OSP_FIELD(max_failures_per_object)},
      {"look_around_timeout", T::Double, "s", kPositive, "move_base limit of one look-around turn",
       OSP_FIELD(look_around_timeout)},
      {"drive_timeout_factor", T::Double, "", kAtLeastOne,
       "move_base limit of a drive to a viewpoint: this x its planned arrival time + `drive_timeout`",
       OSP_FIELD(drive_timeout_factor)},
      {"drive_timeout", T::Double, "s", kPositive, "see `drive_timeout_factor`", OSP_FIELD(drive_timeout)},
      {"home_timeout", T::Double, "s", kPositive, "move_base limit of the drive home", OSP_FIELD(home_timeout)},
      {"identify_wait", T::Double, "s", kNonNegative,
       "how long `identify_service` is waited for; then the observation is FAILED", OSP_FIELD(identify_wait)},
      {"tf_timeout", T::Double, "s", kNonNegative, "how long one lookup of the robot's pose waits",
       OSP_FIELD(tf_timeout)},
      {"plan_service", T::String, "", kAny, "the planner's PlanSearch service", OSP_FIELD(plan_service)},
      {"identify_service", T::String, "", kAny, "the identifier's Identify service", OSP_FIELD(identify_service)},
      {"map_frame", T::String, "", kAny, "frame of the plan and of move_base goals", OSP_FIELD(map_frame)},
      {"base_frame", T::String, "", kAny, "robot frame; `map_frame -> base_frame` from tf2 is its pose",
       OSP_FIELD(base_frame)},
      {"world_file", T::String, "", kAny, "a simulator world: the report compares with its truth (\"\" = none)",
       OSP_FIELD(world_file)},
      {"output_dir", T::String, "", kAny, "write mission.json, mission.png, mission_report.txt here (\"\" = off)",
       OSP_FIELD(output_dir)},
      {"shutdown_when_done", T::Bool, "", kAny, "end the process after the mission", OSP_FIELD(shutdown_when_done)},
      {"robot_id", T::String, "", kAny,
       "team mode: this robot's id in the team planner's plans and results (\"\" = one robot, `plan_service`)",
       OSP_FIELD(robot_id)},
      {"team_lead", T::Bool, "", kAny,
       "team mode: call `plan_team` for `team_robots` after the look-around; write the team report at the end",
       OSP_FIELD(team_lead)},
      {"team_plan_wait", T::Double, "s", kNonNegative,
       "team mode: how long a plan newer than this robot's last result is waited for before going home",
       OSP_FIELD(team_plan_wait)},
      {"planner_ns", T::String, "", kAny, "team mode: the planner's node (`~plan_team`, `~robot_lost`, `~<id>/plan`)",
       OSP_FIELD(planner_ns)},
      {"team_report_wait", T::Double, "s", kNonNegative,
       "team lead: how long the other robots' reports are waited for after its own mission",
       OSP_FIELD(team_report_wait)},
  };
}

#undef OSP_FIELD

#define OSP_FIELD(path) #path, [](IdentifierParams & p) -> FieldRef { return &p.path; }

std::vector<ParamSpecOf<IdentifierParams>> makeIdentifierTable() {
  using T = ParamType;
  return {
      {"map_frame", T::String, "", kAny, "frame of the plan and of candidates without a frame", OSP_FIELD(map_frame)},
      {"base_frame", T::String, "", kAny, "robot frame, for the arrival at a planned viewpoint", OSP_FIELD(base_frame)},
      {"identify_on_arrival", T::Bool, "", kAny,
       "identify when the robot reaches a viewpoint of `plan` (false when an executor calls `~identify`)",
       OSP_FIELD(identify_on_arrival)},
      {"arrival_tolerance", T::Double, "m", kNonNegative, "this close to a planned viewpoint is there",
       OSP_FIELD(arrival_tolerance)},
      {"arrival_check_period", T::Double, "s", kPositive, "how often the arrival is checked (tf)",
       OSP_FIELD(arrival_check_period)},
      {"image_timeout", T::Double, "s", kPositive, "an older image is no recent image: FAILED",
       OSP_FIELD(image_timeout)},
      {"tf_timeout", T::Double, "s", kNonNegative,
       "how long the transform projecting a candidate into the image is waited for", OSP_FIELD(tf_timeout)},
      {"min_inliers", T::Int, "", kAtLeastOne, "RANSAC inliers of an identification", OSP_FIELD(min_inliers)},
      {"inconclusive_inliers", T::Int, "", kNonNegative,
       "0 = off; N > 0: N to `min_inliers` - 1 inliers is FAILED, not REJECTED (look again from elsewhere)",
       OSP_FIELD(inconclusive_inliers)},
      {"location_margin", T::Double, "", kNonNegative,
       "a match farther than this x image width from where the candidate projects is REJECTED",
       OSP_FIELD(location_margin)},
  };
}

#undef OSP_FIELD

template <typename P>
std::string fail(const ParamSpecOf<P>& s, const std::string& why) {
  return std::string(s.name) + ": " + why;
}

const char* typeName(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "true or false";
    case ParamType::Int: return "an integer";
    case ParamType::Double: return "a number";
    case ParamType::String: return "a string";
  }
  return "";
}

template <typename P>
void checkNumber(const ParamSpecOf<P>& s, double v) {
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

template <>
const std::vector<ParamSpec>& paramTable<PlannerParams>() {
  static const std::vector<ParamSpec> table = makePlannerTable();
  return table;
}

template <>
const std::vector<ParamSpecOf<ExecutorParams>>& paramTable<ExecutorParams>() {
  static const std::vector<ParamSpecOf<ExecutorParams>> table = makeExecutorTable();
  return table;
}

template <>
const std::vector<ParamSpecOf<IdentifierParams>>& paramTable<IdentifierParams>() {
  static const std::vector<ParamSpecOf<IdentifierParams>> table = makeIdentifierTable();
  return table;
}

const std::vector<ParamSpec>& plannerParamTable() { return paramTable<PlannerParams>(); }

template <>
const std::vector<std::string>& listParamNames<PlannerParams>() {
  static const std::vector<std::string> names = {"start"};
  return names;
}

template <>
const std::vector<std::string>& listParamNames<ExecutorParams>() {
  static const std::vector<std::string> names = {"team_robots", "team_budgets"};
  return names;
}

template <>
const std::vector<std::string>& listParamNames<IdentifierParams>() {
  static const std::vector<std::string> names = {"object_files"};
  return names;
}

template <typename P>
std::vector<std::string> unknownPrivateParamsOf(const std::vector<std::string>& names, const std::string& ns) {
  const std::string prefix = ns + (ns.empty() || ns.back() != '/' ? "/" : "");
  const std::vector<std::string>& lists = listParamNames<P>();
  std::vector<std::string> unknown;
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string key = full.substr(prefix.size(), full.find('/', prefix.size()) - prefix.size());
    if (key.empty() || findParamOf<P>(key) || std::find(lists.begin(), lists.end(), key) != lists.end()) continue;
    if (std::find(unknown.begin(), unknown.end(), key) == unknown.end()) unknown.push_back(key);
  }
  return unknown;
}

std::vector<std::string> unknownPrivateParams(const std::vector<std::string>& names, const std::string& ns) {
  return unknownPrivateParamsOf<PlannerParams>(names, ns);
}

template <typename P>
const ParamSpecOf<P>* findParamOf(const std::string& name) {
  for (const ParamSpecOf<P>& s : paramTable<P>())
    if (name == s.name) return &s;
  return nullptr;
}

const ParamSpec* findParam(const std::string& name) { return findParamOf<PlannerParams>(name); }

template <typename P>
ParamValue paramValue(const P& params, const ParamSpecOf<P>& spec) {
  // ref only names the field; reading through it does not modify params.
  const FieldRef f = spec.ref(const_cast<P&>(params));
  if (auto b = std::get_if<bool*>(&f)) return **b;
  if (auto i = std::get_if<int*>(&f)) return static_cast<long long>(**i);
  if (auto z = std::get_if<std::size_t*>(&f)) return static_cast<long long>(**z);
  if (auto d = std::get_if<double*>(&f)) return **d;
  return *std::get<std::string*>(f);
}

template <typename P>
void setParam(P& params, const ParamSpecOf<P>& spec, const ParamValue& value) {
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

template <typename P>
void validateParams(const P& params) {
  P copy = params;
  for (const ParamSpecOf<P>& s : paramTable<P>()) setParam(copy, s, paramValue(params, s));  // type, range, check
}

void validatePlannerParams(const PlannerParams& params) {
  validateParams(params);
  validateBuildOptions(params.build);  // and the rules across fields (min_range <= max_range)
}

namespace {

template <typename P>
const char* structName();
template <>
const char* structName<PlannerParams>() {
  return "PlannerParams";
}
template <>
const char* structName<ExecutorParams>() {
  return "ExecutorParams";
}
template <>
const char* structName<IdentifierParams>() {
  return "IdentifierParams";
}

}  // namespace

template <typename P>
std::string paramTableMarkdown() {
  const P defaults;
  std::string md = "| parameter | default | unit | valid | meaning | field (`" + std::string(structName<P>()) +
                   "`) |\n|---|---|---|---|---|---|\n";
  for (const ParamSpecOf<P>& s : paramTable<P>()) {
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

std::string parameterTableMarkdown() { return paramTableMarkdown<PlannerParams>(); }

#define OSP_INSTANTIATE(P)                                                                                          \
  template const ParamSpecOf<P>* findParamOf<P>(const std::string&);                                                \
  template std::vector<std::string> unknownPrivateParamsOf<P>(const std::vector<std::string>&, const std::string&); \
  template ParamValue paramValue<P>(const P&, const ParamSpecOf<P>&);                                               \
  template void setParam<P>(P&, const ParamSpecOf<P>&, const ParamValue&);                                          \
  template void validateParams<P>(const P&);                                                                        \
  template std::string paramTableMarkdown<P>();
OSP_INSTANTIATE(PlannerParams)
OSP_INSTANTIATE(ExecutorParams)
OSP_INSTANTIATE(IdentifierParams)
#undef OSP_INSTANTIATE

}  // namespace osp
