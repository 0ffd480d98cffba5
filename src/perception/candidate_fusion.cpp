#include "object_search_planner/perception/candidate_fusion.h"

#include <cmath>
#include <limits>

namespace osp {

std::string CandidateFusion::add(const std::string& label, const Point3& p, double score) {
  FusedCandidate* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (auto& c : candidates_) {
    if (c.label != label) continue;
    const double d =
        std::sqrt(std::pow(c.position.x - p.x, 2) + std::pow(c.position.y - p.y, 2) + std::pow(c.position.z - p.z, 2));
    if (d <= radius_ && d < best_d) best_d = d, best = &c;
  }
  if (best) {
    const double n = best->hits;
    best->position = {(best->position.x * n + p.x) / (n + 1), (best->position.y * n + p.y) / (n + 1),
                      (best->position.z * n + p.z) / (n + 1)};
    best->score = (best->score * n + score) / (n + 1);
    ++best->hits;
    return best->id;
  }
  int index = 1;
  bool found = false;
  for (auto& [l, next] : counters_)
    if (l == label) index = next++, found = true;
  if (!found) counters_.push_back({label, 2});
  candidates_.push_back({label + "_" + std::to_string(index), label, p, score, 1});
  return candidates_.back().id;
}

std::vector<FusedCandidate> CandidateFusion::stable(int min_hits) const {
  std::vector<FusedCandidate> out;
  for (const auto& c : candidates_)
    if (c.hits >= min_hits) out.push_back(c);
  return out;
}

}  // namespace osp
