#include "object_search_planner/core/solvers/detail/vns.h"

#include <algorithm>
#include <array>
#include <functional>
#include <numeric>

#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/insertion.h"

namespace osp::vns {

namespace {

// A 2-for-1 swap over the budget at fixed order is re-routed when within this fraction of it;
// at most this many such moves are tried per call.
constexpr double kRerouteSlack = 0.10;
constexpr std::size_t kRerouteTries = 4;

// The node at position i, the start beyond either end.
int nodeAt(const Tour& t, std::ptrdiff_t i) {
  return i < 0 || i >= static_cast<std::ptrdiff_t>(t.nodes.size()) ? 0 : t.nodes[i];
}

// The tour without its nodes at positions i and j.
void withoutPair(const std::vector<int>& nodes, std::size_t i, std::size_t j, std::vector<int>& out) {
  out.clear();
  for (std::size_t q = 0; q < nodes.size(); ++q)
    if (q != i && q != j) out.push_back(nodes[q]);
}

}  // namespace

Tour makeTour(const SearchProblem& p, std::vector<int> nodes) {
  Tour t;
  t.nodes = std::move(nodes);
  t.time = tourTime(p, t.nodes);
  t.reward = tourReward(p, t.nodes);
  return t;
}

bool better(const Tour& a, const Tour& b) { return lexBetter(a.reward, a.time, b.reward, b.time); }

TourIndex::TourIndex(const SearchProblem& sub, const TourIndex& full, const std::vector<int>& node_to_full)
    : p_(sub), symmetric_(sub.isSymmetric()) {
  const std::size_t n = p_.numNodes(), m = p_.numObjects();
  obs_.resize(n);
  reward_.resize(n);
  for (std::size_t w = 0; w < n; ++w)
    obs_[w] = p_.observeTime(static_cast<int>(w)), reward_[w] = p_.nodeReward(static_cast<int>(w));
  position_of_object_.assign(m, -1);
  if (m <= kFullScanTour) return;
  full_ = &full;
  node_to_full_ = node_to_full;
  local_object_.assign(full.p_.numObjects(), -1);
  for (std::size_t w = 1; w < n; ++w)
    local_object_[full.p_.objectOf(node_to_full[w])] = p_.objectOf(static_cast<int>(w));
  nearest_objects_.resize(n);
}

TourIndex::TourIndex(const SearchProblem& p) : p_(p), symmetric_(p.isSymmetric()) {
  const std::size_t n = p_.numNodes(), m = p_.numObjects();
  obs_.resize(n);
  reward_.resize(n);
  for (std::size_t w = 0; w < n; ++w)
    obs_[w] = p_.observeTime(static_cast<int>(w)), reward_[w] = p_.nodeReward(static_cast<int>(w));
  position_of_object_.assign(m, -1);
  // Every node's list of all objects, nearest (round trip to their nearest viewpoint) first;
  // only tours longer than kFullScanTour read it, row by row (nearestObjects).
  if (m > kFullScanTour) nearest_objects_.resize(n);
}

const int* TourIndex::nearestObjects(int w) const {
  std::vector<int>& row = nearest_objects_[static_cast<std::size_t>(w)];
  if (!row.empty()) return row.data();
  const std::size_t n = p_.numNodes(), m = p_.numObjects();
  if (full_) {  // the full index's row, filtered to this problem's objects: the same order
    const std::size_t full_m = full_->p_.numObjects();
    const int* full_row = full_->nearestObjects(node_to_full_[static_cast<std::size_t>(w)]);
    row.reserve(m);
    for (std::size_t q = 0; q < full_m; ++q)
      if (local_object_[full_row[q]] >= 0) row.push_back(local_object_[full_row[q]]);
    return row.data();
  }
  std::vector<double> dist(m, std::numeric_limits<double>::infinity());
  for (std::size_t v = 1; v < n; ++v) {
    const int j = p_.objectOf(static_cast<int>(v));
    dist[j] = std::min(dist[j], p_.travel(w, static_cast<int>(v)) + p_.travel(static_cast<int>(v), w));
  }
  row.resize(m);
  std::iota(row.begin(), row.end(), 0);
  std::stable_sort(row.begin(), row.end(), [&](int x, int y) { return dist[x] < dist[y]; });
  return row.data();
}

bool twoOpt(TourIndex& ix, Tour& t, ThrottledDeadline& deadline) {
  const SearchProblem& p = ix.problem();
  bool any = false;
  std::vector<double> back;  // back[q]: the reversal's extra cost of edges 0..q-1 (asymmetric)
  auto prepare = [&] {
    ix.index(t.nodes);
    if (ix.symmetric()) return;
    back.assign(t.nodes.size(), 0.0);
    for (std::size_t e = 0; e + 1 < t.nodes.size(); ++e)
      back[e + 1] = back[e] + p.travel(t.nodes[e + 1], t.nodes[e]) - p.travel(t.nodes[e], t.nodes[e + 1]);
  };
  // Reverse nodes[i..j] if that is shorter.
  auto tryReverse = [&](std::ptrdiff_t i, std::ptrdiff_t j) {
    const int a = nodeAt(t, i - 1), b = t.nodes[i], c = t.nodes[j], d = nodeAt(t, j + 1);
    double delta = p.travel(a, c) + p.travel(b, d) - p.travel(a, b) - p.travel(c, d);
    if (!ix.symmetric()) delta += back[j] - back[i];
    if (delta >= -1e-9) return;
    std::reverse(t.nodes.begin() + i, t.nodes.begin() + j + 1);
    t.time = tourTime(p, t.nodes);
    any = true;
    prepare();
  };
  prepare();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(t.nodes.size());
  if (t.nodes.size() <= kFullScanTour) {
    for (std::ptrdiff_t i = 0; i < n - 1 && !deadline.timeUp(); ++i)
      for (std::ptrdiff_t j = i + 1; j < n; ++j) tryReverse(i, j);
    return any;
  }
  for (std::ptrdiff_t at = -1; at < n - 1 && !deadline.timeUp(); ++at) {
    std::ptrdiff_t near[kMoveNeighbours];
    std::size_t count = 0;
    ix.forNearPositions(nodeAt(t, at), kMoveNeighbours,
                        [&](std::size_t q) { near[count++] = static_cast<std::ptrdiff_t>(q); });
    for (std::size_t c = 0; c < count; ++c) {
      const std::ptrdiff_t q = near[c];  // makes nodes[at] and nodes[q] adjacent
      if (q > at + 1)
        tryReverse(at + 1, q);
      else if (q + 1 < at)
        tryReverse(q + 1, at);
    }
  }
  return any;
}

// Same direction; long tours: next to the kMoveNeighbours tour objects nearest to the segment's
// ends. No copies until a move is taken.
bool orOpt(TourIndex& ix, Tour& t, ThrottledDeadline& deadline) {
  const SearchProblem& p = ix.problem();
  bool any = false;
  ix.index(t.nodes);
  for (std::size_t len = 1; len <= 3; ++len)
    for (std::size_t i = 0; i + len <= t.nodes.size() && !deadline.timeUp(); ++i) {
      const std::size_t k = t.nodes.size(), end = i + len;
      const int a = nodeAt(t, static_cast<std::ptrdiff_t>(i) - 1), first = t.nodes[i], last = t.nodes[end - 1],
                b = nodeAt(t, static_cast<std::ptrdiff_t>(end));
      const double removed = p.travel(a, first) + p.travel(last, b) - p.travel(a, b);
      double best_delta = -1e-9;
      std::size_t best_q = 0;
      // Between nodes[q - 1] and nodes[q] (the start at either end), outside the segment.
      const double* from_last = ix.row(last);
      const double* to_first = ix.symmetric() ? ix.row(first) : nullptr;  // rows: kinder to the caches
      auto consider = [&](std::size_t q) {
        if (q >= i && q <= end) return;
        const int u = q == 0 ? 0 : t.nodes[q - 1], v = q == k ? 0 : t.nodes[q];
        const double delta = (to_first ? to_first[u] : p.travel(u, first)) + from_last[v] - ix.edgeTime(q) - removed;
        if (delta < best_delta) best_delta = delta, best_q = q;
      };
      if (k <= kFullScanTour) {
        for (std::size_t q = 0; q <= k; ++q) consider(q);
      } else {  // next to the segment's ends' nearest tour objects, or at the tour's ends
        consider(0), consider(k);
        ix.forNearPositions(first, kMoveNeighbours, [&](std::size_t q) { consider(q + 1); });
        ix.forNearPositions(last, kMoveNeighbours, [&](std::size_t q) { consider(q); });
      }
      if (best_delta < -1e-9) {
        std::vector<int> nodes;
        nodes.reserve(k);
        auto copy = [&](std::size_t from, std::size_t to) {
          nodes.insert(nodes.end(), t.nodes.begin() + from, t.nodes.begin() + to);
        };
        if (best_q < i) {
          copy(0, best_q), copy(i, end), copy(best_q, i), copy(end, k);
        } else {
          copy(0, i), copy(end, best_q), copy(i, end), copy(best_q, k);
        }
        const double time = tourTime(p, nodes);
        if (time < t.time - 1e-9) {
          t.nodes = std::move(nodes);
          t.time = time;
          any = true;
          ix.index(t.nodes);
        }
      }
    }
  return any;
}

Slot TourIndex::scanSlots(const std::vector<int>& nodes, int w) const {
  Slot s;
  for (std::size_t pos = 0; pos <= nodes.size(); ++pos) {
    const double d = addedTime(nodes, w, pos);
    if (d < s.added) s = {d, pos};
  }
  return s;
}

void TourIndex::index(const std::vector<int>& nodes) {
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

Slot TourIndex::cheapestSlot(const std::vector<int>& nodes, int w) const {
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

// Each candidate's cheapest slot is kept up to date in O(1) per insertion, except when its slot
// was the edge just split.
bool ObjectMoves::insertAll(Tour& t, double noise) {
  std::vector<char> used(p_.numObjects(), 0);
  for (int w : t.nodes) used[p_.objectOf(w)] = 1;
  std::vector<int> cand;
  std::vector<Slot> slot;
  std::vector<double> jitter;
  std::uniform_real_distribution<double> u(0.0, noise);
  ix_.index(t.nodes);
  for (int w = 1; w < static_cast<int>(p_.numNodes()); ++w)
    if (!used[p_.objectOf(w)]) {
      cand.push_back(w);
      slot.push_back(ix_.cheapestSlot(t.nodes, w));
      jitter.push_back(noise > 0 ? 1.0 + u(rng_) : 1.0);
    }
  int pick = -1;
  double best_score = -1.0;
  auto rate = [&](std::size_t c) {  // the next pick: best reward per added second that fits
    if (!fitsBudget(t.time + slot[c].added, budget_)) return;
    const double score = jitter[c] * ix_.reward(cand[c]) / std::max(slot[c].added, 1e-12);
    if (score > best_score) best_score = score, pick = static_cast<int>(c);
  };
  auto ratedAll = [&] {
    pick = -1, best_score = -1.0;
    for (std::size_t c = 0; c < cand.size(); ++c)
      if (cand[c] >= 0) rate(c);
  };
  ratedAll();
  bool any = false;
  while (pick >= 0 && !deadline_.timeUp()) {
    const int w = cand[pick];
    const std::size_t pos = slot[pick].pos;
    std::vector<int> nodes = t.nodes;
    nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(pos), w);
    Tour next = makeTour(p_, std::move(nodes));
    if (!fitsBudget(next.time, budget_)) {  // deltas drift on non-metric matrices: recheck
      slot[pick].added = std::numeric_limits<double>::infinity();
      ratedAll();
      continue;
    }
    t = std::move(next);
    any = true;
    ix_.index(t.nodes);
    const int obj = p_.objectOf(w);
    pick = -1, best_score = -1.0;
    for (std::size_t c = 0; c < cand.size(); ++c) {
      if (cand[c] < 0) continue;
      if (p_.objectOf(cand[c]) == obj) {
        cand[c] = -1;
        continue;
      }
      if (slot[c].pos == pos) {
        slot[c] = ix_.cheapestSlot(t.nodes, cand[c]);
      } else {
        if (slot[c].pos > pos) ++slot[c].pos;
        for (std::size_t q : {pos, pos + 1}) {
          const double d = ix_.addedTime(t.nodes, cand[c], q);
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

// Candidate times come from removal savings and cheapest slots, and the chosen swap is checked
// exactly. The partner of a slot away from the removed node is found by binary search:
// positions sorted by saving, with the least-reward positions of each prefix.
bool ObjectMoves::swapIn(Tour& t) {
  if (t.nodes.empty()) return false;
  std::vector<char> used(p_.numObjects(), 0);
  for (int w : t.nodes) used[p_.objectOf(w)] = 1;
  const std::size_t k = t.nodes.size();
  std::vector<double> saving(k), reward(k);
  for (std::size_t i = 0; i < k; ++i) saving[i] = removalSaving(p_, t.nodes, i), reward[i] = ix_.reward(t.nodes[i]);
  ix_.index(t.nodes);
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
    if (fitsBudget(time, budget_) && lexBetter(r, time, best_r, best_t))
      best_r = r, best_t = time, best_i = static_cast<int>(i), best_w = w, best_pos = pos;
  };
  for (int w = 1; w < static_cast<int>(p_.numNodes()) && !deadline_.timeUp(); ++w) {
    if (used[p_.objectOf(w)]) continue;
    const Slot s = from_insert_all && slot_of_node_[w].added < std::numeric_limits<double>::infinity()
                       ? slot_of_node_[w]
                       : ix_.cheapestSlot(t.nodes, w);
    const double rw = ix_.reward(w);
    // The slot touches the removed node: w takes its gap.
    for (std::size_t i = s.pos == 0 ? 0 : s.pos - 1; i <= s.pos && i < k; ++i) {
      const int a = i == 0 ? 0 : t.nodes[i - 1], b = i + 1 == k ? 0 : t.nodes[i + 1];
      offer(t.reward - reward[i] + rw,
            t.time - saving[i] + p_.travel(a, w) + ix_.observeTime(w) + p_.travel(w, b) -
                (k == 1 ? 0.0 : p_.travel(a, b)),
            i, w, i);
    }
    // Elsewhere: the removals that keep the budget are a prefix of by_saving.
    const double need = t.time + s.added - budget_ - toleranceFor(budget_);
    const std::size_t fit = static_cast<std::size_t>(
        std::upper_bound(saving_sorted.begin(), saving_sorted.end(), need, std::greater<double>()) -
        saving_sorted.begin());
    if (fit == 0) continue;
    for (int i : least[fit - 1]) {
      if (i < 0) break;
      if (static_cast<std::size_t>(i) == s.pos || static_cast<std::size_t>(i) + 1 == s.pos) continue;
      offer(t.reward - reward[i] + rw, t.time - saving[i] + s.added, i, w,
            s.pos > static_cast<std::size_t>(i) ? s.pos - 1 : s.pos);
      break;
    }
  }
  if (best_i < 0) return false;
  std::vector<int> nodes = t.nodes;
  nodes.erase(nodes.begin() + best_i);
  nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(best_pos), best_w);
  Tour c = makeTour(p_, std::move(nodes));
  if (!fitsBudget(c.time, budget_) || !better(c, t)) return false;
  t = std::move(c);
  return true;
}

std::vector<int> ObjectMoves::applied(const Tour& t, const TwoForOne& m) const {
  std::vector<int> nodes;
  withoutPair(t.nodes, m.i, m.j, nodes);
  nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(m.pos), m.w);
  return nodes;
}

// The move that 1-for-1 swaps and reward-per-time re-insertion cannot make (28pr136_T40_p2's
// optimum drops two cheap objects for one far one). Pairs are pruned by reward before any time
// is computed. Times at fixed order are exact; when no move fits the budget at fixed order, the
// few reward-gaining moves closest to it are re-routed (2-opt, or-opt, viewpoints) and checked.
bool ObjectMoves::swapTwoForOne(Tour& t) {
  const std::size_t k = t.nodes.size();
  if (k < 2) return false;
  std::vector<char> used(p_.numObjects(), 0);
  for (int w : t.nodes) used[p_.objectOf(w)] = 1;
  std::vector<double> saving(k), reward(k);
  for (std::size_t i = 0; i < k; ++i) saving[i] = removalSaving(p_, t.nodes, i), reward[i] = ix_.reward(t.nodes[i]);
  ix_.index(t.nodes);
  const double reward_tol = toleranceFor(t.reward);
  const double reroute_limit = budget_ * (1.0 + kRerouteSlack);
  TwoForOne fit{t.reward, t.time};
  std::vector<TwoForOne> over;  // the kRerouteTries fastest over-budget gains, by time
  std::vector<int> reduced;
  for (int w = 1; w < static_cast<int>(p_.numNodes()) && !deadline_.timeUp(); ++w) {
    if (used[p_.objectOf(w)]) continue;
    const double rw = ix_.reward(w);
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
        if (!have_slot) s = ix_.cheapestSlot(t.nodes, w), have_slot = true;
        Slot in = s;
        if (s.pos == i || s.pos == i + 1 || s.pos == j || s.pos == j + 1) {
          // The cached slot borders a removed node: search the reduced tour.
          withoutPair(t.nodes, i, j, reduced);
          in = ix_.scanSlots(reduced, w);
        } else {
          in.pos -= (s.pos > i) + (s.pos > j);
        }
        const TwoForOne m{r, t.time - removed + in.added, i, j, in.pos, w};
        if (fitsBudget(m.time, budget_)) {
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
    Tour c = makeTour(p_, applied(t, fit));
    if (fitsBudget(c.time, budget_) && better(c, t)) {
      t = std::move(c);
      return true;
    }
  }
  for (const TwoForOne& m : over) {
    Tour c = makeTour(p_, applied(t, m));
    shorten(ix_, c, deadline_);
    if (fitsBudget(c.time, budget_) && better(c, t)) {
      t = std::move(c);
      return true;
    }
  }
  return false;
}

void ObjectMoves::forceIn(Tour& t, int k) {
  std::vector<char> used(p_.numObjects(), 0);
  for (int w : t.nodes) used[p_.objectOf(w)] = 1;
  std::vector<int> free;
  for (int w = 1; w < static_cast<int>(p_.numNodes()); ++w)
    if (!used[p_.objectOf(w)]) free.push_back(w);
  std::vector<char> forced(p_.numNodes(), 0);
  for (int r = 0; r < k && !free.empty(); ++r) {
    const std::size_t pick = std::uniform_int_distribution<std::size_t>(0, free.size() - 1)(rng_);
    const int w = free[pick];
    const Slot s = ix_.scanSlots(t.nodes, w);
    t.nodes.insert(t.nodes.begin() + static_cast<std::ptrdiff_t>(s.pos), w);
    forced[w] = 1;
    const int obj = p_.objectOf(w);
    free.erase(std::remove_if(free.begin(), free.end(), [&](int v) { return p_.objectOf(v) == obj; }), free.end());
  }
  t = makeTour(p_, std::move(t.nodes));
  fitBudget(p_, budget_, t, std::move(forced));
}

void fitBudget(const SearchProblem& problem, double budget, Tour& t, std::vector<char> keep) {
  if (keep.empty()) keep.assign(problem.numNodes(), 0);
  while (!fitsBudget(t.time, budget) && !t.nodes.empty()) {
    std::size_t worst = 0;
    double worst_score = std::numeric_limits<double>::infinity();
    bool any = false;
    for (std::size_t i = 0; i < t.nodes.size(); ++i) {
      if (keep[t.nodes[i]] && t.nodes.size() > 1) continue;
      const double score = problem.nodeReward(t.nodes[i]) / std::max(removalSaving(problem, t.nodes, i), 1e-12);
      if (score < worst_score) worst_score = score, worst = i, any = true;
    }
    if (!any) {  // only kept objects left: drop the last one
      for (std::size_t i = t.nodes.size(); i-- > 0;)
        if (keep[t.nodes[i]]) {
          worst = i;
          break;
        }
    }
    keep[t.nodes[worst]] = 0;
    t.nodes.erase(t.nodes.begin() + static_cast<std::ptrdiff_t>(worst));
    t = makeTour(problem, std::move(t.nodes));
  }
}

bool reselectViewpoints(const SearchProblem& p, Tour& t) {
  Tour reselected = makeTour(p, fasterViewpoints(p, t.nodes));
  if (reselected.nodes.size() == t.nodes.size() && reselected.time < t.time - toleranceFor(t.time) &&
      better(reselected, t)) {
    t = std::move(reselected);
    return true;
  }
  return false;
}

void shorten(TourIndex& ix, Tour& t, ThrottledDeadline& deadline) {
  for (bool gain = true; gain && !deadline.timeUp();) {
    const bool reversed = twoOpt(ix, t, deadline), moved = orOpt(ix, t, deadline);  // both, in this order
    gain = reversed || moved;
    if (reselectViewpoints(ix.problem(), t)) gain = true;
  }
}

}  // namespace osp::vns
