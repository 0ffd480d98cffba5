#include "object_search_planner/core/dmdp.h"

#include <cmath>
#include <unordered_map>

#include "object_search_planner/core/errors.h"

namespace osp {

std::pair<double, double> Dmdp::countReachable(const SearchProblem& p) {
  // A state other than s0 and the final state is (set S, node of an object in S): summing over
  // |S| = k, each object's viewpoints appear in C(n-1, k-1) sets. Each state has one action per
  // viewpoint of an unidentified object, plus stop.
  const int n = static_cast<int>(p.numObjects());
  const double vps = static_cast<double>(p.numViewpoints());
  double states = 2, pairs = 1;  // s0 (stop + all viewpoints counted below), final
  pairs += vps;
  double binom = 1;  // C(n-1, k-1)
  for (int k = 1; k <= n; ++k) {
    if (k > 1) binom = binom * (n - k + 1) / (k - 1);
    const double layer_states = vps * binom;
    states += layer_states;
    const double remaining = vps * (n - k) / n;  // exact when all objects have as many viewpoints
    pairs += layer_states * (1 + remaining);
  }
  return {states, pairs};
}

Dmdp::Dmdp(const SearchProblem& p, std::size_t max_states, std::size_t max_memory_mb) {
  if (p.numObjects() > 63) throw ProblemTooLarge("dmdp: at most 63 objects");
  const auto [n_states, n_pairs] = countReachable(p);
  if (n_states > static_cast<double>(max_states) || n_pairs > 4.0 * static_cast<double>(max_states)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "dmdp: the reachable state graph has %.3g states and %.3g state-action pairs, above "
                  "max_states = %zu (MILP.7 grows with 2^n; use dp, compact-milp or heuristic)",
                  n_states, n_pairs, max_states);
    throw ProblemTooLarge(buf);
  }
  const double mib = bytesOf(n_states, n_pairs) / (1024.0 * 1024.0);
  if (mib > static_cast<double>(max_memory_mb)) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "dmdp: the reachable state graph has %.3g states and %.3g state-action pairs, %.0f MiB with its "
                  "MILP, above max_memory_mb = %zu (MILP.7 grows with 2^n; use dp, compact-milp or heuristic)",
                  n_states, n_pairs, mib, max_memory_mb);
    throw ProblemTooLarge(buf);
  }
  struct Key {
    std::uint64_t mask;
    int node;
    bool operator==(const Key& o) const { return mask == o.mask && node == o.node; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const { return std::hash<std::uint64_t>()(k.mask * 1315423911u + k.node); }
  };
  std::unordered_map<Key, int, KeyHash> index;
  states_.reserve(static_cast<std::size_t>(n_states));
  actions_.reserve(static_cast<std::size_t>(n_pairs));
  states_.push_back({0, 0, 0, 0});
  index[{0, 0}] = 0;
  // States are expanded in creation order, which is topological: successors are always new
  // states of the next layer, except the shared final state, which is appended at the end.
  std::vector<std::pair<int, int>> stops;  // (action index, from state) to patch with final_
  for (std::size_t s = 0; s < states_.size(); ++s) {
    const DmdpState st = states_[s];
    states_[s].first_action = static_cast<int>(actions_.size());
    for (std::size_t j = 0; j < p.numObjects(); ++j) {
      if (st.identified >> j & 1) continue;
      const std::uint64_t mask = st.identified | (std::uint64_t{1} << j);
      for (std::size_t v = 0; v < p.objects[j].viewpoints.size(); ++v) {
        const int w = p.node(static_cast<int>(j), static_cast<int>(v));
        auto [it, fresh] = index.try_emplace(Key{mask, w}, static_cast<int>(states_.size()));
        if (fresh) states_.push_back({mask, w, 0, 0});
        actions_.push_back(
            {static_cast<int>(s), it->second, w, p.travel(st.node, w) + p.observeTime(w), p.nodeReward(w)});
      }
    }
    stops.push_back({static_cast<int>(actions_.size()), static_cast<int>(s)});
    actions_.push_back({static_cast<int>(s), -1, 0, p.travel(st.node, 0), 0.0});
    states_[s].num_actions = static_cast<int>(actions_.size()) - states_[s].first_action;
  }
  final_ = static_cast<int>(states_.size());
  states_.push_back({0, -1, static_cast<int>(actions_.size()), 0});
  for (const auto& [a, s] : stops) actions_[a].to = final_;
}

}  // namespace osp
