// config/planner.yaml (flat keys, the node's private parameters), the nodes' sections of
// config/demo.yaml, and candidates files.
#pragma once

#include <string>
#include <vector>

#include "object_search_planner/io/parameter_table.h"
#include "object_search_planner/mapping/viewpoint_generator.h"

namespace osp {

/// Reads the parameters of plannerParamTable() from a planner.yaml (or from the
/// `object_search_planner` section of a file of several nodes, as config/demo.yaml); absent keys
/// keep their defaults, bad values name the key (and line), the result is validated; `start`
/// ([x, y] or [x, y, yaw], outside the table) is checked. Keys not in the table are allowed
/// (other nodes' parameters) and listed in `unknown_keys` when given.
PlannerParams readPlannerParams(const std::string& path, std::vector<std::string>* unknown_keys = nullptr);

/// The same for the executor's and the identifier's parameters (their sections
/// `object_search_executor`, `object_search_identifier` of a file of several nodes, or a flat
/// file); `object_files`, the identifier's list, is allowed and not checked.
ExecutorParams readExecutorParams(const std::string& path, std::vector<std::string>* unknown_keys = nullptr);
IdentifierParams readIdentifierParams(const std::string& path, std::vector<std::string>* unknown_keys = nullptr);

/// readPlannerParams(path).build: the problem-building parameters.
ProblemBuildOptions readBuildOptions(const std::string& path);

struct CandidatesFile {
  std::string frame_id = "map";
  Pose2D start;
  std::vector<Candidate> candidates;
};

/// frame_id, start {x, y, yaw}, candidates [{id, label, x, y, z, score, reward}].
CandidatesFile readCandidatesFile(const std::string& path);

}  // namespace osp
