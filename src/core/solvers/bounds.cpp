#include "object_search_planner/core/solvers/bounds.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace osp {

double knapsackRewardBound(const SearchProblem& p, double budget) {
  const int n = static_cast<int>(p.numNodes());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> min_in(n, inf), min_out(n, inf);
  for (int u = 0; u < n; ++u)
    for (int v = 0; v < n; ++v) {
      if (u == v || (u > 0 && v > 0 && p.objectOf(u) == p.objectOf(v))) continue;
      min_out[u] = std::min(min_out[u], p.travel(u, v));
      min_in[v] = std::min(min_in[v], p.travel(u, v));
    }
  struct Item {
    double value, weight;
  };
  std::vector<Item> items;
  for (std::size_t j = 0; j < p.numObjects(); ++j) {
    double weight = inf, value = 0;
    for (std::size_t v = 0; v < p.objects[j].viewpoints.size(); ++v) {
      const int w = p.node(static_cast<int>(j), static_cast<int>(v));
      // Not even its cheapest arcs in and out fit: never visited.
      if (!fitsBudget(min_in[w] + p.observeTime(w) + min_out[w], budget)) continue;
      weight = std::min(weight, p.observeTime(w) + (min_in[w] + min_out[w]) / 2);
      value = std::max(value, p.nodeReward(w));
    }
    if (value > 0 && weight < inf) items.push_back({value, std::max(weight, 0.0)});
  }
  double room = budget + toleranceFor(budget) - (min_in[0] + min_out[0]) / 2;
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.value * b.weight > b.value * a.weight; });
  double bound = 0;
  for (const Item& it : items) {
    if (room <= 0) break;
    if (it.weight <= room) bound += it.value, room -= it.weight;
    else bound += it.value * room / it.weight, room = 0;
  }
  return bound;
}

}  // namespace osp
