// A node's private parameters from the ROS parameter server, through its parameter table
// (io/parameter_table.h): the planner, the executor and the identifier read theirs the same way.
#pragma once

#include <ros/ros.h>

#include <string>
#include <vector>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/parameter_table.h"

namespace osp {

/// The table's parameters of P from the private namespace (absent ones keep P{}'s defaults),
/// then `validate`: a value of the wrong type or out of range throws InputError naming it, after
/// ROS_FATAL("<node>: bad parameter: ...") (the node stops).
template <typename P>
P readPrivateParams(const ros::NodeHandle& pnh, const std::string& node,
                    void (*validate)(const P&) = &validateParams<P>) {
  try {
    P params;
    for (const ParamSpecOf<P>& spec : paramTable<P>()) {
      XmlRpc::XmlRpcValue v;
      if (!pnh.getParam(spec.name, v)) continue;
      ParamValue value;
      switch (v.getType()) {
        case XmlRpc::XmlRpcValue::TypeBoolean: value = static_cast<bool>(v); break;
        case XmlRpc::XmlRpcValue::TypeInt: value = static_cast<long long>(static_cast<int>(v)); break;
        case XmlRpc::XmlRpcValue::TypeDouble: value = static_cast<double>(v); break;
        case XmlRpc::XmlRpcValue::TypeString: value = static_cast<std::string>(v); break;
        default: throw InputError(std::string(spec.name) + ": wrong type");
      }
      setParam(params, spec, value);
    }
    validate(params);
    return params;
  } catch (const InputError& e) {
    ROS_FATAL("%s: bad parameter: %s", node.c_str(), e.what());
    throw;
  }
}

/// One warning per private parameter that is neither in P's table nor one of its lists (a
/// misspelling such as `_planning_timeot:=3` would be ignored in silence): "<node>: ~key is not
/// a parameter of this node (misspelled?): ignored".
template <typename P>
void warnUnknownPrivateParams(const ros::NodeHandle& pnh, const std::string& node) {
  std::vector<std::string> names;
  if (!pnh.getParamNames(names)) return;
  for (const std::string& key : unknownPrivateParamsOf<P>(names, pnh.getNamespace()))
    ROS_WARN("%s: ~%s is not a parameter of this node (misspelled?): ignored", node.c_str(), key.c_str());
}

}  // namespace osp
