#include "object_search_planner/core/solvers/heuristic.h"

#include <algorithm>
#include <chrono>
#include <limits>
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
  std::vector<std::vector<double>> dist(order.size());
  std::vector<std::vector<int>> from(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& vps = p.objects[order[k]].viewpoints;
    dist[k].assign(vps.size(), inf);
    from[k].assign(vps.size(), -1);
    for (std::size_t v = 0; v < vps.size(); ++v) {
      const int w = p.node(order[k], static_cast<int>(v));
      if (!allowed(k, w)) continue;
      if (k == 0) {
        dist[k][v] = p.travel(0, w) + vps[v].observe_time;
        continue;
      }
      const auto& prev = p.objects[order[k - 1]].viewpoints;
      for (std::size_t u = 0; u < prev.size(); ++u) {
        const double d = dist[k - 1][u] + p.travel(p.node(order[k - 1], static_cast<int>(u)), w) + vps[v].observe_time;
        if (d < dist[k][v]) dist[k][v] = d, from[k][v] = static_cast<int>(u);
      }
    }
  }
  const std::size_t last = order.size() - 1;
  int best = 0;
  double best_t = inf;
  for (std::size_t v = 0; v < dist[last].size(); ++v) {
    const double t = dist[last][v] + p.travel(p.node(order[last], static_cast<int>(v)), 0);
    if (t < best_t) best_t = t, best = static_cast<int>(v);
  }
  if (!(best_t < inf)) return {};  // no allowed, reachable choice
  std::vector<int> nodes(order.size());
  for (std::size_t k = order.size(); k-- > 0;) {
    nodes[k] = p.node(order[k], best);
    best = from[k][best];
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

struct Tour {
  std::vector<int> nodes;
  double time = 0.0;
  double reward = 0.0;
};

class Vns {
 public:
  Vns(const SearchProblem& p, const SolveOptions& o)
      : p_(p), o_(o), rng_(o.seed),
        deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.time_limit_s))) {}

  Tour run(std::size_t& iterations) {
    Tour current = make(greedyInsertion(p_, o_.budget));
    if (o_.initial_plan) {
      Tour given = make(nodesOfPlan(p_, *o_.initial_plan));
      if (fitsBudget(given.time, o_.budget) && better(given, current)) current = given;
    }
    improve(current);
    deepen(current);
    Tour best = current;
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
  bool timeUp() const { return Clock::now() > deadline_; }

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

  int at(const Tour& t, std::ptrdiff_t i) const {
    return i < 0 || i >= static_cast<std::ptrdiff_t>(t.nodes.size()) ? 0 : t.nodes[i];
  }

  bool twoOpt(Tour& t) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(t.nodes.size());
    bool any = false;
    const bool sym = symmetric_;
    for (std::ptrdiff_t i = 0; i < n - 1 && !timeUp(); ++i)
      for (std::ptrdiff_t j = i + 1; j < n; ++j) {
        // Reverse nodes[i..j].
        const int a = at(t, i - 1), b = t.nodes[i], c = t.nodes[j], d = at(t, j + 1);
        double delta = p_.travel(a, c) + p_.travel(b, d) - p_.travel(a, b) - p_.travel(c, d);
        if (!sym)
          for (std::ptrdiff_t k = i; k < j; ++k)
            delta += p_.travel(t.nodes[k + 1], t.nodes[k]) - p_.travel(t.nodes[k], t.nodes[k + 1]);
        if (delta < -1e-9) {
          std::reverse(t.nodes.begin() + i, t.nodes.begin() + j + 1);
          t.time = tourTime(p_, t.nodes);
          any = true;
        }
      }
    return any;
  }

  bool orOpt(Tour& t) {
    bool any = false;
    for (std::size_t len = 1; len <= 3; ++len)
      for (std::size_t i = 0; i + len <= t.nodes.size() && !timeUp(); ++i) {
        const int a = at(t, static_cast<std::ptrdiff_t>(i) - 1), first = t.nodes[i], last = t.nodes[i + len - 1],
                  b = at(t, static_cast<std::ptrdiff_t>(i + len));
        const double removed = p_.travel(a, first) + p_.travel(last, b) - p_.travel(a, b);
        std::vector<int> rest(t.nodes.begin(), t.nodes.begin() + i);
        rest.insert(rest.end(), t.nodes.begin() + i + len, t.nodes.end());
        double best_delta = -1e-9;
        std::size_t best_pos = 0;
        for (std::size_t pos = 0; pos <= rest.size(); ++pos) {
          if (pos == i) continue;
          const int u = pos == 0 ? 0 : rest[pos - 1], v = pos == rest.size() ? 0 : rest[pos];
          const double delta = p_.travel(u, first) + p_.travel(last, v) - p_.travel(u, v) - removed;
          if (delta < best_delta) best_delta = delta, best_pos = pos;
        }
        if (best_delta < -1e-9) {
          std::vector<int> seg(t.nodes.begin() + i, t.nodes.begin() + i + len);
          rest.insert(rest.begin() + best_pos, seg.begin(), seg.end());
          const double time = tourTime(p_, rest);
          if (time < t.time - 1e-9) {
            t.nodes = std::move(rest);
            t.time = time;
            any = true;
          }
        }
      }
    return any;
  }

  double addedTime(const Tour& t, int w, std::size_t pos) const { return insertionDelta(p_, t.nodes, w, pos); }

  struct Slot {
    double added = std::numeric_limits<double>::infinity();
    std::size_t pos = 0;
  };

  Slot cheapestSlot(const std::vector<int>& nodes, int w) const {
    Slot s;
    for (std::size_t pos = 0; pos <= nodes.size(); ++pos) {
      const double d = insertionDelta(p_, nodes, w, pos);
      if (d < s.added) s = {d, pos};
    }
    return s;
  }
  Slot cheapestSlot(const Tour& t, int w) const { return cheapestSlot(t.nodes, w); }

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
    for (int w = 1; w < static_cast<int>(p_.numNodes()); ++w)
      if (!used[p_.objectOf(w)]) {
        cand.push_back(w);
        slot.push_back(cheapestSlot(t, w));
        jitter.push_back(noise > 0 ? 1.0 + u(rng_) : 1.0);
      }
    bool any = false;
    while (!timeUp()) {
      int pick = -1;
      double best_score = -1.0;
      for (std::size_t c = 0; c < cand.size(); ++c) {
        if (cand[c] < 0 || !fitsBudget(t.time + slot[c].added, o_.budget)) continue;
        const double score = jitter[c] * p_.nodeReward(cand[c]) / std::max(slot[c].added, 1e-12);
        if (score > best_score) best_score = score, pick = static_cast<int>(c);
      }
      if (pick < 0) break;
      const int w = cand[pick];
      const std::size_t pos = slot[pick].pos;
      std::vector<int> nodes = t.nodes;
      nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(pos), w);
      Tour next = make(std::move(nodes));
      if (!fitsBudget(next.time, o_.budget)) {  // deltas drift on non-metric matrices: recheck
        slot[pick].added = std::numeric_limits<double>::infinity();
        continue;
      }
      t = std::move(next);
      any = true;
      const int obj = p_.objectOf(w);
      for (std::size_t c = 0; c < cand.size(); ++c) {
        if (cand[c] < 0) continue;
        if (p_.objectOf(cand[c]) == obj) {
          cand[c] = -1;
          continue;
        }
        if (slot[c].pos == pos) {
          slot[c] = cheapestSlot(t, cand[c]);
          continue;
        }
        if (slot[c].pos > pos) ++slot[c].pos;
        for (std::size_t q : {pos, pos + 1}) {
          const double d = addedTime(t, cand[c], q);
          if (d < slot[c].added) slot[c] = {d, q};
        }
      }
    }
    return any;
  }

  // Replaces one visited object by an unvisited one: more reward within the budget, or the same
  // reward faster. Candidate times come from removal savings and cached cheapest slots (O(k N)),
  // and the chosen swap is checked exactly.
  bool swapIn(Tour& t) {
    if (t.nodes.empty()) return false;
    std::vector<char> used(p_.numObjects(), 0);
    for (int w : t.nodes) used[p_.objectOf(w)] = 1;
    const std::size_t k = t.nodes.size();
    std::vector<double> saving(k);
    for (std::size_t i = 0; i < k; ++i) saving[i] = removalSaving(p_, t.nodes, i);
    double best_r = t.reward, best_t = t.time;
    int best_i = -1, best_w = -1;
    std::size_t best_pos = 0;
    for (int w = 1; w < static_cast<int>(p_.numNodes()) && !timeUp(); ++w) {
      if (used[p_.objectOf(w)]) continue;
      const Slot s = cheapestSlot(t, w);
      const double rw = p_.nodeReward(w);
      for (std::size_t i = 0; i < k; ++i) {
        const double reward = t.reward - p_.nodeReward(t.nodes[i]) + rw;
        if (reward < best_r - toleranceFor(best_r)) continue;
        double time;
        std::size_t pos = s.pos;
        if (s.pos == i || s.pos == i + 1) {  // the slot touches the removed node: use its gap
          const int a = i == 0 ? 0 : t.nodes[i - 1], b = i + 1 == k ? 0 : t.nodes[i + 1];
          time = t.time - saving[i] + p_.travel(a, w) + p_.observeTime(w) + p_.travel(w, b) - (k == 1 ? 0.0 : p_.travel(a, b));
          pos = i;
        } else {
          time = t.time - saving[i] + s.added;
          if (s.pos > i) --pos;
        }
        if (fitsBudget(time, o_.budget) && lexBetter(reward, time, best_r, best_t))
          best_r = reward, best_t = time, best_i = static_cast<int>(i), best_w = w, best_pos = pos;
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
    for (std::size_t i = 0; i < k; ++i) saving[i] = removalSaving(p_, t.nodes, i), reward[i] = p_.nodeReward(t.nodes[i]);
    const double reward_tol = toleranceFor(t.reward);
    const double reroute_limit = o_.budget * (1.0 + kRerouteSlack);
    TwoForOne fit{t.reward, t.time};
    std::vector<TwoForOne> over;  // the kRerouteTries fastest over-budget gains, by time
    std::vector<int> reduced;
    for (int w = 1; w < static_cast<int>(p_.numNodes()) && !timeUp(); ++w) {
      if (used[p_.objectOf(w)]) continue;
      const double rw = p_.nodeReward(w);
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
          if (!have_slot) s = cheapestSlot(t, w), have_slot = true;
          Slot in = s;
          if (s.pos == i || s.pos == i + 1 || s.pos == j || s.pos == j + 1) {
            // The cached slot borders a removed node: search the reduced tour.
            withoutPair(t.nodes, i, j, reduced);
            in = cheapestSlot(reduced, w);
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
      const Slot s = cheapestSlot(t, w);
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
  const Clock::time_point deadline_;
  const bool symmetric_ = p_.isSymmetric();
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
