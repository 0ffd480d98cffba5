#include "object_search_planner/core/solvers/team_heuristic.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <random>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/detail/vns.h"
#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/insertion.h"

namespace osp {

namespace {

using Clock = std::chrono::steady_clock;
using vns::Tour;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Plans within 1% of the best reward are accepted as the next current plan, and perturbations
// remove up to 10 objects (measured on four TOP set 4 files the search missed, 4 s each:
// 3% / 30 as in the one-robot search reached 1 of their optima, 1% / 10 reached 2, 1% / 5 and
// 2% / 10 as many; 1% / 10 was closest on the others).
constexpr double kRecordDeviation = 0.01;
constexpr int kMaxRemovals = 10;
// Runs of up to this many objects are moved to another robot at once.
constexpr std::size_t kMaxRun = 3;
// Up to this many nodes, each robot's tour is also improved by the one-robot object moves
// (insert, swap in, 2-for-1, forced insertion) on its one-robot problem restricted to its own
// objects and the unvisited ones: that problem's n^2 matrix is rebuilt on every call.
constexpr std::size_t kRestrictedSearchNodes = 600;

struct TeamTours {
  std::vector<Tour> tours;
  double reward = 0.0;
  double time = 0.0;  ///< sum of the tours' times
};

bool better(const TeamTours& a, const TeamTours& b) { return lexBetter(a.reward, a.time, b.reward, b.time); }

// A strict gain in summed time, beyond rounding.
bool shorter(double after, double before) { return after < before - toleranceFor(before); }

class TeamSearch {
 public:
  TeamSearch(const TeamProblem& p, const TeamSolveOptions& o) : p_(p), o_(o), deadline_(o.base), rng_(o.base.seed) {
    // One materialised one-robot problem (n^2 matrix) per distinct set of travel times: robots of
    // one profile with one start and home share it.
    const std::size_t m = p.numRobots();
    for (std::size_t k = 0; k < m; ++k) {
      const RobotTravel& rk = p.robot_travel[k];
      int found = -1;
      for (std::size_t j = 0; j < k && found < 0; ++j) {
        const RobotTravel& rj = p.robot_travel[j];
        if (rj.profile == rk.profile && rj.from_start == rk.from_start && rj.to_home == rk.to_home &&
            rj.start_to_home == rk.start_to_home)
          found = view_of_[j];
      }
      if (found < 0) {
        found = static_cast<int>(views_.size());
        views_.push_back(std::make_unique<SearchProblem>(p.robotProblem(static_cast<int>(k))));
        indexes_.push_back(std::make_unique<vns::TourIndex>(*views_.back()));
      }
      view_of_.push_back(found);
      budget_.push_back(p.robots[k].budget);
    }
  }

  TeamTours run(std::size_t& iterations) {
    TeamTours current = empty();
    insertUnvisited(current, 0.0);
    if (o_.initial_team_plan && o_.initial_team_plan->tours.size() == p_.numRobots()) {
      TeamTours given = empty();
      for (std::size_t k = 0; k < p_.numRobots(); ++k)
        given.tours[k] = vns::makeTour(view(k), nodesOfPlan(view(k), o_.initial_team_plan->tours[k]));
      total(given);
      if (withinBudgets(given) && evaluateTeamPlan(p_, plan(given)).valid && better(given, current)) current = given;
    }
    improve(current);
    deepen(current);
    TeamTours best = current;
    report(best);
    const double max_reward = p_.maxReward();
    const int kmax = std::max(1, std::min<int>(static_cast<int>(p_.numObjects()) / 2, kMaxRemovals));
    int k = 1;
    std::size_t last_gain = 0;
    while (!deadline_.timeUp() && !(o_.max_iterations && iterations >= o_.max_iterations)) {
      if (best.reward >= max_reward - toleranceFor(max_reward) && iterations > 200) break;
      ++iterations;
      TeamTours cand = current;
      perturb(cand, k);
      improve(cand, 0.3);
      if (better(cand, best)) {
        deepen(cand);
        best = cand;
        last_gain = iterations;
        report(best);
      }
      if (iterations - last_gain > std::max<std::size_t>(2000, 200 * p_.numObjects())) {
        if (o_.base.stop_on_stagnation) break;
        current = empty();
        insertUnvisited(current, 1.0);
        improve(current, 0.5);
        last_gain = iterations;
        k = 1;
      }
      if (better(cand, current)) {
        current = cand;
        k = 1;
      } else if (cand.reward >= best.reward * (1 - kRecordDeviation)) {
        current = cand;
        k = k % kmax + 1;
      } else {
        k = k % kmax + 1;
        if (k == 1) current = best;
      }
    }
    return best;
  }

  TeamPlan plan(const TeamTours& s) const {
    TeamPlan tp;
    for (std::size_t k = 0; k < s.tours.size(); ++k) tp.tours.push_back(planFromNodes(view(k), s.tours[k].nodes));
    return tp;
  }

  /// The CMDP query on a found plan: drop the objects that save the most time per reward lost
  /// while the reward stays at least min_reward, then shorten the tours.
  void trimTo(TeamTours& s, double min_reward) {
    for (;;) {
      double best_ratio = -1.0;
      std::size_t bk = 0, bi = 0;
      for (std::size_t k = 0; k < s.tours.size(); ++k) {
        const auto& nodes = s.tours[k].nodes;
        for (std::size_t i = 0; i < nodes.size(); ++i) {
          const double r = p_.nodeReward(nodes[i]);
          if (!rewardReaches(s.reward - r, min_reward)) continue;
          const double saved = s.tours[k].time - timeWithout(k, nodes, i);
          const double ratio = saved / (r + 1e-12);
          if (ratio > best_ratio) best_ratio = ratio, bk = k, bi = i;
        }
      }
      if (best_ratio < 0) break;
      std::vector<int> nodes = s.tours[bk].nodes;
      nodes.erase(nodes.begin() + static_cast<std::ptrdiff_t>(bi));
      s.tours[bk] = vns::makeTour(view(bk), std::move(nodes));
      total(s);
    }
    for (std::size_t k = 0; k < s.tours.size(); ++k) vns::shorten(index(k), s.tours[k], deadline_);
    total(s);
  }

 private:
  const SearchProblem& view(std::size_t k) const { return *views_[view_of_[k]]; }
  vns::TourIndex& index(std::size_t k) { return *indexes_[view_of_[k]]; }

  TeamTours empty() const {
    TeamTours s;
    s.tours.assign(p_.numRobots(), Tour{});
    return s;
  }
  static void total(TeamTours& s) {
    s.reward = s.time = 0.0;
    for (const Tour& t : s.tours) s.reward += t.reward, s.time += t.time;
  }
  bool withinBudgets(const TeamTours& s) const {
    for (std::size_t k = 0; k < s.tours.size(); ++k)
      if (!fitsBudget(s.tours[k].time, budget_[k])) return false;
    return true;
  }
  std::vector<int> owners(const TeamTours& s) const {
    std::vector<int> owner(p_.numObjects(), -1);
    for (std::size_t k = 0; k < s.tours.size(); ++k)
      for (int w : s.tours[k].nodes) owner[p_.objectOf(w)] = static_cast<int>(k);
    return owner;
  }
  void report(const TeamTours& best) const {
    if (!o_.base.on_progress) return;
    o_.base.on_progress(
        {"heuristic", std::chrono::duration<double>(Clock::now() - started_).count(), best.reward, std::nullopt});
  }

  // Robot k's time of the node sequence a (0 = its start) -> w -> b (0 = its home).
  double leg(std::size_t k, int a, int w, int b) const {
    return view(k).travel(a, w) + view(k).observeTime(w) + view(k).travel(w, b);
  }
  static int at(const std::vector<int>& nodes, std::ptrdiff_t i) {
    return i < 0 || i >= static_cast<std::ptrdiff_t>(nodes.size()) ? 0 : nodes[i];
  }
  double timeWithout(std::size_t k, const std::vector<int>& nodes, std::size_t i) const {
    if (nodes.size() == 1) return 0.0;
    const int a = at(nodes, static_cast<std::ptrdiff_t>(i) - 1), b = at(nodes, static_cast<std::ptrdiff_t>(i) + 1);
    return tourTimeOf(k, nodes) - leg(k, a, nodes[i], b) + view(k).travel(a, b);
  }
  double tourTimeOf(std::size_t k, const std::vector<int>& nodes) const { return tourTime(view(k), nodes); }
  // Added time of w before nodes[pos] in robot k's tour.
  double added(std::size_t k, const std::vector<int>& nodes, int w, std::size_t pos) const {
    const int a = at(nodes, static_cast<std::ptrdiff_t>(pos) - 1), b = at(nodes, static_cast<std::ptrdiff_t>(pos));
    return leg(k, a, w, b) - (nodes.empty() ? 0.0 : view(k).travel(a, b));
  }

  struct Insertion {
    double score = -1.0, added = kInf, reward = 0.0;
    std::size_t pos = 0;
    int node = -1;
  };
  // The best viewpoint and slot of object `obj` in robot k's tour within `slack` seconds: the
  // most reward, then the least added time.
  Insertion bestInsertion(std::size_t k, const std::vector<int>& nodes, int obj, double slack,
                          double floor = -1.0) const {
    Insertion best;
    const int first = p_.node(obj, 0), count = static_cast<int>(p_.objects[obj].viewpoints.size());
    for (int w = first; w < first + count; ++w) {
      const double r = p_.nodeReward(w);
      if (r < floor - toleranceFor(floor)) continue;
      for (std::size_t pos = 0; pos <= nodes.size(); ++pos) {
        const double d = added(k, nodes, w, pos);
        if (d > slack + toleranceFor(slack)) continue;
        if (lexBetter(r, d, best.reward, best.added) || best.node < 0) best = {0.0, d, r, pos, w};
      }
    }
    return best;
  }

  // Greedy insertion of unvisited objects over all robots, best reward per added second first
  // (perturbed by up to `noise`); each robot's column of the cache is refreshed after it changes.
  bool insertUnvisited(TeamTours& s, double noise) {
    const std::size_t n = p_.numObjects(), m = p_.numRobots();
    std::vector<int> owner = owners(s);
    std::vector<Insertion> cache(n * m);
    std::vector<char> fresh(n * m, 0);
    std::vector<double> jitter(n, 1.0);
    if (noise > 0)
      for (double& j : jitter) j = 1.0 + noise * std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
    bool any = false;
    while (!deadline_.timeUp()) {
      double best_score = -1.0;
      std::size_t bo = 0, bk = 0;
      for (std::size_t obj = 0; obj < n; ++obj) {
        if (owner[obj] >= 0) continue;
        for (std::size_t k = 0; k < m; ++k) {
          Insertion& c = cache[obj * m + k];
          if (!fresh[obj * m + k]) {
            c = bestInsertion(k, s.tours[k].nodes, static_cast<int>(obj), budget_[k] - s.tours[k].time);
            if (c.node >= 0) c.score = c.reward / (std::max(c.added, 0.0) + 1e-9);
            fresh[obj * m + k] = 1;
          }
          if (c.node < 0 || c.reward <= 0.0) continue;
          const double score = c.score * jitter[obj];
          if (score > best_score) best_score = score, bo = obj, bk = k;
        }
      }
      if (best_score < 0) break;
      const Insertion& c = cache[bo * m + bk];
      std::vector<int> nodes = s.tours[bk].nodes;
      nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(c.pos), c.node);
      s.tours[bk] = vns::makeTour(view(bk), std::move(nodes));
      owner[bo] = static_cast<int>(bk);
      for (std::size_t obj = 0; obj < n; ++obj) fresh[obj * m + bk] = 0;
      any = true;
    }
    total(s);
    return any;
  }

  // Replaces a visited object by an unvisited one of more reward in the same tour.
  bool replace(TeamTours& s) {
    std::vector<int> owner = owners(s);
    bool any = false;
    for (std::size_t k = 0; k < s.tours.size() && !deadline_.timeUp(); ++k) {
      for (std::size_t i = 0; i < s.tours[k].nodes.size(); ++i) {
        const std::vector<int>& nodes = s.tours[k].nodes;
        const int x = nodes[i];
        const double rx = p_.nodeReward(x);
        std::vector<int> rest = nodes;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
        const double t_rest = tourTimeOf(k, rest);
        Insertion best;
        int best_obj = -1;
        for (std::size_t u = 0; u < owner.size(); ++u) {
          if (owner[u] >= 0) continue;
          const Insertion c = bestInsertion(k, rest, static_cast<int>(u), budget_[k] - t_rest);
          if (c.node < 0 || !(c.reward > rx + toleranceFor(rx))) continue;
          if (best_obj < 0 || lexBetter(c.reward, c.added, best.reward, best.added))
            best = c, best_obj = static_cast<int>(u);
        }
        if (best_obj < 0) continue;
        rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(best.pos), best.node);
        owner[p_.objectOf(x)] = -1;
        owner[best_obj] = static_cast<int>(k);
        s.tours[k] = vns::makeTour(view(k), std::move(rest));
        any = true;
      }
    }
    total(s);
    return any;
  }

  // Takes a viewpoint of more reward (a higher p_success) for a visited object, in its place,
  // when the tour still fits: greedy insertion by reward per second may have taken a cheap one.
  bool upgradeViewpoints(TeamTours& s) {
    bool any = false;
    for (std::size_t k = 0; k < s.tours.size(); ++k) {
      std::vector<int> nodes = s.tours[k].nodes;
      double time = s.tours[k].time;
      bool changed = false;
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        const int a = at(nodes, static_cast<std::ptrdiff_t>(i) - 1), b = at(nodes, static_cast<std::ptrdiff_t>(i) + 1);
        const int obj = p_.objectOf(nodes[i]), first = p_.node(obj, 0);
        int best = nodes[i];
        double best_time = time;
        for (int w = first; w < first + static_cast<int>(p_.objects[obj].viewpoints.size()); ++w) {
          const double t = time - leg(k, a, nodes[i], b) + leg(k, a, w, b);
          if (fitsBudget(t, budget_[k]) && lexBetter(p_.nodeReward(w), t, p_.nodeReward(best), best_time))
            best = w, best_time = t;
        }
        if (best != nodes[i] && p_.nodeReward(best) > p_.nodeReward(nodes[i]))
          nodes[i] = best, time = best_time, changed = true;
      }
      if (!changed) continue;
      s.tours[k] = vns::makeTour(view(k), std::move(nodes));
      any = true;
    }
    total(s);
    return any;
  }

  // Moves a run of 1..kMaxRun consecutive objects (their viewpoints and order kept) to the
  // cheapest place in another robot's tour when that lowers the summed time.
  bool relocate(TeamTours& s) {
    bool any = false;
    const std::size_t m = s.tours.size();
    for (std::size_t a = 0; a < m && !deadline_.timeUp(); ++a) {
      for (std::size_t i = 0; i < s.tours[a].nodes.size(); ++i) {
        for (std::size_t len = 1; len <= kMaxRun && i + len <= s.tours[a].nodes.size(); ++len) {
          const std::vector<int>& an = s.tours[a].nodes;
          std::vector<int> run(an.begin() + static_cast<std::ptrdiff_t>(i),
                               an.begin() + static_cast<std::ptrdiff_t>(i + len));
          std::vector<int> rest = an;
          rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i),
                     rest.begin() + static_cast<std::ptrdiff_t>(i + len));
          const double ta = tourTimeOf(a, rest);
          // With non-metric times (turns, grid paths) the tour left behind may take longer.
          if (!fitsBudget(ta, budget_[a])) continue;
          bool moved = false;
          for (std::size_t b = 0; b < m && !moved; ++b) {
            if (b == a) continue;
            const std::vector<int>& bn = s.tours[b].nodes;
            double inner = 0.0;
            for (std::size_t q = 0; q < len; ++q)
              inner += view(b).observeTime(run[q]) + (q + 1 < len ? view(b).travel(run[q], run[q + 1]) : 0.0);
            double best_added = kInf;
            std::size_t best_pos = 0;
            for (std::size_t pos = 0; pos <= bn.size(); ++pos) {
              const int x = at(bn, static_cast<std::ptrdiff_t>(pos) - 1), y = at(bn, static_cast<std::ptrdiff_t>(pos));
              const double d = view(b).travel(x, run.front()) + inner + view(b).travel(run.back(), y) -
                               (bn.empty() ? 0.0 : view(b).travel(x, y));
              if (d < best_added) best_added = d, best_pos = pos;
            }
            double gain = 0.0;  // a single object may take another viewpoint in b's tour
            if (len == 1) {
              const Insertion c =
                  bestInsertion(b, bn, p_.objectOf(run[0]), budget_[b] - s.tours[b].time, p_.nodeReward(run[0]));
              if (c.node < 0) continue;
              gain = c.reward - p_.nodeReward(run[0]), run[0] = c.node, best_added = c.added, best_pos = c.pos;
            }
            const double tb = s.tours[b].time + best_added;
            if (!fitsBudget(tb, budget_[b]) ||
                !lexBetter(s.reward + gain, s.time - s.tours[a].time - s.tours[b].time + ta + tb, s.reward, s.time))
              continue;
            std::vector<int> nb = bn;
            nb.insert(nb.begin() + static_cast<std::ptrdiff_t>(best_pos), run.begin(), run.end());
            s.tours[a] = vns::makeTour(view(a), std::move(rest));
            s.tours[b] = vns::makeTour(view(b), std::move(nb));
            total(s);
            moved = any = true;
          }
          if (moved) break;
        }
      }
    }
    total(s);
    return any;
  }

  // Hands robot a's whole tour to robot b (merged into b's by cheapest insertion, then
  // shortened on b's times) when that fits and the summed time drops: one robot may do the
  // work of two faster, and the run and tail moves keep the order they move.
  bool merge(TeamTours& s) {
    bool any = false;
    const std::size_t m = s.tours.size();
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b < m && !deadline_.timeUp() && !s.tours[a].nodes.empty(); ++b) {
        if (a == b) continue;
        std::vector<int> nodes = s.tours[b].nodes;
        for (int w : s.tours[a].nodes) {
          std::size_t best_pos = 0;
          double best_added = kInf;
          for (std::size_t pos = 0; pos <= nodes.size(); ++pos) {
            const double d = added(b, nodes, w, pos);
            if (d < best_added) best_added = d, best_pos = pos;
          }
          nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(best_pos), w);
        }
        Tour t = vns::makeTour(view(b), std::move(nodes));
        // Shortening a merged tour is the costly part; one 50% over the budget is not tried.
        if (t.time > 1.5 * budget_[b] + toleranceFor(budget_[b])) continue;
        vns::shorten(index(b), t, deadline_);
        if (!fitsBudget(t.time, budget_[b])) continue;
        const double reward = s.reward - s.tours[a].reward - s.tours[b].reward + t.reward;
        if (!lexBetter(reward, s.time - s.tours[a].time - s.tours[b].time + t.time, s.reward, s.time)) continue;
        s.tours[b] = std::move(t);
        s.tours[a] = Tour{};
        total(s);
        any = true;
      }
    return any;
  }

  // Exchanges one object of robot a's tour with one of robot b's (each at the other's place)
  // when both fit and the summed time drops.
  bool exchange(TeamTours& s) {
    bool any = false;
    const std::size_t m = s.tours.size();
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = a + 1; b < m && !deadline_.timeUp(); ++b)
        for (std::size_t i = 0; i < s.tours[a].nodes.size(); ++i)
          for (std::size_t j = 0; j < s.tours[b].nodes.size(); ++j) {
            const std::vector<int>&an = s.tours[a].nodes, &bn = s.tours[b].nodes;
            const int pa = at(an, static_cast<std::ptrdiff_t>(i) - 1), na = at(an, static_cast<std::ptrdiff_t>(i) + 1);
            const int pb = at(bn, static_cast<std::ptrdiff_t>(j) - 1), nb = at(bn, static_cast<std::ptrdiff_t>(j) + 1);
            const double ta = s.tours[a].time - leg(a, pa, an[i], na) + leg(a, pa, bn[j], na);
            const double tb = s.tours[b].time - leg(b, pb, bn[j], nb) + leg(b, pb, an[i], nb);
            if (!fitsBudget(ta, budget_[a]) || !fitsBudget(tb, budget_[b]) ||
                !shorter(ta + tb, s.tours[a].time + s.tours[b].time))
              continue;
            std::vector<int> x = an, y = bn;
            std::swap(x[i], y[j]);
            s.tours[a] = vns::makeTour(view(a), std::move(x));
            s.tours[b] = vns::makeTour(view(b), std::move(y));
            any = true;
          }
    total(s);
    return any;
  }

  // 2-opt*: robot a keeps its head a[0..i) and takes b's tail b[j..], and b the other way round;
  // O(1) per pair from prefix times (own robot) and suffix times (both robots).
  bool twoOptStar(TeamTours& s) {
    bool any = false;
    const std::size_t m = s.tours.size();
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = a + 1; b < m && !deadline_.timeUp(); ++b) {
        bool changed = true;
        while (changed && !deadline_.timeUp()) {
          changed = false;
          const std::vector<int>&an = s.tours[a].nodes, &bn = s.tours[b].nodes;
          const std::vector<double> pre_a = prefix(a, an), pre_b = prefix(b, bn);
          const std::vector<double> suf_b_by_a = suffix(a, bn), suf_a_by_b = suffix(b, an);
          const double before = s.tours[a].time + s.tours[b].time;
          for (std::size_t i = 0; i <= an.size() && !changed; ++i)
            for (std::size_t j = 0; j <= bn.size() && !changed; ++j) {
              if (i == an.size() && j == bn.size()) continue;  // no tail moves
              const double ta = joined(a, an, i, bn, j, pre_a, suf_b_by_a);
              const double tb = joined(b, bn, j, an, i, pre_b, suf_a_by_b);
              if (!fitsBudget(ta, budget_[a]) || !fitsBudget(tb, budget_[b]) || !shorter(ta + tb, before)) continue;
              std::vector<int> x(an.begin(), an.begin() + static_cast<std::ptrdiff_t>(i));
              x.insert(x.end(), bn.begin() + static_cast<std::ptrdiff_t>(j), bn.end());
              std::vector<int> y(bn.begin(), bn.begin() + static_cast<std::ptrdiff_t>(j));
              y.insert(y.end(), an.begin() + static_cast<std::ptrdiff_t>(i), an.end());
              s.tours[a] = vns::makeTour(view(a), std::move(x));
              s.tours[b] = vns::makeTour(view(b), std::move(y));
              changed = any = true;
            }
        }
      }
    total(s);
    return any;
  }
  // pre[i]: robot k's time from its start to the departure from nodes[i-1].
  std::vector<double> prefix(std::size_t k, const std::vector<int>& nodes) const {
    std::vector<double> pre(nodes.size() + 1, 0.0);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      pre[i + 1] = pre[i] + view(k).travel(at(nodes, static_cast<std::ptrdiff_t>(i) - 1), nodes[i]) +
                   view(k).observeTime(nodes[i]);
    return pre;
  }
  // suf[j]: robot k's time from the arrival at nodes[j] to its home.
  std::vector<double> suffix(std::size_t k, const std::vector<int>& nodes) const {
    std::vector<double> suf(nodes.size() + 1, 0.0);
    for (std::size_t j = nodes.size(); j-- > 0;)
      suf[j] = suf[j + 1] + view(k).observeTime(nodes[j]) +
               view(k).travel(nodes[j], at(nodes, static_cast<std::ptrdiff_t>(j) + 1));
    return suf;
  }
  // Robot k's time of head[0..i) + tail[j..].
  double joined(std::size_t k, const std::vector<int>& head, std::size_t i, const std::vector<int>& tail, std::size_t j,
                const std::vector<double>& pre, const std::vector<double>& suf) const {
    if (i == 0 && j == tail.size()) return 0.0;
    const int from = i == 0 ? 0 : head[i - 1], to = j == tail.size() ? 0 : tail[j];
    return pre[i] + view(k).travel(from, to) + suf[j];
  }

  // Robot k's one-robot problem restricted to its own objects and the unvisited ones, with the
  // map from its nodes to the full problem's.
  struct Restricted {
    SearchProblem problem;
    std::vector<int> to_full;
  };
  Restricted restricted(std::size_t k, const std::vector<int>& owner) const {
    const SearchProblem& p = view(k);
    Restricted r;
    r.problem.name = p.name;
    r.problem.start = p.start;
    r.problem.budget = budget_[k];
    r.to_full.push_back(0);
    for (std::size_t i = 0; i < p.numObjects(); ++i) {
      if (owner[i] >= 0 && owner[i] != static_cast<int>(k)) continue;
      r.problem.objects.push_back(p.objects[i]);
      for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v)
        r.to_full.push_back(p.node(static_cast<int>(i), static_cast<int>(v)));
    }
    const std::size_t n = r.to_full.size();
    std::vector<double>& m = r.problem.travelMatrix();
    m.resize(n * n);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) m[a * n + b] = p.travel(r.to_full[a], r.to_full[b]);
    r.problem.finalize();
    return r;
  }

  // The one-robot local search (heuristic.cpp's improve and deepen) on robot k's restricted
  // problem; with force > 0 first forces that many unvisited objects in (a perturbation).
  bool oneRobotSearch(TeamTours& s, std::size_t k, int force = 0, bool deep = false) {
    const std::vector<int> owner = owners(s);
    // Nothing to gain when neither the tour nor the unvisited objects changed since the last
    // plain call left them so.
    std::vector<int> state = owner;
    state.insert(state.end(), s.tours[k].nodes.begin(), s.tours[k].nodes.end());
    if (force == 0 && !deep && state == last_state_[k]) return false;
    const Restricted r = restricted(k, owner);
    std::vector<int> to_local(view(k).numNodes(), -1);
    for (std::size_t q = 0; q < r.to_full.size(); ++q) to_local[r.to_full[q]] = static_cast<int>(q);
    std::vector<int> local;
    for (int w : s.tours[k].nodes) local.push_back(to_local[w]);
    vns::TourIndex ix(r.problem, index(k), r.to_full);
    vns::ObjectMoves moves(ix, budget_[k], deadline_, rng_);
    Tour t = vns::makeTour(r.problem, std::move(local));
    const Tour before = t;
    if (force > 0) moves.forceIn(t, force);
    // A tour shorten() returned on the full problem is a local optimum of the route moves here too.
    const bool shortened = force == 0 && s.tours[k].nodes == shortened_[k];
    for (int round = 0; round < 50 && !deadline_.timeUp(); ++round) {
      if (round > 0 || !shortened) vns::shorten(ix, t, deadline_);
      const bool added = moves.insertAll(t);
      const bool swapped = moves.swapIn(t);
      if (!added && !swapped && !(deep && moves.swapTwoForOne(t))) break;
    }
    if (force == 0 && !vns::better(t, before)) {
      if (!deep) last_state_[k] = std::move(state);
      return false;
    }
    std::vector<int> full;
    for (int w : t.nodes) full.push_back(r.to_full[w]);
    s.tours[k] = vns::makeTour(view(k), std::move(full));
    total(s);
    return true;
  }

  // The costlier 2-for-1 swap per tour, only on new best plans (as in heuristic.cpp).
  void deepen(TeamTours& s) {
    if (p_.numNodes() > kRestrictedSearchNodes) return;
    for (bool gained = true; gained && !deadline_.timeUp();) {
      gained = false;
      for (std::size_t k = 0; k < s.tours.size(); ++k) gained |= oneRobotSearch(s, k, 0, true);
      if (gained) improve(s);
    }
  }

  // The local search: each tour's route and object moves, then the inter-tour moves, until none
  // gains.
  void improve(TeamTours& s, double noise = 0.0) {
    const bool restricted_search = p_.numNodes() <= kRestrictedSearchNodes;
    for (int round = 0; round < 50 && !deadline_.timeUp(); ++round) {
      for (std::size_t k = 0; k < s.tours.size(); ++k) {
        if (s.tours[k].nodes == shortened_[k]) continue;  // a local optimum of the route moves already
        vns::shorten(index(k), s.tours[k], deadline_);
        shortened_[k] = s.tours[k].nodes;
      }
      total(s);
      bool changed = insertUnvisited(s, round == 0 ? noise : 0.0);
      changed |= upgradeViewpoints(s);
      if (restricted_search)
        for (std::size_t k = 0; k < s.tours.size(); ++k) changed |= oneRobotSearch(s, k);
      else
        changed |= replace(s);
      changed |= relocate(s);
      changed |= exchange(s);
      changed |= merge(s);
      changed |= twoOptStar(s);
      if (!changed) break;
    }
  }

  // Random removals of total size k: a run from one tour, k random objects over all tours, or a
  // run of about k / m from every tour.
  void perturb(TeamTours& s, int k) {
    const bool restricted_search = p_.numNodes() <= kRestrictedSearchNodes;
    const int kind = std::uniform_int_distribution<int>(0, restricted_search ? 3 : 2)(rng_);
    std::uniform_int_distribution<std::size_t> robot(0, s.tours.size() - 1);
    if (kind == 3) {
      oneRobotSearch(s, robot(rng_), k);
      return;
    }
    auto removeRun = [&](std::size_t r, int len) {
      std::vector<int>& nodes = s.tours[r].nodes;
      if (nodes.empty()) return;
      len = std::min<int>(len, static_cast<int>(nodes.size()));
      const std::size_t start = std::uniform_int_distribution<std::size_t>(0, nodes.size() - len)(rng_);
      nodes.erase(nodes.begin() + static_cast<std::ptrdiff_t>(start),
                  nodes.begin() + static_cast<std::ptrdiff_t>(start + len));
    };
    if (kind == 0) {
      removeRun(robot(rng_), k);
    } else if (kind == 1) {
      for (int q = 0; q < k; ++q) {
        std::vector<int>& nodes = s.tours[robot(rng_)].nodes;
        if (!nodes.empty())
          nodes.erase(nodes.begin() + static_cast<std::ptrdiff_t>(
                                          std::uniform_int_distribution<std::size_t>(0, nodes.size() - 1)(rng_)));
      }
    } else {
      const int each = std::max(1, k / static_cast<int>(s.tours.size()));
      for (std::size_t r = 0; r < s.tours.size(); ++r) removeRun(r, each);
    }
    for (std::size_t r = 0; r < s.tours.size(); ++r) {
      s.tours[r] = vns::makeTour(view(r), std::move(s.tours[r].nodes));
      vns::fitBudget(view(r), budget_[r], s.tours[r]);  // with non-metric times a shorter tour may take longer
    }
    total(s);
  }

  const TeamProblem& p_;
  const TeamSolveOptions& o_;
  vns::ThrottledDeadline deadline_;
  std::mt19937 rng_;
  const Clock::time_point started_ = Clock::now();
  std::vector<std::unique_ptr<SearchProblem>> views_;
  std::vector<std::unique_ptr<vns::TourIndex>> indexes_;
  std::vector<int> view_of_;
  std::vector<double> budget_;
  std::vector<std::vector<int>> last_state_ = std::vector<std::vector<int>>(p_.numRobots());
  std::vector<std::vector<int>> shortened_ =
      std::vector<std::vector<int>>(p_.numRobots());  // last tour shorten() returned, per robot
};

}  // namespace

TeamSolveResult TeamHeuristicSolver::solve(const TeamProblem& problem, const TeamSolveOptions& options) {
  validateTeamProblem(problem);
  if (problem.numRobots() == 1) {
    SolveOptions one = options.base;
    one.budget = problem.robots[0].budget;
    if (options.initial_team_plan && options.initial_team_plan->tours.size() == 1)
      one.initial_plan = options.initial_team_plan->tours[0];
    TeamSolveResult r = teamResultOfOne(HeuristicSolver().solve(problem.robotProblem(0), one));
    finishTeamResult(problem, options, r);
    return r;
  }
  SolveOptions checked = options.base;
  checked.budget = 0.0;
  validateOptions(checked);
  const auto t0 = Clock::now();
  TeamSolveResult res;
  res.solver = name();
  TeamSearch search(problem, options);
  std::size_t iterations = 0;
  TeamTours best = search.run(iterations);
  res.stats["iterations"] = static_cast<double>(iterations);
  res.status = SolveStatus::Feasible;
  if (options.base.min_reward > 0) {
    if (rewardReaches(best.reward, options.base.min_reward)) {
      search.trimTo(best, options.base.min_reward);
      res.message = "heuristic: not proven fastest";
    } else {
      res.status = SolveStatus::Infeasible;
      res.message = "heuristic: found no team plan reaching min_reward within the budgets";
    }
  } else {
    const double all = problem.maxReward();
    res.message = best.reward >= all - toleranceFor(all)
                      ? "heuristic: every object collected; the mission times are not proven minimal"
                      : "heuristic: not proven optimal";
  }
  res.plan = search.plan(best);
  res.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  finishTeamResult(problem, options, res);
  return res;
}

}  // namespace osp
