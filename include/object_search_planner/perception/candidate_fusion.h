// Fuses per-frame detections (already in the map frame) into stable candidates: a detection of
// the same label within fusion_radius of a candidate updates its running mean position and
// score and its hit count; otherwise it starts a new candidate with a stable id (label_N).
#pragma once

#include <string>
#include <vector>

#include "object_search_planner/core/geometry.h"

namespace osp {

struct FusedCandidate {
  std::string id;
  std::string label;
  Point3 position;
  double score = 0.0;
  int hits = 0;
};

class CandidateFusion {
 public:
  explicit CandidateFusion(double fusion_radius = 0.3) : radius_(fusion_radius) {}
  /// Adds one detection; returns the id of the candidate it joined or created.
  std::string add(const std::string& label, const Point3& position, double score);
  /// Candidates seen at least min_hits times.
  std::vector<FusedCandidate> stable(int min_hits) const;

 private:
  double radius_;
  std::vector<FusedCandidate> candidates_;
  std::vector<std::pair<std::string, int>> counters_;  // next index per label
};

}  // namespace osp
