// The nodes' parameters, once: name, type, unit, valid range, one-line doc and the field each
// fills, one table per node (the planner's, the executor's, the identifier's). Everything else is
// driven by these tables: the nodes' reading of the ROS parameter server (src/ros), the YAML
// reading of the CLIs (planner_params.h), validation, the warning about unknown private
// parameters, and doc/ros.md's parameter tables (object_search_params --markdown [NODE];
// test_params compares them).
// Adding a parameter = a field in the node's struct (PlannerParams, ProblemBuildOptions,
// ExecutorParams, IdentifierParams) + one row in its table.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "object_search_planner/mapping/viewpoint_generator.h"

namespace osp {

/// Every private parameter of the planner node; defaults are the members' initialisers.
struct PlannerParams {
  std::string map_frame = "map";
  std::string base_frame = "base_link";
  bool start_from_tf = true;
  std::string solver = "auto";
  double planning_timeout = 10.0;      ///< s
  int max_memory_mb = 1024;            ///< MiB, SolveOptions::max_memory_mb
  double candidate_tf_timeout = 0.05;  ///< s
  std::string inject_cbc_fault;        ///< tests only
  bool replan_on_result = true;
  std::string dump_dir;
  int adaptive_viewpoints_per_object = 3;  ///< adaptive solvers keep each object's best ones
  int max_looks = 0;                       ///< adaptive solvers: looks per object, 0 = no cap
  std::string online_policy = "replan";    ///< replan | replan-multi (session/online_plan.h)
  std::string team_solver = "auto";        ///< plan_team calls whose `solver` is ""
  double robot_timeout = 10.0;             ///< s: a team robot without a pose this long is lost (0 = never)
  ProblemBuildOptions build;
};

/// Every private parameter of object_search_executor_node that is one value (defaults: the
/// members' initialisers).
struct ExecutorParams {
  double budget = 300.0;  ///< s
  bool look_around = true;
  int look_around_steps = 4;
  bool plan = true;
  double settle_time = 1.0;          ///< s
  double observe_settle_time = 0.8;  ///< s
  double planning_timeout = 5.0;     ///< s, PlanSearch's planning_timeout
  double planner_wait = 120.0;       ///< s
  double budget_margin = 0.03;
  double budget_reserve = 0.5;  ///< s
  int max_failures_per_object = 2;
  double look_around_timeout = 60.0;  ///< s per look-around turn
  double drive_timeout_factor = 5.0;  ///< a drive may take this x its planned time ...
  double drive_timeout = 60.0;        ///< s ... plus this
  double home_timeout = 300.0;        ///< s
  double identify_wait = 10.0;        ///< s
  double tf_timeout = 0.5;            ///< s
  std::string plan_service = "/object_search_planner/plan_search";
  std::string identify_service = "/object_search_identifier/identify";
  std::string map_frame = "map";
  std::string base_frame = "base_link";
  std::string world_file;
  std::string output_dir;
  bool shutdown_when_done = true;
  // Team mode (issue 24); the lists `team_robots` and `team_budgets` are outside the table.
  std::string robot_id;  ///< "" = one robot (plan_search)
  bool team_lead = false;
  double team_plan_wait = 15.0;  ///< s
  std::string planner_ns = "/object_search_planner";
  double team_report_wait = 60.0;  ///< s
};

/// Every private parameter of object_search_identifier_node that is one value (`object_files`,
/// a list, is outside the table).
struct IdentifierParams {
  std::string map_frame = "map";
  std::string base_frame = "base_link";
  bool identify_on_arrival = true;
  double arrival_tolerance = 0.3;     ///< m
  double arrival_check_period = 0.2;  ///< s
  double image_timeout = 2.0;         ///< s
  double tf_timeout = 0.2;            ///< s
  int min_inliers = 12;
  int inconclusive_inliers = 0;
  double location_margin = 0.1;  ///< of the image width
};

enum class ParamType { Bool, Int, Double, String };

/// A value as a source gives it (ROS parameter server, YAML): converted to the field's type by
/// setParam, which refuses what does not fit.
using ParamValue = std::variant<bool, long long, double, std::string>;

/// Closed or open bounds of a number; no bound = +-infinity. Numbers are always finite.
struct NumberRange {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  /// "> 0", ">= 1", "(0, 1]", "finite".
  std::string text() const;
};

/// Pointer to the field one parameter fills.
using FieldRef = std::variant<bool*, int*, std::size_t*, double*, std::string*>;

/// One row of the table of the parameters struct P (PlannerParams, ExecutorParams, IdentifierParams).
template <typename P>
struct ParamSpecOf {
  const char* name;
  ParamType type;
  const char* unit;   ///< "" = none
  NumberRange range;  ///< numbers only
  const char* doc;
  const char* field;    ///< the member of P, e.g. "build.viewpoints.min_range"
  FieldRef (*ref)(P&);  ///< that member
  /// Strings only: throws InputError naming the parameter for a value it does not accept.
  void (*check_text)(const std::string& value) = nullptr;
  const char* valid_text = "";  ///< strings: what check_text accepts, for the README
};

using ParamSpec = ParamSpecOf<PlannerParams>;

/// The table of P, in doc/ros.md order: paramTable<PlannerParams>() (= plannerParamTable()),
/// paramTable<ExecutorParams>(), paramTable<IdentifierParams>().
template <typename P>
const std::vector<ParamSpecOf<P>>& paramTable();
template <>
const std::vector<ParamSpecOf<PlannerParams>>& paramTable<PlannerParams>();
template <>
const std::vector<ParamSpecOf<ExecutorParams>>& paramTable<ExecutorParams>();
template <>
const std::vector<ParamSpecOf<IdentifierParams>>& paramTable<IdentifierParams>();
const std::vector<ParamSpec>& plannerParamTable();
/// nullptr for a name not in P's table.
template <typename P>
const ParamSpecOf<P>* findParamOf(const std::string& name);
/// findParamOf<PlannerParams>.
const ParamSpec* findParam(const std::string& name);
/// The names P's node reads besides its table (lists): `start` for the planner, `object_files`
/// for the identifier, `team_robots` and `team_budgets` for the executor.
template <typename P>
const std::vector<std::string>& listParamNames();
template <>
const std::vector<std::string>& listParamNames<PlannerParams>();
template <>
const std::vector<std::string>& listParamNames<ExecutorParams>();
template <>
const std::vector<std::string>& listParamNames<IdentifierParams>();

/// The private parameters (names under `private_ns`, e.g. "/object_search_planner") that are
/// neither in P's table nor in listParamNames<P>(), each once and without the namespace: what
/// the node warns about at start-up (a misspelled `_planning_timeot:=3` was ignored in silence).
template <typename P>
std::vector<std::string> unknownPrivateParamsOf(const std::vector<std::string>& param_names,
                                                const std::string& private_ns);
/// unknownPrivateParamsOf<PlannerParams>.
std::vector<std::string> unknownPrivateParams(const std::vector<std::string>& param_names,
                                              const std::string& private_ns);

/// The value the field holds now, as the table's type.
template <typename P>
ParamValue paramValue(const P& params, const ParamSpecOf<P>& spec);
/// Stores `value` in spec's field: an integer for a Double, an integral number for an Int;
/// anything else, or a non-finite number, throws InputError("<name>: ...").
template <typename P>
void setParam(P& params, const ParamSpecOf<P>& spec, const ParamValue& value);
/// "true", "0.05", "150000", "auto", "\"\"" for an empty string.
std::string formatParamValue(const ParamValue& value);

/// Every parameter of P's table in its range and strings accepted by their check; throws
/// InputError("<name>: ...") for the first that is not. validatePlannerParams adds the
/// cross-field rules of validateBuildOptions.
template <typename P>
void validateParams(const P& params);
void validatePlannerParams(const PlannerParams& params);

/// doc/ros.md's parameter table of P (markdown, one row per parameter, defaults from P{}).
template <typename P>
std::string paramTableMarkdown();
/// paramTableMarkdown<PlannerParams>().
std::string parameterTableMarkdown();

}  // namespace osp
