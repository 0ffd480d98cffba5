#include "object_search_planner/core/solvers/heuristic.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "object_search_planner/core/solvers/insertion.h"

namespace osp {

std::vector<int> bestViewpointsForOrder(const SearchProblem& p, const std::vector<int>& order,
                                       const std::vector<double>& min_reward) {
  if (order.empty()) return {};
  if (!min_reward.empty() && min_reward.size() != order.size())
    throw std::invalid_argument("bestViewpointsForOrder: one min_reward per object in the order");
  auto allowed = [&](std::size_t k, int w) {
    return min_reward.empty() || p.nodeReward(w) >= min_reward[k] - toleranceFor(min_reward[k]);
  };
  const double inf = std::numeric_limits<double>::infinity();
  // Layered shortest path; layer k holds object order[k]'s viewpoints at first[k]..first[k+1).
  std::vector<std::size_t> first(order.size() + 1, 0);
  for (std::size_t k = 0; k < order.size(); ++k) first[k + 1] = first[k] + p.objects[order[k]].viewpoints.size();
  std::vector<double> dist(first.back(), inf);
  std::vector<int> from(first.back(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& vps = p.objects[order[k]].viewpoints;
    const int base = p.node(order[k], 0);
    for (std::size_t v = 0; v < vps.size(); ++v) {
      const int w = base + static_cast<int>(v);
      if (!allowed(k, w)) continue;
      double& d = dist[first[k] + v];
      if (k == 0) {
        d = p.travel(0, w) + vps[v].observe_time;
        continue;
      }
      const int prev_base = p.node(order[k - 1], 0);
      for (std::size_t u = 0; u < first[k] - first[k - 1]; ++u) {
        const double via = dist[first[k - 1] + u] + p.travel(prev_base + static_cast<int>(u), w) + vps[v].observe_time;
        if (via < d) d = via, from[first[k] + v] = static_cast<int>(u);
      }
    }
  }
  const std::size_t last = order.size() - 1;
  int best = 0;
  double best_t = inf;
  for (std::size_t v = 0; v < first[last + 1] - first[last]; ++v) {
    const double t = dist[first[last] + v] + p.travel(p.node(order[last], static_cast<int>(v)), 0);
    if (t < best_t) best_t = t, best = static_cast<int>(v);
  }
  if (!(best_t < inf)) return {};  // no allowed, reachable choice
  std::vector<int> nodes(order.size());
  for (std::size_t k = order.size(); k-- > 0;) {
    nodes[k] = p.node(order[k], best);
    best = from[first[k] + best];
  }
  return nodes;
}

std::vector<int> fasterViewpoints(const SearchProblem& p, const std::vector<int>& nodes) {
  std::vector<int> order;
  std::vector<double> floor;
  for (int w : nodes) order.push_back(p.objectOf(w)), floor.push_back(p.nodeReward(w));
  return bestViewpointsForOrder(p, order, floor);
}

namespace {

using Clock = std::chrono::steady_clock;

// Accept tours within this fraction of the best reward as the next current tour (measured on
// the 13 Set1 files the strict-descent VNS missed by > 1%: 0.01 -> 6 within 1%, 0.03 -> 12,
// 0.06 -> 10).
constexpr double kRecordDeviation = 0.03;

// A 2-for-1 swap over the budget at fixed order is re-routed when within this fraction of it;
// at most this many such moves are tried per call.
constexpr double kRerouteSlack = 0.10;
constexpr std::size_t kRerouteTries = 4;

// Granular cheapest insertion: a node's slots are tried next to the kSlotNeighbours objects of
// the tour nearest to it (and at both ends), not at every position; tours of at most
// kFullScanTour nodes are scanned whole. On 1000-node files the full scans were ~75% of the time.
constexpr std::size_t kSlotNeighbours = 10;
constexpr std::size_t kFullScanTour = 16;
// Likewise, 2-opt and or-opt on long tours try the moves that join a node to one of its
// kMoveNeighbours nearest tour objects.
constexpr std::size_t kMoveNeighbours = 8;

struct Tour {
  std::vector<int> nodes;
  double time = 0.0;
  double reward = 0.0;
};

class Vns {
 public:
  Vns(const SearchProblem& p, const SolveOptions& o)
      : p_(p), o_(o), rng_(o.seed),
        deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.time_limit_s))) {
    const std::size_t n = p_.numNodes(), m = p_.numObjects();
    obs_.resize(n);
    reward_.resize(n);
    for (std::size_t w = 0; w < n; ++w)
      obs_[w] = p_.observeTime(static_cast<int>(w)), reward_[w] = p_.nodeReward(static_cast<int>(w));
    position_of_object_.assign(m, -1);
    slot_of_node_.resize(n);
    // Every node's list of all objects, nearest (round trip to their nearest viewpoint) first;
    // only tours longer than kFullScanTour read it, so small problems (the node's replans) skip
    // its O(n^2) set-up.
    if (m <= kFullScanTour) return;
    nearest_objects_.resize(n * m);
    std::vector<double> dist(m);
    for (std::size_t w = 0; w < n; ++w) {
      std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
      for (std::size_t v = 1; v < n; ++v) {
        const int j = p_.objectOf(static_cast<int>(v));
        dist[j] = std::min(dist[j], p_.travel(static_cast<int>(w), static_cast<int>(v)) + p_.travel(static_cast<int>(v), static_cast<int>(w)));
      }
      const auto row = nearest_objects_.begin() + static_cast<std::ptrdiff_t>(w * m);
      std::iota(row, row + static_cast<std::ptrdiff_t>(m), 0);
      std::stable_sort(row, row + static_cast<std::ptrdiff_t>(m), [&](int x, int y) { return dist[x] < dist[y]; });
    }
  }

  Tour run(std::size_t& iterations) {
    Tour current = make(greedyInsertion(p_, o_.budget));
    if (o_.initial_plan) {
      Tour given = make(nodesOfPlan(p_, *o_.initial_plan));
      if (fitsBudget(given.time, o_.budget) && better(given, current)) current = given;
    }
    improve(current);
    deepen(current);
    Tour best = current;
    report(best);
    const int kmax = std::max(1, std::min<int>(static_cast<int>(p_.numObjects()) / 2, 30));
    int k = 1;
    std::size_t last_gain = 0;
    while (!timeUp()) {
      ++iterations;
      Tour cand = current;
      shake(cand, k);
      improve(cand, 0.3);
      if (better(cand, best)) {
        deepen(cand);
        best = cand;
        last_gain = iterations;
        report(best);
      }
      // Stagnation: stop (when asked: auto and warm starts want a quick incumbent) or restart
      // from a noisy greedy tour, keeping the best.
      if (iterations - last_gain > std::max<std::size_t>(2000, 200 * p_.numObjects())) {
        if (o_.stop_on_stagnation) break;
        current = Tour{};
        insertAll(current, 1.0);
        improve(current, 0.5);
        last_gain = iterations;
        k = 1;
      }
      if (better(cand, current)) {
        current = cand;
        k = 1;
      } else if (cand.reward >= best.reward * (1 - kRecordDeviation)) {
        // Record-to-record travel: moving on from a slightly worse tour escapes the deep local
        // optima that strict descent sat in for 100,000+ iterations on files like 20rat99_T80_p1.
        current = cand;
        k = k % kmax + 1;
      } else {
        k = k % kmax + 1;
        // Occasionally restart from the best tour to intensify around it.
        if (k == 1) current = best;
      }
      if (best.reward >= max_reward_ - toleranceFor(max_reward_) && iterations > 200) break;
    }
    return best;
  }

 private:
  // Reads the clock on every 16th call only (the calls sit in inner loops of microseconds).
  bool timeUp() {
    if (expired_ || (++clock_calls_ & 15) != 0) return expired_;
    return expired_ = Clock::now() > deadline_ || cancelled(o_);
  }

  void report(const Tour& best) const {
    if (!o_.on_progress) return;
    o_.on_progress({"heuristic", std::chrono::duration<double>(Clock::now() - started_).count(), best.reward, std::nullopt});
  }

  Tour make(std::vector<int> nodes) const {
    Tour t;
    t.nodes = std::move(nodes);
    t.time = tourTime(p_, t.nodes);
    t.reward = tourReward(p_, t.nodes);
    return t;
  }

  static bool better(const Tour& a, const Tour& b) { return lexBetter(a.reward, a.time, b.reward, b.time); }

  // Lexicographic local search: shorten the tour, then add objects, then swap objects.
  void improve(Tour& t, double noise = 0.0) {
    for (int round = 0; round < 50 && !timeUp(); ++round) {
      shorten(t);
      const bool added = insertAll(t, round == 0 ? noise : 0.0);
      const bool swapped = swapIn(t);
      if (!added && !swapped) break;
    }
  }

  // The costlier 2-for-1 swap, only on new best tours (on every local search it cost 3-4x the
  // iterations on 1000-node files), each success followed by the ordinary local search.
  void deepen(Tour& t) {
    while (!timeUp() && swapTwoForOne(t)) improve(t);  // each step strictly better: terminates
  }

  // 2-opt and or-opt with fixed viewpoints, then exact viewpoint re-selection; until no gain.
  void shorten(Tour& t) {
    for (bool gain = true; gain && !timeUp();) {
      const bool reversed = twoOpt(t), moved = orOpt(t);  // both, in this order
      gain = reversed || moved;
      Tour reselected = make(fasterViewpoints(p_, t.nodes));
      if (reselected.nodes.size() == t.nodes.size() && reselected.time < t.time - toleranceFor(t.time) &&
          better(reselected, t)) {
        t = std::move(reselected);
        gain = true;
      }
    }
  }

  // Travel times from node w (row-major matrix).
  const double* row(int w) const { return p_.travelMatrix().data() + static_cast<std::size_t>(w) * p_.numNodes(); }

  int at(const Tour& t, std::ptrdiff_t i) const {
    return i < 0 || i >= static_cast<std::ptrdiff_t>(t.nodes.size()) ? 0 : t.nodes[i];
  }

  // Reverses segments while that shortens the tour. Long tours try only the reversals that make
  // a node adjacent to one of its kMoveNeighbours nearest tour objects (neighbour lists).
  bool twoOpt(Tour& t) {
    bool any = false;
    std::vector<double> back;  // back[q]: the reversal's extra cost of edges 0..q-1 (asymmetric)
    auto prepare = [&] {
      indexPositions(t.nodes);
      if (symmetric_) return;
      back.assign(t.nodes.size(), 0.0);
      for (std::size_t e = 0; e + 1 < t.nodes.size(); ++e)
        back[e + 1] = back[e] + p_.travel(t.nodes[e + 1], t.nodes[e]) - p_.travel(t.nodes[e], t.nodes[e + 1]);
    };
    // Reverse nodes[i..j] if that is shorter.
    auto tryReverse = [&](std::ptrdiff_t i, std::ptrdiff_t j) {
      const int a = at(t, i - 1), b = t.nodes[i], c = t.nodes[j], d = at(t, j + 1);
      double delta = p_.travel(a, c) + p_.travel(b, d) - p_.travel(a, b) - p_.travel(c, d);
      if (!symmetric_) delta += back[j] - back[i];
      if (delta >= -1e-9) return;
      std::reverse(t.nodes.begin() + i, t.nodes.begin() + j + 1);
      t.time = tourTime(p_, t.nodes);
      any = true;
      prepare();
    };
    prepare();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(t.nodes.size());
    if (t.nodes.size() <= kFullScanTour) {
      for (std::ptrdiff_t i = 0; i < n - 1 && !timeUp(); ++i)
        for (std::ptrdiff_t j = i + 1; j < n; ++j) tryReverse(i, j);
      return any;
    }
    for (std::ptrdiff_t p = -1; p < n - 1 && !timeUp(); ++p) {
      std::ptrdiff_t near[kMoveNeighbours];
      std::size_t count = 0;
      forNearPositions(at(t, p), kMoveNeighbours, [&](std::size_t q) { near[count++] = static_cast<std::ptrdiff_t>(q); });
      for (std::size_t c = 0; c < count; ++c) {
        const std::ptrdiff_t q = near[c];  // makes nodes[p] and nodes[q] adjacent
        if (q > p + 1) tryReverse(p + 1, q);
        else if (q + 1 < p) tryReverse(q + 1, p);
      }
    }
    return any;
  }

  // Moves a segment of 1-3 nodes to its best other place (same direction; long tours: next to
  // the kMoveNeighbours tour objects nearest to its ends); no copies until a move is taken.
  bool orOpt(Tour& t) {
    bool any = false;
    indexPositions(t.nodes);
    for (std::size_t len = 1; len <= 3; ++len)
      for (std::size_t i = 0; i + len <= t.nodes.size() && !timeUp(); ++i) {
        const std::size_t k = t.nodes.size(), end = i + len;
        const int a = at(t, static_cast<std::ptrdiff_t>(i) - 1), first = t.nodes[i], last = t.nodes[end - 1],
                  b = at(t, static_cast<std::ptrdiff_t>(end));
        const double removed = p_.travel(a, first) + p_.travel(last, b) - p_.travel(a, b);
        double best_delta = -1e-9;
        std::size_t best_q = 0;
        // Between nodes[q - 1] and nodes[q] (the start at either end), outside the segment.
        const double* from_last = row(last);
        const double* to_first = symmetric_ ? row(first) : nullptr;  // rows: kinder to the caches
        auto consider = [&](std::size_t q) {
          if (q >= i && q <= end) return;
          const int u = q == 0 ? 0 : t.nodes[q - 1], v = q == k ? 0 : t.nodes[q];
          const double delta =
              (to_first ? to_first[u] : p_.travel(u, first)) + from_last[v] - edge_time_[q] - removed;
          if (delta < best_delta) best_delta = delta, best_q = q;
        };
        if (k <= kFullScanTour) {
          for (std::size_t q = 0; q <= k; ++q) consider(q);
        } else {  // next to the segment's ends' nearest tour objects, or at the tour's ends
          consider(0), consider(k);
          forNearPositions(first, kMoveNeighbours, [&](std::size_t q) { consider(q + 1); });
          forNearPositions(last, kMoveNeighbours, [&](std::size_t q) { consider(q); });
        }
        if (best_delta < -1e-9) {
          std::vector<int> nodes;
          nodes.reserve(k);
          auto copy = [&](std::size_t from, std::size_t to) { nodes.insert(nodes.end(), t.nodes.begin() + from, t.nodes.begin() + to); };
          if (best_q < i) {
            copy(0, best_q), copy(i, end), copy(best_q, i), copy(end, k);
          } else {
            copy(0, i), copy(end, best_q), copy(i, end), copy(best_q, k);
          }
          const double time = tourTime(p_, nodes);
          if (time < t.time - 1e-9) {
            t.nodes = std::move(nodes);
            t.time = time;
            any = true;
            indexPositions(t.nodes);
          }
        }
      }
    return any;
  }

  // insertionDelta with the observation time read from obs_ (the hot loops' main cost).
  double addedTime(const std::vector<int>& nodes, int w, std::size_t pos) const {
    const int a = pos == 0 ? 0 : nodes[pos - 1], b = pos == nodes.size() ? 0 : nodes[pos];
    return p_.travel(a, w) + obs_[w] + p_.travel(w, b) - (nodes.empty() ? 0.0 : p_.travel(a, b));
  }

  struct Slot {
    double added = std::numeric_limits<double>::infinity();
    std::size_t pos = 0;
  };

  // Exact: every position.
  Slot scanSlots(const std::vector<int>& nodes, int w) const {
    Slot s;
    for (std::size_t pos = 0; pos <= nodes.size(); ++pos) {
      const double d = addedTime(nodes, w, pos);
      if (d < s.added) s = {d, pos};
    }
    return s;
  }

  // Marks where each object sits in `nodes` and caches its edges' travel times, for cheapestSlot.
  void indexPositions(const std::vector<int>& nodes) {
    for (int j : indexed_objects_) position_of_object_[j] = -1;
    indexed_objects_.clear();
    edge_time_.resize(nodes.size() + 1);
    for (std::size_t i = 0; i <= nodes.size(); ++i) {
      edge_time_[i] = p_.travel(i == 0 ? 0 : nodes[i - 1], i == nodes.size() ? 0 : nodes[i]);
      if (i == nodes.size()) break;
      const int j = p_.objectOf(nodes[i]);
      position_of_object_[j] = static_cast<int>(i);
      indexed_objects_.push_back(j);
    }
  }

  // Granular: both ends of the tour and both sides of the kSlotNeighbours tour objects nearest
  // to w. `nodes` must be the tour last passed to indexPositions.
  Slot cheapestSlot(const std::vector<int>& nodes, int w) const {
    const std::size_t k = nodes.size();
    if (k <= kFullScanTour) return scanSlots(nodes, w);
    // Row w only when symmetric: one row is far kinder to the caches than a column.
    const double* out = row(w);
    auto into = [&](int a) { return symmetric_ ? out[a] : p_.travel(a, w); };
    Slot s;
    auto consider = [&](std::size_t pos, double from_prev, double to_next) {
      const double d = from_prev + obs_[w] + to_next - edge_time_[pos];
      if (d < s.added) s = {d, pos};
    };
    consider(0, into(0), out[nodes[0]]);
    consider(k, into(nodes[k - 1]), out[0]);
    forNearPositions(w, kSlotNeighbours, [&](std::size_t i) {
      const int x = nodes[i];
      if (i > 0) consider(i, into(nodes[i - 1]), out[x]);
      if (i + 1 < k) consider(i + 1, into(x), out[nodes[i + 1]]);
    });
    return s;
  }

  // Calls f(position) for the `count` objects of the indexed tour nearest to node w (its own
  // object included when it is in the tour).
  template <class F>
  void forNearPositions(int w, std::size_t count, F&& f) const {
    const std::size_t m = p_.numObjects();
    const int* near = nearest_objects_.data() + static_cast<std::size_t>(w) * m;
    for (std::size_t q = 0, found = 0; q < m && found < count; ++q) {
      const int pos = position_of_object_[near[q]];
      if (pos < 0) continue;
      ++found;
      f(static_cast<std::size_t>(pos));
    }
  }

  // Cheapest insertions of unvisited objects while the budget allows, best reward per added
  // second first (scores perturbed by `noise` after a shake). Each candidate's cheapest slot is
  // kept up to date in O(1) per insertion, except when its slot was the edge just split.
  bool insertAll(Tour& t, double noise = 0.0) {
    std::vector<char> used(p_.numObjects(), 0);
    for (int w : t.nodes) used[p_.objectOf(w)] = 1;
    std::vector<int> cand;
    std::vector<Slot> slot;
    std::vector<double> jitter;
    std::uniform_real_distribution<double> u(0.0, noise);
    indexPositions(t.nodes);
    for (int w = 1; w < static_cast<int>(p_.numNodes()); ++w)
      if (!used[p_.objectOf(w)]) {
        cand.push_back(w);
        slot.push_back(cheapestSlot(t.nodes, w));
        jitter.push_back(noise > 0 ? 1.0 + u(rng_) : 1.0);
      }
    int pick = -1;
    double best_score = -1.0;
    auto rate = [&](std::size_t c) {  // the next pick: best reward per added second that fits
      if (!fitsBudget(t.time + slot[c].added, o_.budget)) return;
      const double score = jitter[c] * reward_[cand[c]] / std::max(slot[c].added, 1e-12);
      if (score > best_score) best_score = score, pick = static_cast<int>(c);
    };
    auto ratedAll = [&] {
      pick = -1, best_score = -1.0;
      for (std::size_t c = 0; c < cand.size(); ++c)
        if (cand[c] >= 0) rate(c);
    };
    ratedAll();
    bool any = false;
    while (pick >= 0 && !timeUp()) {
      const int w = cand[pick];
      const std::size_t pos = slot[pick].pos;
      std::vector<int> nodes = t.nodes;
      nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(pos), w);
      Tour next = make(std::move(nodes));
      if (!fitsBudget(next.time, o_.budget)) {  // deltas drift on non-metric matrices: recheck
        slot[pick].added = std::numeric_limits<double>::infinity();
        ratedAll();
        continue;
      }
      t = std::move(next);
      any = true;
      indexPositions(t.nodes);
      const int obj = p_.objectOf(w);
      pick = -1, best_score = -1.0;
      for (std::size_t c = 0; c < cand.size(); ++c) {
        if (cand[c] < 0) continue;
        if (p_.objectOf(cand[c]) == obj) {
          cand[c] = -1;
          continue;
        }
        if (slot[c].pos == pos) {
          slot[c] = cheapestSlot(t.nodes, cand[c]);
        } else {
          if (slot[c].pos > pos) ++slot[c].pos;
          for (std::size_t q : {pos, pos + 1}) {
            const double d = addedTime(t.nodes, cand[c], q);
            if (d < slot[c].added) slot[c] = {d, q};
          }
        }
        rate(c);
      }
    }
    // swapIn, next in the local search, starts from these slots when the tour is unchanged.
    slots_tour_ = t.nodes;
    for (std::size_t c = 0; c < cand.size(); ++c)
      if (cand[c] >= 0) slot_of_node_[cand[c]] = slot[c];
    return any;
  }

  // Replaces one visited object by an unvisited one: more reward within the budget, or the same
  // reward faster. Candidate times come from removal savings and cheapest slots, and the chosen
  // swap is checked exactly. The partner of a slot away from the removed node is found by binary
  // search: positions sorted by saving, with the least-reward positions of each prefix.
  bool swapIn(Tour& t) {
    if (t.nodes.empty()) return false;
    std::vector<char> used(p_.numObjects(), 0);
    for (int w : t.nodes) used[p_.objectOf(w)] = 1;
    const std::size_t k = t.nodes.size();
    std::vector<double> saving(k), reward(k);
    for (std::size_t i = 0; i < k; ++i) saving[i] = removalSaving(p_, t.nodes, i), reward[i] = reward_[t.nodes[i]];
    indexPositions(t.nodes);
    std::vector<int> by_saving(k);
    std::iota(by_saving.begin(), by_saving.end(), 0);
    std::stable_sort(by_saving.begin(), by_saving.end(), [&](int a, int b) { return saving[a] > saving[b]; });
    std::vector<double> saving_sorted(k);
    for (std::size_t q = 0; q < k; ++q) saving_sorted[q] = saving[by_saving[q]];
    // least[q]: the three positions of by_saving[0..q] with the least reward (ties: more saving);
    // three, because a slot excludes at most two positions (the removed node's edges).
    std::vector<std::array<int, 3>> least(k);
    for (std::size_t q = 0; q < k; ++q) {
      std::array<int, 3> l = q == 0 ? std::array<int, 3>{-1, -1, -1} : least[q - 1];
      const int x = by_saving[q];
      std::size_t at = 0;
      while (at < l.size() && l[at] >= 0 && reward[l[at]] <= reward[x]) ++at;
      if (at < l.size()) {
        for (std::size_t e = l.size() - 1; e > at; --e) l[e] = l[e - 1];
        l[at] = x;
      }
      least[q] = l;
    }
    const bool from_insert_all = slots_tour_ == t.nodes;
    double best_r = t.reward, best_t = t.time;
    int best_i = -1, best_w = -1;
    std::size_t best_pos = 0;
    auto offer = [&](double r, double time, std::size_t i, int w, std::size_t pos) {
      if (fitsBudget(time, o_.budget) && lexBetter(r, time, best_r, best_t))
        best_r = r, best_t = time, best_i = static_cast<int>(i), best_w = w, best_pos = pos;
    };
    for (int w = 1; w < static_cast<int>(p_.numNodes()) && !timeUp(); ++w) {
      if (used[p_.objectOf(w)]) continue;
      const Slot s = from_insert_all && slot_of_node_[w].added < std::numeric_limits<double>::infinity()
                         ? slot_of_node_[w]
                         : cheapestSlot(t.nodes, w);
      const double rw = reward_[w];
      // The slot touches the removed node: w takes its gap.
      for (std::size_t i = s.pos == 0 ? 0 : s.pos - 1; i <= s.pos && i < k; ++i) {
        const int a = i == 0 ? 0 : t.nodes[i - 1], b = i + 1 == k ? 0 : t.nodes[i + 1];
        offer(t.reward - reward[i] + rw,
              t.time - saving[i] + p_.travel(a, w) + obs_[w] + p_.travel(w, b) - (k == 1 ? 0.0 : p_.travel(a, b)), i, w, i);
      }
      // Elsewhere: the removals that keep the budget are a prefix of by_saving.
      const double need = t.time + s.added - o_.budget - toleranceFor(o_.budget);
      const std::size_t fit = static_cast<std::size_t>(
          std::upper_bound(saving_sorted.begin(), saving_sorted.end(), need, std::greater<double>()) - saving_sorted.begin());
      if (fit == 0) continue;
      for (int i : least[fit - 1]) {
        if (i < 0) break;
        if (static_cast<std::size_t>(i) == s.pos || static_cast<std::size_t>(i) + 1 == s.pos) continue;
        offer(t.reward - reward[i] + rw, t.time - saving[i] + s.added, i, w, s.pos > static_cast<std::size_t>(i) ? s.pos - 1 : s.pos);
        break;
      }
    }
    if (best_i < 0) return false;
    std::vector<int> nodes = t.nodes;
    nodes.erase(nodes.begin() + best_i);
    nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(best_pos), best_w);
    Tour c = make(std::move(nodes));
    if (!fitsBudget(c.time, o_.budget) || !better(c, t)) return false;
    t = std::move(c);
    return true;
  }

  struct TwoForOne {
    double reward = 0.0, time = 0.0;
    std::size_t i = 0, j = 0, pos = 0;
    int w = -1;
  };

  // The tour without its nodes at positions i and j.
  static void withoutPair(const std::vector<int>& nodes, std::size_t i, std::size_t j, std::vector<int>& out) {
    out.clear();
    for (std::size_t q = 0; q < nodes.size(); ++q)
      if (q != i && q != j) out.push_back(nodes[q]);
  }

  std::vector<int> applied(const Tour& t, const TwoForOne& m) const {
    std::vector<int> nodes;
    withoutPair(t.nodes, m.i, m.j, nodes);
    nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(m.pos), m.w);
    return nodes;
  }

  // Replaces two visited objects by one unvisited object worth at least as much: the move that
  // 1-for-1 swaps and reward-per-time re-insertion cannot make (28pr136_T40_p2's optimum drops
  // two cheap objects for one far one). Pairs are pruned by reward before any time is computed.
  // Times at fixed order are exact; when no move fits the budget at fixed order, the few
  // reward-gaining moves closest to it are re-routed (2-opt, or-opt, viewpoints) and checked.
  bool swapTwoForOne(Tour& t) {
    const std::size_t k = t.nodes.size();
    if (k < 2) return false;
    std::vector<char> used(p_.numObjects(), 0);
    for (int w : t.nodes) used[p_.objectOf(w)] = 1;
    std::vector<double> saving(k), reward(k);
    for (std::size_t i = 0; i < k; ++i) saving[i] = removalSaving(p_, t.nodes, i), reward[i] = reward_[t.nodes[i]];
    indexPositions(t.nodes);
    const double reward_tol = toleranceFor(t.reward);
    const double reroute_limit = o_.budget * (1.0 + kRerouteSlack);
    TwoForOne fit{t.reward, t.time};
    std::vector<TwoForOne> over;  // the kRerouteTries fastest over-budget gains, by time
    std::vector<int> reduced;
    for (int w = 1; w < static_cast<int>(p_.numNodes()) && !timeUp(); ++w) {
      if (used[p_.objectOf(w)]) continue;
      const double rw = reward_[w];
      Slot s;
      bool have_slot = false;
      for (std::size_t i = 0; i + 1 < k; ++i)
        for (std::size_t j = i + 1; j < k; ++j) {
          const double r = t.reward - reward[i] - reward[j] + rw;
          if (r < fit.reward - reward_tol) continue;
          double removed;
          if (j == i + 1) {
            const int a = i == 0 ? 0 : t.nodes[i - 1], b = j + 1 == k ? 0 : t.nodes[j + 1];
            removed = p_.travel(a, t.nodes[i]) + p_.observeTime(t.nodes[i]) + p_.travel(t.nodes[i], t.nodes[j]) +
                      p_.observeTime(t.nodes[j]) + p_.travel(t.nodes[j], b) - p_.travel(a, b);
          } else {
            removed = saving[i] + saving[j];
          }
          if (!have_slot) s = cheapestSlot(t.nodes, w), have_slot = true;
          Slot in = s;
          if (s.pos == i || s.pos == i + 1 || s.pos == j || s.pos == j + 1) {
            // The cached slot borders a removed node: search the reduced tour.
            withoutPair(t.nodes, i, j, reduced);
            in = scanSlots(reduced, w);
          } else {
            in.pos -= (s.pos > i) + (s.pos > j);
          }
          const TwoForOne m{r, t.time - removed + in.added, i, j, in.pos, w};
          if (fitsBudget(m.time, o_.budget)) {
            if (lexBetter(m.reward, m.time, fit.reward, fit.time)) fit = m;
          } else if (fit.w < 0 && r > t.reward + reward_tol && m.time <= reroute_limit &&
                     (over.size() < kRerouteTries || m.time < over.back().time)) {
            over.insert(std::upper_bound(over.begin(), over.end(), m,
                                         [](const TwoForOne& a, const TwoForOne& b) { return a.time < b.time; }),
                        m);
            if (over.size() > kRerouteTries) over.pop_back();
          }
        }
    }
    if (fit.w >= 0) {
      Tour c = make(applied(t, fit));
      if (fitsBudget(c.time, o_.budget) && better(c, t)) {
        t = std::move(c);
        return true;
      }
    }
    for (const TwoForOne& m : over) {
      Tour c = make(applied(t, m));
      shorten(c);
      if (fitsBudget(c.time, o_.budget) && better(c, t)) {
        t = std::move(c);
        return true;
      }
    }
    return false;
  }

  // Shaking of size k: remove a random segment of k objects, or k random objects, or force k
  // random unvisited objects in (cheapest slot) and repair the budget by dropping the objects
  // that save the most time per reward lost.
  void shake(Tour& t, int k) {
    const int kind = std::uniform_int_distribution<int>(0, 2)(rng_);
    if (kind == 2) {
      forceIn(t, k);
      return;
    }
    if (t.nodes.empty()) return;
    k = std::min<int>(k, static_cast<int>(t.nodes.size()));
    if (kind == 0) {
      const std::size_t start = std::uniform_int_distribution<std::size_t>(0, t.nodes.size() - k)(rng_);
      t.nodes.erase(t.nodes.begin() + start, t.nodes.begin() + start + k);
    } else {
      for (int r = 0; r < k; ++r)
        t.nodes.erase(t.nodes.begin() + std::uniform_int_distribution<std::size_t>(0, t.nodes.size() - 1)(rng_));
    }
    t = make(std::move(t.nodes));
  }

  void forceIn(Tour& t, int k) {
    std::vector<char> used(p_.numObjects(), 0);
    for (int w : t.nodes) used[p_.objectOf(w)] = 1;
    std::vector<int> free;
    for (int w = 1; w < static_cast<int>(p_.numNodes()); ++w)
      if (!used[p_.objectOf(w)]) free.push_back(w);
    std::vector<char> forced(p_.numNodes(), 0);
    for (int r = 0; r < k && !free.empty(); ++r) {
      const std::size_t pick = std::uniform_int_distribution<std::size_t>(0, free.size() - 1)(rng_);
      const int w = free[pick];
      const Slot s = scanSlots(t.nodes, w);
      t.nodes.insert(t.nodes.begin() + static_cast<std::ptrdiff_t>(s.pos), w);
      forced[w] = 1;
      const int obj = p_.objectOf(w);
      free.erase(std::remove_if(free.begin(), free.end(), [&](int v) { return p_.objectOf(v) == obj; }), free.end());
    }
    t = make(std::move(t.nodes));
    while (!fitsBudget(t.time, o_.budget) && !t.nodes.empty()) {
      std::size_t worst = 0;
      double worst_score = std::numeric_limits<double>::infinity();
      bool any = false;
      for (std::size_t i = 0; i < t.nodes.size(); ++i) {
        if (forced[t.nodes[i]] && t.nodes.size() > 1) continue;
        const double score = p_.nodeReward(t.nodes[i]) / std::max(removalSaving(p_, t.nodes, i), 1e-12);
        if (score < worst_score) worst_score = score, worst = i, any = true;
      }
      if (!any) {  // only forced objects left: drop the last one forced
        for (std::size_t i = t.nodes.size(); i-- > 0;)
          if (forced[t.nodes[i]]) {
            worst = i;
            break;
          }
      }
      forced[t.nodes[worst]] = 0;
      t.nodes.erase(t.nodes.begin() + static_cast<std::ptrdiff_t>(worst));
      t = make(std::move(t.nodes));
    }
  }

  const SearchProblem& p_;
  const SolveOptions& o_;
  std::mt19937 rng_;
  const Clock::time_point started_ = Clock::now();
  const Clock::time_point deadline_;
  bool expired_ = false;
  unsigned clock_calls_ = 0;
  const bool symmetric_ = p_.isSymmetric();
  std::vector<double> obs_, reward_;       // observation time and reward per node
  std::vector<int> nearest_objects_;       // per node: all objects, nearest first (long tours only)
  std::vector<int> position_of_object_;    // in the tour last indexed, -1 if not in it
  std::vector<int> indexed_objects_;
  std::vector<double> edge_time_;          // travel time into each position of that tour
  std::vector<int> slots_tour_;            // the tour insertAll left slot_of_node_ for
  std::vector<Slot> slot_of_node_;
  const double max_reward_ = p_.maxReward();
};

}  // namespace

SolveResult HeuristicSolver::solve(const SearchProblem& problem, const SolveOptions& options) {
  validateOptions(options);
  const auto t0 = Clock::now();
  SolveResult res;
  res.solver = name();
  if (options.min_reward > 0) {
    // The CMDP query: reach min_reward as fast as possible, then trim by local search.
    std::vector<int> nodes;
    if (extendToReward(problem, nodes, options.min_reward)) {
      std::vector<int> faster = fasterViewpoints(problem, nodes);
      if (faster.size() == nodes.size()) nodes = std::move(faster);
    }
    const bool ok = rewardReaches(tourReward(problem, nodes), options.min_reward) &&
                    fitsBudget(tourTime(problem, nodes), options.budget);
    res.status = ok ? SolveStatus::Feasible : SolveStatus::Infeasible;
    if (ok) res.plan = planFromNodes(problem, nodes);
    res.message = ok ? "heuristic: not proven fastest" : "heuristic: found no plan reaching min_reward within the budget";
  } else {
    std::size_t iterations = 0;
    const Tour best = Vns(problem, options).run(iterations);
    res.plan = planFromNodes(problem, best.nodes);
    res.stats["vns_iterations"] = static_cast<double>(iterations);
    const bool all = best.reward >= problem.maxReward() - toleranceFor(problem.maxReward());
    res.status = SolveStatus::Feasible;
    res.message = all ? "heuristic: every object collected; the mission time is not proven minimal"
                      : "heuristic: not proven optimal";
  }
  res.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  finishResult(problem, options, res);
  return res;
}

}  // namespace osp
