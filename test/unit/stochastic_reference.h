// Independent references for the stochastic model of core/stochastic/policy.h, for tests only:
//  - bellmanReference: the optimal adaptive policy by plain exhaustive recursion over the history
//    (no memo, no bounds, no dominance), exponential: up to ~7 viewpoints;
//  - enumerateAllPolicies: the value of EVERY policy, literally enumerated (no optimality
//    principle used at all): up to 4 viewpoints.
#pragma once

#include <algorithm>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/stochastic/policy.h"

namespace osp::test {

struct StochasticValue {
  double reward = 0.0;  ///< expected
  double time = 0.0;    ///< expected mission time
};

struct ReferencePolicy {
  StochasticValue value;
  Policy policy;
};

namespace detail {

struct History {
  const SearchProblem& p;
  double budget;
  int max_looks;
  std::vector<char> identified, used;
  std::vector<int> looks;
  History(const SearchProblem& prob, double b, int k)
      : p(prob),
        budget(b),
        max_looks(k),
        identified(prob.numObjects(), 0),
        used(prob.numNodes(), 0),
        looks(prob.numObjects(), 0) {}

  double homeTime(int here, double t) const { return here == 0 ? t : t + p.travel(here, 0); }
  bool homeFits(int here, double t) const { return fitsBudget(homeTime(here, t), budget); }
  /// Viewpoint nodes that may be observed next from `here` at time `t` without being over the
  /// budget when leaving them. Whether both outcomes can still get home in time (with
  /// non-metric times maybe only through other viewpoints) is left to the recursion.
  std::vector<int> actions(int here, double t) const {
    std::vector<int> out;
    for (int w = 1; w < static_cast<int>(p.numNodes()); ++w) {
      const int o = p.objectOf(w);
      if (identified[o] || used[w] || looks[o] >= max_looks) continue;
      if (fitsBudget(t + p.travel(here, w) + p.observeTime(w), budget)) out.push_back(w);
    }
    return out;
  }
};

// Returns the chosen node index (-1: go home) or -2 when no policy from here gets home in time.
inline int bellman(History& h, int here, double t, StochasticValue& best, Policy& pol) {
  const bool home_fits = h.homeFits(here, t);
  best = {0.0, h.homeTime(here, t)};
  int best_index = home_fits ? -1 : -2;
  for (int w : h.actions(here, t)) {
    const int o = h.p.objectOf(w);
    const double arrive = t + h.p.travel(here, w);
    const double leave = arrive + h.p.observeTime(w);
    const double q = h.p.viewpointAt(w).p_success;
    const std::size_t mark = pol.nodes.size();
    pol.nodes.push_back({o, h.p.viewpointIndexOf(w), arrive, -1, -1});
    StochasticValue s, f;
    h.used[w] = 1;
    ++h.looks[o];
    h.identified[o] = 1;
    const int s_index = bellman(h, w, leave, s, pol);
    h.identified[o] = 0;
    const int f_index = s_index == -2 ? -2 : bellman(h, w, leave, f, pol);
    --h.looks[o];
    h.used[w] = 0;
    const StochasticValue v{q * (h.p.objects[o].reward + s.reward) + (1 - q) * f.reward, q * s.time + (1 - q) * f.time};
    if (s_index != -2 && f_index != -2 && (best_index == -2 || lexBetter(v.reward, v.time, best.reward, best.time))) {
      best = v;
      pol.nodes[mark].on_success = s_index;
      pol.nodes[mark].on_failure = f_index;
      best_index = static_cast<int>(mark);
    } else {
      pol.nodes.resize(mark);  // drop this action's subtree
    }
  }
  return best_index;
}

// Appends the value of every policy from here that gets home in time on every branch.
inline void enumerate(History& h, int here, double t, std::vector<StochasticValue>& out) {
  if (h.homeFits(here, t)) out.push_back({0.0, h.homeTime(here, t)});
  for (int w : h.actions(here, t)) {
    const int o = h.p.objectOf(w);
    const double leave = t + h.p.travel(here, w) + h.p.observeTime(w);
    const double q = h.p.viewpointAt(w).p_success;
    std::vector<StochasticValue> succ, fail;
    h.used[w] = 1;
    ++h.looks[o];
    h.identified[o] = 1;
    enumerate(h, w, leave, succ);
    h.identified[o] = 0;
    enumerate(h, w, leave, fail);
    --h.looks[o];
    h.used[w] = 0;
    for (const auto& s : succ)
      for (const auto& f : fail)
        out.push_back({q * (h.p.objects[o].reward + s.reward) + (1 - q) * f.reward, q * s.time + (1 - q) * f.time});
  }
}

}  // namespace detail

/// The optimal adaptive policy (lexicographic: expected reward, then expected mission time).
/// Staying home always fits (budget >= 0), so there is always one.
inline ReferencePolicy bellmanReference(const SearchProblem& p, double budget, int max_looks = kUnlimitedLooks) {
  detail::History h(p, budget, max_looks);
  ReferencePolicy r;
  r.policy.root = detail::bellman(h, 0, 0.0, r.value, r.policy);
  return r;
}

/// The values of all policies; the optimum is their lexicographic maximum.
inline std::vector<StochasticValue> enumerateAllPolicies(const SearchProblem& p, double budget,
                                                         int max_looks = kUnlimitedLooks) {
  detail::History h(p, budget, max_looks);
  std::vector<StochasticValue> all;
  detail::enumerate(h, 0, 0.0, all);
  return all;
}

inline StochasticValue bestOf(const std::vector<StochasticValue>& values) {
  StochasticValue best = values.front();
  for (const auto& v : values)
    if (lexBetter(v.reward, v.time, best.reward, best.time)) best = v;
  return best;
}

}  // namespace osp::test
