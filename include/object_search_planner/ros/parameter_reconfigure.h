// dynamic_reconfigure for a parameter table (io/parameter_table.h): the protocol of
// dynamic_reconfigure (~set_parameters, latched ~parameter_descriptions and ~parameter_updates),
// so that rqt_reconfigure and `rosrun dynamic_reconfigure dynparam set` work, driven by the same
// table that reads, validates and documents the parameters: no .cfg file to keep in step.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

#include <functional>
#include <mutex>
#include <string>

#include "object_search_planner/io/parameter_table.h"

namespace osp {

class ParameterReconfigureServer {
 public:
  /// Called with the new parameters (validated) under the server's lock; the node takes them.
  using Apply = std::function<void(const PlannerParams&)>;

  ParameterReconfigureServer(ros::NodeHandle pnh, const PlannerParams& current, Apply apply);

  /// The table as dynamic_reconfigure describes it (one group, every row; numbers' ranges).
  static dynamic_reconfigure::ConfigDescription description();
  static dynamic_reconfigure::Config toConfig(const PlannerParams& params);
  /// `current` with the values of `request` set (names outside the table, a wrong type, a value
  /// out of range or a cross-field rule broken: the whole request is refused, `error` says why,
  /// and `current` is returned).
  static PlannerParams merged(const PlannerParams& current, const dynamic_reconfigure::Config& request,
                              std::string& error);

 private:
  bool onSet(dynamic_reconfigure::Reconfigure::Request& req, dynamic_reconfigure::Reconfigure::Response& res);

  ros::NodeHandle pnh_;
  std::mutex mutex_;
  PlannerParams current_;
  Apply apply_;
  ros::Publisher descriptions_pub_, updates_pub_;
  ros::ServiceServer set_srv_;
};

}  // namespace osp
