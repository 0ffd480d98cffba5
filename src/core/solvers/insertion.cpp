#include "object_search_planner/core/solvers/insertion.h"

#include <algorithm>
#include <limits>

namespace osp {

double tourTime(const SearchProblem& p, const std::vector<int>& nodes) {
  if (nodes.empty()) return 0.0;
  double t = 0.0;
  int here = 0;
  for (int w : nodes) {
    t += p.travel(here, w) + p.observeTime(w);
    here = w;
  }
  return t + p.travel(here, 0);
}

double tourReward(const SearchProblem& p, const std::vector<int>& nodes) {
  double r = 0.0;
  for (int w : nodes) r += p.nodeReward(w);
  return r;
}

double insertionDelta(const SearchProblem& p, const std::vector<int>& nodes, int w, std::size_t pos) {
  const int a = pos == 0 ? 0 : nodes[pos - 1], b = pos == nodes.size() ? 0 : nodes[pos];
  // An empty tour pays the whole round trip.
  return p.travel(a, w) + p.observeTime(w) + p.travel(w, b) - (nodes.empty() ? 0.0 : p.travel(a, b));
}

double removalSaving(const SearchProblem& p, const std::vector<int>& nodes, std::size_t i) {
  const int a = i == 0 ? 0 : nodes[i - 1], b = i + 1 == nodes.size() ? 0 : nodes[i + 1];
  return p.travel(a, nodes[i]) + p.observeTime(nodes[i]) + p.travel(nodes[i], b) - p.travel(a, b);
}

namespace {

struct Insertion {
  int node = -1;
  std::size_t position = 0;
  double added = 0.0;
  double reward = 0.0;
};

// Best reward-per-added-time insertion of an unvisited object's viewpoint (within max_added).
Insertion bestInsertion(const SearchProblem& p, const std::vector<int>& nodes, double max_added,
                        const std::function<bool()>& stop = {}) {
  std::vector<char> used(p.numObjects(), 0);
  for (int w : nodes) used[p.objectOf(w)] = 1;
  Insertion best;
  double best_score = -1.0;
  const int n = static_cast<int>(p.numNodes());
  for (int w = 1; w < n; ++w) {
    if (used[p.objectOf(w)]) continue;
    if (stop && stop()) return {};
    for (std::size_t pos = 0; pos <= nodes.size(); ++pos) {
      const double added = insertionDelta(p, nodes, w, pos);
      if (added > max_added + toleranceFor(max_added)) continue;
      const double r = p.nodeReward(w);
      const double score = r / std::max(added, 1e-12);  // free detours first
      if (score > best_score) {
        best_score = score;
        best = {w, pos, added, r};
      }
    }
  }
  return best;
}

}  // namespace

std::vector<int> greedyInsertion(const SearchProblem& p, double budget, std::vector<int> nodes,
                                 const std::function<bool()>& stop) {
  double t = tourTime(p, nodes);
  for (;;) {
    const Insertion ins = bestInsertion(p, nodes, budget - t, stop);
    if (ins.node < 0) return nodes;
    nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(ins.position), ins.node);
    t = tourTime(p, nodes);  // recomputed: insertion deltas can drift with non-metric matrices
    if (!fitsBudget(t, budget)) {
      nodes.erase(nodes.begin() + static_cast<std::ptrdiff_t>(ins.position));
      return nodes;
    }
  }
}

bool extendToReward(const SearchProblem& p, std::vector<int>& nodes, double min_reward) {
  while (!rewardReaches(tourReward(p, nodes), min_reward)) {
    const Insertion ins = bestInsertion(p, nodes, std::numeric_limits<double>::infinity());
    if (ins.node < 0) return false;
    nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(ins.position), ins.node);
  }
  return true;
}

}  // namespace osp
