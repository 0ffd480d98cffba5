// Fuses per-frame detections (already in the map frame) into stable candidates: a detection of
// the same label within fusion_radius of a candidate updates its running mean position and
// score and its hit count; otherwise it starts a new candidate with a stable id (label_N).
// CandidateMerger does the same one level up, for a team: the candidate sets of several
// detectors (each with its own ids) become one set with team-wide stable ids.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "object_search_planner/core/geometry.h"

namespace osp {

struct FusedCandidate {
  std::string id;
  std::string label;
  Point3 position;
  double score = 0.0;
  int hits = 0;
  double reward = 1.0;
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

/// Merges the latest candidate sets of several sources (one per robot's detector; each names its
/// candidates its own way and sends its whole current set every time) into one set whose ids
/// stay fixed for the mission. A source's candidate seen for the first time joins the nearest
/// merged candidate of its label within `merge_radius` that no other candidate of the same
/// source belongs to (two robots saw one object), else it founds a new one, `label_N`. Once
/// assigned it stays: its later positions move its merged candidate, and merged candidates never
/// merge with each other or disappear (the planner may be driving to one). A source candidate
/// that jumps farther than `merge_radius` from its last position is taken for a new one (its
/// detector restarted and reuses ids); its old position stays with the old merged candidate.
class CandidateMerger {
 public:
  explicit CandidateMerger(double merge_radius = 0.4) : radius_(merge_radius) {}
  /// Takes `source`'s current set (ids unique within it; a repeated id: the first counts).
  void update(const std::string& source, const std::vector<FusedCandidate>& candidates);
  /// One per merged candidate in creation order: position and score the hit-weighted mean of its
  /// members' latest values (hits < 1 weigh 1), hits their sum, reward their maximum.
  std::vector<FusedCandidate> merged() const;
  /// The merged id of a source's candidate ("" when unknown).
  std::string idOf(const std::string& source, const std::string& id) const;

 private:
  struct Merged {
    std::string id, label;
    std::vector<std::pair<std::string, FusedCandidate>> members;  // (source, latest value)
  };
  Point3 positionOf(const Merged& m) const;
  double radius_;
  std::vector<Merged> merged_;
  std::map<std::pair<std::string, std::string>, std::size_t> member_of_;  // (source, id) -> merged_
  std::map<std::string, int> counters_;                                   // next index per label
};

}  // namespace osp
