#include "object_search_planner/perception/candidate_fusion.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <set>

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

namespace osp {

namespace {

double dist(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

}  // namespace

Point3 CandidateMerger::positionOf(const Merged& m) const {
  Point3 p{0, 0, 0};
  double w = 0;
  for (const auto& [source, c] : m.members) {
    const double k = std::max(1, c.hits);
    p.x += k * c.position.x, p.y += k * c.position.y, p.z += k * c.position.z;
    w += k;
  }
  return {p.x / w, p.y / w, p.z / w};
}

void CandidateMerger::update(const std::string& source, const std::vector<FusedCandidate>& candidates) {
  std::set<std::string> done;
  for (const auto& c : candidates) {
    if (!done.insert(c.id).second) continue;
    const auto key = std::make_pair(source, c.id);
    auto it = member_of_.find(key);
    if (it != member_of_.end()) {
      Merged& m = merged_[it->second];
      auto member = std::find_if(m.members.begin(), m.members.end(),
                                 [&](const auto& e) { return e.first == source && e.second.id == c.id; });
      if (c.label == m.label && dist(member->second.position, c.position) <= radius_) {
        member->second = c;
        continue;
      }
      // A jump or a new label: another object under a reused id. The old value stays behind
      // (under a name no source sends) and the candidate is placed afresh below.
      member->second.id += "#retired" + std::to_string(m.members.size());
      member_of_.erase(it);
    }
    std::size_t best = merged_.size();
    double best_d = radius_;
    for (std::size_t i = 0; i < merged_.size(); ++i) {
      const Merged& m = merged_[i];
      if (m.label != c.label) continue;
      const bool shares_source =
          std::any_of(m.members.begin(), m.members.end(), [&](const auto& e) { return e.first == source; });
      if (shares_source) continue;
      const double d = dist(positionOf(m), c.position);
      if (d <= best_d) best_d = d, best = i;
    }
    if (best == merged_.size()) {
      const int index = ++counters_[c.label];
      merged_.push_back({c.label + "_" + std::to_string(index), c.label, {}});
    }
    merged_[best].members.push_back({source, c});
    member_of_[key] = best;
  }
}

std::vector<FusedCandidate> CandidateMerger::merged() const {
  std::vector<FusedCandidate> out;
  for (const Merged& m : merged_) {
    FusedCandidate f;
    f.id = m.id;
    f.label = m.label;
    f.position = positionOf(m);
    double w = 0, score = 0, reward = 0;
    int hits = 0;
    for (const auto& [source, c] : m.members) {
      const double k = std::max(1, c.hits);
      score += k * c.score, w += k, hits += std::max(1, c.hits), reward = std::max(reward, c.reward);
    }
    f.score = score / w;
    f.hits = hits;
    f.reward = reward;
    out.push_back(f);
  }
  return out;
}

std::string CandidateMerger::idOf(const std::string& source, const std::string& id) const {
  const auto it = member_of_.find({source, id});
  return it == member_of_.end() ? "" : merged_[it->second].id;
}

}  // namespace osp
