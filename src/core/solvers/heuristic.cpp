#include "object_search_planner/core/solvers/heuristic.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "object_search_planner/core/solvers/detail/vns.h"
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
using vns::Tour;

// Accept tours within this fraction of the best reward as the next current tour (measured on
// the 13 Set1 files the strict-descent VNS missed by > 1%: 0.01 -> 6 within 1%, 0.03 -> 12,
// 0.06 -> 10).
constexpr double kRecordDeviation = 0.03;

// The search itself: local search (route moves, then object moves) around a current tour,
// shaking of growing size, record-to-record acceptance, restarts on stagnation. The moves are
// in detail/vns.h.
class Vns {
 public:
  Vns(const SearchProblem& p, const SolveOptions& o)
      : p_(p), o_(o), rng_(o.seed), deadline_(o), index_(p), moves_(index_, o.budget, deadline_, rng_) {}

  Tour run(std::size_t& iterations) {
    Tour current = make(greedyInsertion(p_, o_.budget, {}, [this] { return deadline_.timeUp(); }));
    if (o_.initial_plan) {
      Tour given = make(nodesOfPlan(p_, *o_.initial_plan));
      if (fitsBudget(given.time, o_.budget) && vns::better(given, current)) current = given;
    }
    improve(current);
    deepen(current);
    Tour best = current;
    report(best);
    const int kmax = std::max(1, std::min<int>(static_cast<int>(p_.numObjects()) / 2, 30));
    int k = 1;
    std::size_t last_gain = 0;
    while (!deadline_.timeUp()) {
      ++iterations;
      Tour cand = current;
      shake(cand, k);
      improve(cand, 0.3);
      if (vns::better(cand, best)) {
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
        moves_.insertAll(current, 1.0);
        improve(current, 0.5);
        last_gain = iterations;
        k = 1;
      }
      if (vns::better(cand, current)) {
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
  void report(const Tour& best) const {
    if (!o_.on_progress) return;
    o_.on_progress(
        {"heuristic", std::chrono::duration<double>(Clock::now() - started_).count(), best.reward, std::nullopt});
  }

  Tour make(std::vector<int> nodes) const { return vns::makeTour(p_, std::move(nodes)); }

  // Lexicographic local search: shorten the tour, then add objects, then swap objects.
  void improve(Tour& t, double noise = 0.0) {
    for (int round = 0; round < 50 && !deadline_.timeUp(); ++round) {
      vns::shorten(index_, t, deadline_);
      const bool added = moves_.insertAll(t, round == 0 ? noise : 0.0);
      const bool swapped = moves_.swapIn(t);
      if (!added && !swapped) break;
    }
  }

  // The costlier 2-for-1 swap, only on new best tours (on every local search it cost 3-4x the
  // iterations on 1000-node files), each success followed by the ordinary local search.
  void deepen(Tour& t) {
    while (!deadline_.timeUp() && moves_.swapTwoForOne(t)) improve(t);  // each step strictly better: terminates
  }

  // Shaking of size k: remove a random segment of k objects, or k random objects, or force k
  // random unvisited objects in (cheapest slot) and repair the budget by dropping the objects
  // that save the most time per reward lost.
  void shake(Tour& t, int k) {
    const int kind = std::uniform_int_distribution<int>(0, 2)(rng_);
    if (kind == 2) {
      moves_.forceIn(t, k);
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
    vns::fitBudget(p_, o_.budget, t);  // with non-metric times the shorter tour may take longer
  }

  const SearchProblem& p_;
  const SolveOptions& o_;
  std::mt19937 rng_;
  const Clock::time_point started_ = Clock::now();
  vns::ThrottledDeadline deadline_;
  vns::TourIndex index_;
  vns::ObjectMoves moves_;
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
    res.message =
        ok ? "heuristic: not proven fastest" : "heuristic: found no plan reaching min_reward within the budget";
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
