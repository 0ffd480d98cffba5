// The planner's parameters, once: name, type, unit, valid range, one-line doc and the field each
// fills. Everything else is driven by this table: the node's reading of the ROS parameter server
// (src/ros), the YAML reading of the CLIs (planner_params.h), validation, and the README's
// parameter table (object_search_params --markdown; test_params compares the two).
// Adding a parameter = a field in PlannerParams (or ProblemBuildOptions) + one row in the table.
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
  ProblemBuildOptions build;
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

struct ParamSpec {
  const char* name;
  ParamType type;
  const char* unit;   ///< "" = none
  NumberRange range;  ///< numbers only
  const char* doc;
  const char* field;                ///< the PlannerParams member, e.g. "build.viewpoints.min_range"
  FieldRef (*ref)(PlannerParams&);  ///< that member
  /// Strings only: throws InputError naming the parameter for a value it does not accept.
  void (*check_text)(const std::string& value) = nullptr;
  const char* valid_text = "";  ///< strings: what check_text accepts, for the README
};

/// The table, in README order.
const std::vector<ParamSpec>& plannerParamTable();
/// nullptr for a name not in the table.
const ParamSpec* findParam(const std::string& name);
/// The private parameters (names under `private_ns`, e.g. "/object_search_planner") that are
/// neither in the table nor `start`, each once and without the namespace: what the node warns
/// about at start-up (a misspelled `_planning_timeot:=3` was ignored in silence).
std::vector<std::string> unknownPrivateParams(const std::vector<std::string>& param_names,
                                              const std::string& private_ns);

/// The value the field holds now, as the table's type.
ParamValue paramValue(const PlannerParams& params, const ParamSpec& spec);
/// Stores `value` in spec's field: an integer for a Double, an integral number for an Int;
/// anything else, or a non-finite number, throws InputError("<name>: ...").
void setParam(PlannerParams& params, const ParamSpec& spec, const ParamValue& value);
/// "true", "0.05", "150000", "auto", "\"\"" for an empty string.
std::string formatParamValue(const ParamValue& value);

/// Every parameter in its range, strings accepted by their check, and the cross-field rules of
/// validateBuildOptions; throws InputError("<name>: ...") for the first that is not.
void validatePlannerParams(const PlannerParams& params);

/// The README's parameter table (markdown, one row per parameter, defaults from PlannerParams{}).
std::string parameterTableMarkdown();

}  // namespace osp
