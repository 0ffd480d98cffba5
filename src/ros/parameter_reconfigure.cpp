#include "object_search_planner/ros/parameter_reconfigure.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {

const char* typeName(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "str";
  }
  return "str";
}

// dynamic_reconfigure's numbers are int32 and double; an open bound is shown as its closed value.
double clampDouble(double v) { return std::clamp(v, -1e300, 1e300); }
int clampInt(double v) { return static_cast<int>(std::clamp(v, double(INT_MIN), double(INT_MAX))); }

void put(dynamic_reconfigure::Config& c, const ParamSpec& spec, const ParamValue& v) {
  switch (spec.type) {
    case ParamType::Bool: {
      dynamic_reconfigure::BoolParameter p;
      p.name = spec.name;
      p.value = std::get<bool>(v);
      c.bools.push_back(p);
      break;
    }
    case ParamType::Int: {
      dynamic_reconfigure::IntParameter p;
      p.name = spec.name;
      p.value = clampInt(static_cast<double>(std::get<long long>(v)));
      c.ints.push_back(p);
      break;
    }
    case ParamType::Double: {
      dynamic_reconfigure::DoubleParameter p;
      p.name = spec.name;
      p.value = clampDouble(std::get<double>(v));
      c.doubles.push_back(p);
      break;
    }
    case ParamType::String: {
      dynamic_reconfigure::StrParameter p;
      p.name = spec.name;
      p.value = std::get<std::string>(v);
      c.strs.push_back(p);
      break;
    }
  }
}

dynamic_reconfigure::GroupState defaultGroupState() {
  dynamic_reconfigure::GroupState g;
  g.name = "Default";
  g.state = true;
  g.id = 0;
  g.parent = 0;
  return g;
}

}  // namespace

dynamic_reconfigure::ConfigDescription ParameterReconfigureServer::description() {
  dynamic_reconfigure::ConfigDescription d;
  dynamic_reconfigure::Group group;
  group.name = "Default";
  group.id = 0;
  group.parent = 0;
  const PlannerParams defaults;
  for (const ParamSpec& spec : plannerParamTable()) {
    dynamic_reconfigure::ParamDescription p;
    p.name = spec.name;
    p.type = typeName(spec.type);
    p.level = 0;
    p.description = std::string(spec.doc) + (*spec.unit ? std::string(" [") + spec.unit + "]" : "");
    group.parameters.push_back(p);
    const ParamValue dflt = paramValue(defaults, spec);
    put(d.dflt, spec, dflt);
    switch (spec.type) {
      case ParamType::Bool:
        put(d.min, spec, false);
        put(d.max, spec, true);
        break;
      case ParamType::Int:
        put(d.min, spec, static_cast<long long>(clampInt(spec.range.lo_open ? spec.range.lo + 1 : spec.range.lo)));
        put(d.max, spec, static_cast<long long>(clampInt(spec.range.hi_open ? spec.range.hi - 1 : spec.range.hi)));
        break;
      case ParamType::Double:
        put(d.min, spec, clampDouble(spec.range.lo));
        put(d.max, spec, clampDouble(spec.range.hi));
        break;
      case ParamType::String:
        put(d.min, spec, std::string());
        put(d.max, spec, std::string());
        break;
    }
  }
  d.groups.push_back(group);
  for (auto* c : {&d.dflt, &d.min, &d.max}) c->groups.push_back(defaultGroupState());
  return d;
}

dynamic_reconfigure::Config ParameterReconfigureServer::toConfig(const PlannerParams& params) {
  dynamic_reconfigure::Config c;
  for (const ParamSpec& spec : plannerParamTable()) put(c, spec, paramValue(params, spec));
  c.groups.push_back(defaultGroupState());
  return c;
}

PlannerParams ParameterReconfigureServer::merged(const PlannerParams& current, const dynamic_reconfigure::Config& req,
                                                 std::string& error) {
  PlannerParams next = current;
  error.clear();
  auto set = [&](const std::string& name, const ParamValue& v) {
    const ParamSpec* spec = findParam(name);
    if (!spec) throw InputError(name + ": not a parameter of this node");
    setParam(next, *spec, v);
  };
  try {
    for (const auto& p : req.bools) set(p.name, p.value);
    for (const auto& p : req.ints) set(p.name, static_cast<long long>(p.value));
    for (const auto& p : req.doubles) set(p.name, p.value);
    for (const auto& p : req.strs) set(p.name, p.value);
    validatePlannerParams(next);
  } catch (const InputError& e) {
    error = e.what();
    return current;
  }
  return next;
}

ParameterReconfigureServer::ParameterReconfigureServer(ros::NodeHandle pnh, const PlannerParams& current, Apply apply)
    : pnh_(pnh), current_(current), apply_(std::move(apply)) {
  descriptions_pub_ = pnh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true);
  updates_pub_ = pnh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
  descriptions_pub_.publish(description());
  updates_pub_.publish(toConfig(current_));
  set_srv_ = pnh_.advertiseService("set_parameters", &ParameterReconfigureServer::onSet, this);
}

bool ParameterReconfigureServer::onSet(dynamic_reconfigure::Reconfigure::Request& req,
                                       dynamic_reconfigure::Reconfigure::Response& res) {
  std::lock_guard<std::mutex> l(mutex_);
  std::string error;
  const PlannerParams next = merged(current_, req.config, error);
  if (!error.empty()) {
    ROS_WARN("reconfigure: refused, nothing changed: %s", error.c_str());
  } else {
    current_ = next;
    // The parameter server shows what the node uses (rosparam get agrees with dynparam get).
    for (const ParamSpec& spec : plannerParamTable()) {
      const ParamValue v = paramValue(current_, spec);
      if (auto b = std::get_if<bool>(&v))
        pnh_.setParam(spec.name, *b);
      else if (auto i = std::get_if<long long>(&v))
        pnh_.setParam(spec.name, static_cast<int>(std::clamp<long long>(*i, INT_MIN, INT_MAX)));
      else if (auto d = std::get_if<double>(&v))
        pnh_.setParam(spec.name, *d);
      else
        pnh_.setParam(spec.name, std::get<std::string>(v));
    }
    apply_(current_);
    ROS_INFO("reconfigure: applied (%zu bools, %zu ints, %zu doubles, %zu strings)", req.config.bools.size(),
             req.config.ints.size(), req.config.doubles.size(), req.config.strs.size());
  }
  res.config = toConfig(current_);
  updates_pub_.publish(res.config);
  return true;
}

}  // namespace osp
