// config/planner.yaml (flat keys, the node's private parameters) and candidates files.
#pragma once

#include <string>
#include <vector>

#include "object_search_planner/mapping/viewpoint_generator.h"

namespace osp {

/// Reads the problem-building parameters from a planner.yaml; absent keys keep their defaults,
/// unknown keys are allowed (the node's other parameters), bad values name the key.
ProblemBuildOptions readBuildOptions(const std::string& path);

struct CandidatesFile {
  std::string frame_id = "map";
  Pose2D start;
  std::vector<Candidate> candidates;
};

/// frame_id, start {x, y, yaw}, candidates [{id, label, x, y, z, score, reward}].
CandidatesFile readCandidatesFile(const std::string& path);

}  // namespace osp
