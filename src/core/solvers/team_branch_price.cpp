#include "object_search_planner/core/solvers/team_branch_price.h"

#include <coin/ClpSimplex.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <queue>
#include <set>
#include <unordered_map>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "core/solvers/cbc_milp.h"
#include "object_search_planner/core/solvers/heuristic.h"

// CLP runs in this process: the master is a 0/1 packing matrix with unit right-hand sides and
// rewards as costs (no big or tiny coefficients besides one penalty per forced object), solved
// by warm-started primal/dual simplex without presolve; the CLP faults seen in this project came
// from CLP's presolve inside CbcMain1 (cbc_milp.cpp) and from CBC, which stays isolated here too.
// A fork per LP (hundreds per second of column generation) would cost more than the LPs.

namespace osp {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPriceEps = 1e-7;  // a column enters when its reduced profit exceeds this

// Robots with the same times (profile, start and home legs) and budget: one pricing problem.
struct RobotClass {
  std::vector<int> robots;
  int rep = 0;
  double budget = 0.0;
  bool metric = false;             // dropping a viewpoint from a tour never makes it longer
  std::vector<double> home_lb;     // per node: lower bound on the time from it to home
  std::vector<double> start_lb;    // per node: lower bound on the arrival time from the start
  std::vector<double> entry_cost;  // per node: cheapest arc into it plus its observation
};

bool sameTimes(const TeamProblem& p, int a, int b) {
  const RobotTravel &x = p.robot_travel[a], &y = p.robot_travel[b];
  return x.profile == y.profile && x.from_start == y.from_start && x.to_home == y.to_home &&
         x.start_to_home == y.start_to_home && p.robots[a].budget == p.robots[b].budget;
}

RobotClass makeClass(const TeamProblem& p, std::vector<int> robots) {
  RobotClass c;
  c.robots = std::move(robots);
  c.rep = c.robots.front();
  c.budget = p.robots[c.rep].budget;
  const int n = static_cast<int>(p.numNodes());
  const int k = c.rep;
  // Reverse Dijkstra from home over every viewpoint (elementarity ignored: a lower bound).
  c.home_lb.assign(n, kInf);
  std::vector<char> done(n, 0);
  for (int v = 1; v < n; ++v) c.home_lb[v] = p.travel(k, v, 0);
  c.home_lb[0] = 0.0;
  done[0] = 1;
  for (int it = 1; it < n; ++it) {
    int best = -1;
    for (int v = 1; v < n; ++v)
      if (!done[v] && (best < 0 || c.home_lb[v] < c.home_lb[best])) best = v;
    if (best < 0) break;
    done[best] = 1;
    const double via = p.observeTime(best) + c.home_lb[best];
    for (int v = 1; v < n; ++v)
      if (!done[v] && v != best) c.home_lb[v] = std::min(c.home_lb[v], p.travel(k, v, best) + via);
  }
  // Forward Dijkstra from the start (arrival times, observations of the nodes passed included).
  c.start_lb.assign(n, kInf);
  std::fill(done.begin(), done.end(), 0);
  for (int v = 1; v < n; ++v) c.start_lb[v] = p.travel(k, 0, v);
  done[0] = 1;
  for (int it = 1; it < n; ++it) {
    int best = -1;
    for (int v = 1; v < n; ++v)
      if (!done[v] && (best < 0 || c.start_lb[v] < c.start_lb[best])) best = v;
    if (best < 0) break;
    done[best] = 1;
    const double via = c.start_lb[best] + p.observeTime(best);
    for (int v = 1; v < n; ++v)
      if (!done[v] && v != best) c.start_lb[v] = std::min(c.start_lb[v], via + p.travel(k, best, v));
  }
  c.entry_cost.assign(n, 0.0);
  for (int w = 1; w < n; ++w) {
    double in = p.travel(k, 0, w);
    for (int u = 1; u < n; ++u)
      if (p.objectOf(u) != p.objectOf(w)) in = std::min(in, p.travel(k, u, w));
    c.entry_cost[w] = in + p.observeTime(w);
  }
  // Triangle inequality through every viewpoint (with its observation), origin the start and
  // destination the home; checked up to 300 nodes (27M triples), assumed broken above.
  c.metric = n <= 300;
  for (int b = 1; b < n && c.metric; ++b)
    for (int a = 0; a < n && c.metric; ++a) {
      if (a == b) continue;
      const double ab = p.travel(k, a, b) + p.observeTime(b);
      for (int d = 0; d < n; ++d) {
        if (d == b || (d == a && a != 0)) continue;
        const double direct = p.travel(k, a, d);
        if (direct > ab + p.travel(k, b, d) + 1e-12 * (1.0 + direct)) {
          c.metric = false;
          break;
        }
      }
    }
  return c;
}

struct Column {
  int cls = 0;
  std::vector<int> nodes;
  std::vector<int> objects;
  double reward = 0.0;
  double time = 0.0;
};

struct PricingResult {
  std::vector<std::vector<int>> tours;  // node sequences of positive reduced profit, best first
  double best = -kInf;                  // the best reduced profit found (the empty tour included)
  double upper = kInf;                  // an upper bound on every tour's reduced profit
  bool complete = false;                // the search ran to the end (upper is then exact up to eps)
  std::size_t labels = 0;
  std::vector<int> repeated;  // exact pass: objects a better non-elementary tour repeats
};

// The label-setting search of one class with the duals as prizes. The heuristic pass keeps
// tours elementary and compares labels by time and profit only. The exact pass is decremental
// state-space relaxation: only the objects of a critical set (grown as tours repeat them) are
// kept elementary, so dominance prunes far more; its optimum bounds every elementary tour, and an
// elementary optimum is the exact one. Around the critical set, ng-route memory: a label forgets
// the objects visited outside the ng-set (the ~10 nearest) of where it goes, so only short
// cycles are forbidden; the relaxation stays a bound.
class Pricer {
 public:
  Pricer(const TeamProblem& p, const RobotClass& c)
      : p_(p), c_(c), words_((p.numObjects() + 63) / 64), critical_(words_, 0), all_(words_, ~std::uint64_t{0}) {
    const int nn = static_cast<int>(p.numNodes()), no = static_cast<int>(p.numObjects());
    for (int v = 1; v < nn; ++v)
      if (c.entry_cost[v] <= 1e-9) zero_cycles_ = true;  // a cycle may take no time: cap the steps
    // ng-sets: each object and its kNgSize nearest objects (fastest viewpoint to viewpoint, both ways).
    std::vector<double> near(static_cast<std::size_t>(no) * no, kInf);
    for (int a = 1; a < nn; ++a)
      for (int b = 1; b < nn; ++b) {
        const int oa = p.objectOf(a), ob = p.objectOf(b);
        if (oa == ob) continue;
        const double t = std::min(p.travel(c.rep, a, b), p.travel(c.rep, b, a));
        double& cell = near[static_cast<std::size_t>(oa) * no + ob];
        cell = std::min(cell, t);
      }
    ng_.assign(static_cast<std::size_t>(no) * words_, 0);
    std::vector<int> order(no);
    for (int o = 0; o < no; ++o) {
      for (int j = 0; j < no; ++j) order[j] = j;
      const int keep = std::min(no - 1, kNgSize);
      std::partial_sort(order.begin(), order.begin() + keep + 1, order.end(), [&](int x, int y) {
        const double dx = x == o ? -1.0 : near[static_cast<std::size_t>(o) * no + x];
        const double dy = y == o ? -1.0 : near[static_cast<std::size_t>(o) * no + y];
        return dx != dy ? dx < dy : x < y;
      });
      for (int j = 0; j <= keep; ++j)
        ng_[static_cast<std::size_t>(o) * words_ + order[j] / 64] |= std::uint64_t{1} << (order[j] % 64);
    }
  }
  static constexpr int kNgSize = 10;

  void addCritical(int object) { critical_[object / 64] |= std::uint64_t{1} << (object % 64); }

  /// node_out: viewpoints this class may not use; arc_out: n x n arcs it may not use (or empty).
  PricingResult price(const std::vector<double>& pi, double mu, const std::vector<char>& node_out,
                      const std::vector<char>& arc_out, bool heuristic, std::size_t max_labels, std::size_t max_tours,
                      const Deadline& deadline) {
    const int n = static_cast<int>(p_.numNodes());
    const int k = c_.rep;
    const double B = c_.budget;
    const double tol = toleranceFor(B);
    prize_.assign(n, 0.0);
    std::vector<int> allowed;
    for (int v = 1; v < n; ++v) {
      const int o = p_.objectOf(v);
      if (node_out[v]) continue;
      prize_[v] = p_.nodeReward(v) - pi[o];
      if (c_.metric && prize_[v] <= 1e-12) continue;  // never raises a tour's reduced profit
      if (c_.start_lb[v] + p_.observeTime(v) + c_.home_lb[v] > B + tol) continue;
      allowed.push_back(v);
    }
    // Knapsack items of the completion bound: per object its best prize, its cheapest entry.
    items_.clear();
    {
      std::map<int, std::pair<double, double>> per_object;
      for (int v : allowed) {
        if (prize_[v] <= 0) continue;
        auto it = per_object.find(p_.objectOf(v));
        if (it == per_object.end())
          per_object[p_.objectOf(v)] = {prize_[v], c_.entry_cost[v]};
        else
          it->second = {std::max(it->second.first, prize_[v]), std::min(it->second.second, c_.entry_cost[v])};
      }
      for (const auto& [o, gc] : per_object) items_.push_back({o, gc.first, gc.second});
      std::sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
        return a.gain * b.cost > b.gain * a.cost;  // by gain per second, free ones first
      });
    }

    mask_ = all_.data();
    relaxed_ = !heuristic;
    cap_steps_ = zero_cycles_ && !heuristic;
    labels_.clear();
    bits_.clear();
    at_node_.assign(n, {});
    PricingResult res;
    res.best = -mu;  // the empty tour
    double threshold = std::max(res.best, kPriceEps);
    std::vector<std::pair<double, int>> found;
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    addLabel(0, 0.0, 0.0, -1, -1, 0);
    open.push({0.0, 0});
    std::size_t popped = 0;
    bool stopped = false;
    while (!open.empty()) {
      if (labels_.size() >= max_labels || ((++popped & 31) == 0 && deadline.expired())) {
        stopped = true;
        break;
      }
      const int li = open.top().second;
      open.pop();
      if (labels_[li].dead) continue;
      const Label L = labels_[li];
      if (L.profit + completion(li, B - L.time) - mu <= threshold) continue;
      const std::size_t row = static_cast<std::size_t>(L.node) * n;
      if (L.node != 0 && fitsBudget(L.time + p_.travel(k, L.node, 0), B) && (arc_out.empty() || !arc_out[row])) {
        const double value = L.profit - mu;
        if (value > kPriceEps) found.push_back({value, li});
        if (value > res.best) {
          res.best = value;
          if (!heuristic) threshold = std::max(threshold, value);
        }
      }
      for (int w : allowed) {
        const int o = p_.objectOf(w);
        if (hasBit(li, o) || (!arc_out.empty() && arc_out[row + w])) continue;
        if (cap_steps_ && L.steps >= static_cast<int>(p_.numObjects())) continue;
        const double t = L.time + p_.travel(k, L.node, w) + p_.observeTime(w);
        if (t + c_.home_lb[w] > B + tol) continue;
        const double profit = L.profit + prize_[w];
        scratch_.resize(words_);
        childBits(li, o, scratch_.data());
        if (profit + completion(scratch_.data(), B - t) - mu <= threshold) continue;
        if (dominated(w, t, profit, L.steps + 1, heuristic)) continue;
        const int ni = addLabel(w, t, profit, li, o, L.steps + 1);
        at_node_[w].push_back(ni);
        // Exact: by time (dominance works best); heuristic: best bound first (reaches good
        // complete tours within its few labels).
        open.push({heuristic ? -(profit + completion(ni, B - t)) : t, ni});
      }
    }
    res.labels = labels_.size();
    res.complete = !stopped;
    res.upper = std::max(res.best, threshold);
    if (stopped) {  // every tour not found yet extends a label still open
      while (!open.empty()) {
        const int li = open.top().second;
        open.pop();
        if (!labels_[li].dead)
          res.upper = std::max(res.upper, labels_[li].profit + completion(li, B - labels_[li].time) - mu);
      }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::set<std::vector<int>> seen;
    bool best_elementary = true;
    for (std::size_t f = 0; f < found.size(); ++f) {
      if (res.tours.size() >= max_tours) break;
      std::vector<int> nodes;
      for (int x = found[f].second; x > 0; x = labels_[x].parent) nodes.push_back(labels_[x].node);
      std::reverse(nodes.begin(), nodes.end());
      std::vector<int> objs;
      for (int v : nodes) objs.push_back(p_.objectOf(v));
      std::sort(objs.begin(), objs.end());
      const auto dup = std::adjacent_find(objs.begin(), objs.end());
      if (dup != objs.end()) {  // a relaxed tour: its repeated objects become critical
        if (f == 0) best_elementary = false;
        for (std::size_t a = 1; a < objs.size(); ++a)
          if (objs[a] == objs[a - 1] && (res.repeated.empty() || res.repeated.back() != objs[a]))
            res.repeated.push_back(objs[a]);
        continue;
      }
      if (seen.insert(objs).second) res.tours.push_back(std::move(nodes));
    }
    if (best_elementary) res.repeated.clear();
    return res;
  }

 private:
  struct Label {
    int node;
    double time;
    double profit;
    int parent;
    int steps;
    bool dead;
  };
  struct Item {
    int object;
    double gain;
    double cost;
  };

  // The memory of parent's extension by object o: everything (elementary), or in the relaxed
  // pass what the parent remembers within o's ng-set plus the critical objects; o itself.
  void childBits(int parent, int o, std::uint64_t* out) const {
    const std::uint64_t* pb = &bits_[static_cast<std::size_t>(parent) * words_];
    for (std::size_t w = 0; w < words_; ++w)
      out[w] = relaxed_ ? pb[w] & (ng_[static_cast<std::size_t>(o) * words_ + w] | critical_[w]) : pb[w];
    out[o / 64] |= std::uint64_t{1} << (o % 64);
  }

  bool hasBit(int li, int o) const {
    return ((bits_[static_cast<std::size_t>(li) * words_ + o / 64] & mask_[o / 64]) >> (o % 64)) & 1U;
  }

  int addLabel(int node, double time, double profit, int parent, int obj, int steps) {
    const int li = static_cast<int>(labels_.size());
    labels_.push_back({node, time, profit, parent, steps, false});
    bits_.resize(bits_.size() + words_, 0);
    if (parent >= 0) childBits(parent, obj, &bits_[static_cast<std::size_t>(li) * words_]);
    return li;
  }

  // Is the new label at w dominated; kills the labels it dominates.
  // Heuristic pricing compares time and profit only (fewer labels, not exact).
  // The new label's memory is in scratch_.
  bool dominated(int w, double t, double profit, int steps, bool heuristic) {
    std::vector<int>& here = at_node_[w];
    const std::uint64_t* nb = scratch_.data();
    auto subsetOfNew = [&](int e) {  // memory(e) within the new label's
      const std::uint64_t* eb = &bits_[static_cast<std::size_t>(e) * words_];
      for (std::size_t x = 0; x < words_; ++x)
        if (eb[x] & ~nb[x]) return false;
      return true;
    };
    auto newSubsetOf = [&](int e) {
      const std::uint64_t* eb = &bits_[static_cast<std::size_t>(e) * words_];
      for (std::size_t x = 0; x < words_; ++x)
        if (nb[x] & ~eb[x]) return false;
      return true;
    };
    std::size_t keep = 0;
    bool is_dominated = false;
    for (std::size_t i = 0; i < here.size(); ++i) {
      const int e = here[i];
      const Label& E = labels_[e];
      if (E.dead) continue;
      if (!is_dominated && E.time <= t + 1e-12 && E.profit >= profit - 1e-12 && (!cap_steps_ || E.steps <= steps) &&
          (heuristic || subsetOfNew(e))) {
        is_dominated = true;
      } else if (!is_dominated && t <= E.time + 1e-12 && profit >= E.profit - 1e-12 &&
                 (!cap_steps_ || steps <= E.steps) && (heuristic || newSubsetOf(e))) {
        labels_[e].dead = true;
        continue;
      }
      here[keep++] = e;
    }
    here.resize(keep);
    return is_dominated;
  }

  // Fractional knapsack over the objects the label has not visited: no tour from it collects
  // more prize within `room` seconds (each visit costs at least its cheapest entry).
  double completion(int li, double room) const {
    return completion(&bits_[static_cast<std::size_t>(li) * words_], room);
  }
  double completion(const std::uint64_t* memory, double room) const {
    double gain = 0.0;
    for (const Item& it : items_) {
      if ((memory[it.object / 64] >> (it.object % 64)) & 1U) continue;
      if (it.cost <= room) {
        gain += it.gain;
        room -= it.cost;
      } else {
        if (room > 0) gain += it.gain * room / it.cost;
        break;
      }
    }
    return gain;
  }

  const TeamProblem& p_;
  const RobotClass& c_;
  const std::size_t words_;
  std::vector<std::uint64_t> critical_;  // objects kept elementary by the exact pass
  std::vector<std::uint64_t> all_;
  const std::uint64_t* mask_ = nullptr;
  bool zero_cycles_ = false;
  bool relaxed_ = false;
  std::vector<std::uint64_t> ng_;  // per object, its ng-set
  std::vector<std::uint64_t> scratch_;
  bool cap_steps_ = false;
  std::vector<double> prize_;
  std::vector<Item> items_;
  std::vector<Label> labels_;
  std::vector<std::uint64_t> bits_;
  std::vector<std::vector<int>> at_node_;
};

// One branch-and-bound node: objects forced into some tour (1) or out of every tour (0).
// Branching decisions: an object out of every tour or in one; an arc u -> v of one class out,
// or in (then no other class visits u's or v's object, no tour uses another viewpoint of them,
// and the class's tours through u leave to v and those through v come from u; 0 = start/home).
struct Fix {
  enum class Kind { ObjectOut, ObjectIn, ArcOut, ArcIn } kind;
  int object = -1;
  int cls = -1;
  int u = 0, v = 0;
};

struct BbNode {
  std::vector<Fix> fixes;
  double bound = kInf;
};

// What a node's fixes allow: object rows, per class the viewpoints and arcs it may not use.
struct NodeRules {
  std::vector<double> row_lo, row_up;
  std::vector<std::vector<char>> node_out;  // per class, per node
  std::vector<std::vector<char>> arc_out;   // per class, n x n, empty when no arc is out
  std::vector<char> object_fixed;           // objects with an ObjectOut/ObjectIn decision
};

class BranchPrice {
 public:
  BranchPrice(const TeamProblem& p, const TeamSolveOptions& o, const BranchPriceLimits& limits)
      : p_(p), o_(o), limits_(limits), n_(static_cast<int>(p.numObjects())) {
    // The search stops at 85% of the limit: the rest is for CBC over every column generated.
    final_ = Deadline::of(o.base);
    deadline_ = final_.fromStart(0.85 * o.base.time_limit_s);
    std::vector<char> assigned(p.numRobots(), 0);
    for (std::size_t a = 0; a < p.numRobots(); ++a) {
      if (assigned[a]) continue;
      std::vector<int> members;
      for (std::size_t b = a; b < p.numRobots(); ++b)
        if (!assigned[b] && sameTimes(p, static_cast<int>(a), static_cast<int>(b))) {
          assigned[b] = 1;
          members.push_back(static_cast<int>(b));
        }
      classes_.push_back(makeClass(p, members));
    }
    class_of_.assign(p.numRobots(), 0);
    for (std::size_t c = 0; c < classes_.size(); ++c)
      for (int k : classes_[c].robots) class_of_[k] = static_cast<int>(c);
    for (const RobotClass& c : classes_) pricers_.emplace_back(p, c);
    integral_rewards_ = true;
    for (int v = 1; v < static_cast<int>(p.numNodes()); ++v)
      if (std::abs(p.nodeReward(v) - std::round(p.nodeReward(v))) > 1e-9) integral_rewards_ = false;
    penalty_ = 2.0 * p.maxReward() + 1.0;
    // Rows: objects, then classes; one penalty column per object (used only when it is forced).
    lp_.setLogLevel(0);
    lp_.resize(n_ + static_cast<int>(classes_.size()), 0);
    for (int i = 0; i < n_; ++i) lp_.setRowBounds(i, 0.0, 1.0);
    for (std::size_t c = 0; c < classes_.size(); ++c)
      lp_.setRowBounds(n_ + static_cast<int>(c), 0.0, static_cast<double>(classes_[c].robots.size()));
    for (int i = 0; i < n_; ++i) {
      const double one = 1.0;
      lp_.addColumn(1, &i, &one, 0.0, 0.0, penalty_);
    }
  }

  TeamSolveResult run() {
    TeamSolveResult res;
    res.solver = "branch-price";
    seedIncumbent();
    double global_bound = p_.maxReward();
    std::vector<BbNode> open = {BbNode{{}, global_bound}};
    std::vector<double> unresolved;  // bounds of nodes left unsolved (a cap, an integral LP that is not)
    bool root = true;
    std::string why;
    while (!open.empty()) {
      // Best bound first.
      auto it = std::max_element(open.begin(), open.end(),
                                 [](const BbNode& a, const BbNode& b) { return a.bound < b.bound; });
      BbNode node = *it;
      open.erase(it);
      if (prunable(node.bound)) continue;
      if (nodes_ >= limits_.max_nodes || deadline_.expired()) {
        open.push_back(node);
        why = nodes_ >= limits_.max_nodes ? "the node limit" : (cancelledOrTime());
        break;
      }
      ++nodes_;
      const NodeOutcome out = solveNode(node);
      node.bound = std::min(node.bound, out.bound);
      if (root) {
        root_bound_ = node.bound;
        root = false;
        if (!prunable(node.bound)) restrictedMasterIp();
      }
      if (prunable(node.bound)) continue;
      if (out.stopped) {
        unresolved.push_back(node.bound);
        why = out.why;
        break;
      }
      if (out.integral) continue;
      // Branch on the object whose coverage is closest to 1/2; when every coverage is integral,
      // on the arc of one class whose flow is (the tours are then integral once all arcs are).
      const NodeRules rules = rulesOf(node);
      int pick = -1;
      double closest = 1.0;
      for (int i = 0; i < n_; ++i) {
        if (rules.object_fixed[i]) continue;
        const double f = out.coverage[i];
        if (f > 1e-6 && f < 1 - 1e-6 && std::abs(f - 0.5) < closest) {
          closest = std::abs(f - 0.5);
          pick = i;
        }
      }
      std::vector<Fix> sides;
      if (pick >= 0) {
        sides.push_back(Fix{Fix::Kind::ObjectIn, pick});
        sides.push_back(Fix{Fix::Kind::ObjectOut, pick});
      } else {
        const Fix arc = fractionalArc();
        if (arc.cls < 0) {  // cannot happen (see above); keep the node's bound rather than loop
          unresolved.push_back(node.bound);
          continue;
        }
        Fix in = arc, outf = arc;
        in.kind = Fix::Kind::ArcIn;
        outf.kind = Fix::Kind::ArcOut;
        sides.push_back(in);
        sides.push_back(outf);
      }
      for (const Fix& f : sides) {
        BbNode child = node;
        child.fixes.push_back(f);
        open.push_back(child);
      }
    }
    if (!why.empty() || !unresolved.empty()) restrictedMasterIp(nullptr, true);
    if (why.empty() && !unresolved.empty()) why = "an unresolved node";
    global_bound = incumbent_value_;
    for (const BbNode& b : open) global_bound = std::max(global_bound, std::min(b.bound, root_bound_));
    for (double b : unresolved) global_bound = std::max(global_bound, b);
    if (open.empty() && unresolved.empty()) global_bound = incumbent_value_;
    double reported = integral_rewards_ ? std::floor(global_bound + 1e-6) : global_bound;
    reported = std::max(reported, incumbent_value_);
    const bool proven = reported <= incumbent_value_ + toleranceFor(incumbent_value_);
    res.status = proven ? SolveStatus::Optimal : SolveStatus::Feasible;
    res.bound = proven ? incumbent_value_ : reported;
    if (!proven) res.message = "branch-price: stopped by " + why + "; bound " + std::to_string(reported);
    if (!seed_failure_.empty())
      res.message += (res.message.empty() ? "" : "; ") + std::string("seed heuristic: ") + seed_failure_;
    res.plan = incumbentPlan();
    res.stats["nodes"] = static_cast<double>(nodes_);
    res.stats["columns"] = static_cast<double>(columns_.size());
    res.stats["lp_solves"] = static_cast<double>(lp_solves_);
    res.stats["pricing_labels"] = static_cast<double>(labels_);
    res.stats["exact_pricings"] = static_cast<double>(exact_pricings_);
    res.stats["root_bound"] = root_bound_;
    res.stats["classes"] = static_cast<double>(classes_.size());
    res.stats["cbc_restricted_master_runs"] = static_cast<double>(cbc_runs_);
    return res;
  }

 private:
  struct NodeOutcome {
    double bound = kInf;
    std::vector<double> coverage;
    bool integral = false;
    bool stopped = false;  // a limit stopped column generation: bound valid, LP not optimal
    std::string why;
  };

  std::string cancelledOrTime() const { return cancelled(o_.base) ? "cancel" : "the time limit"; }

  bool prunable(double bound) const {
    if (integral_rewards_) return std::floor(bound + 1e-6) <= incumbent_value_ + 1e-9;
    return bound <= incumbent_value_ + toleranceFor(incumbent_value_);
  }

  // Adds a tour of class c as a column (once); returns its index.
  int addColumn(int c, const std::vector<int>& nodes) {
    Column col;
    col.cls = c;
    col.nodes = nodes;
    const int k = classes_[c].rep;
    int here = 0;
    double t = 0.0;
    for (int v : nodes) {
      t += p_.travel(k, here, v);
      t += p_.observeTime(v);
      col.reward += p_.nodeReward(v);
      col.objects.push_back(p_.objectOf(v));
      here = v;
    }
    col.time = nodes.empty() ? 0.0 : t + p_.travel(k, here, 0);
    std::sort(col.objects.begin(), col.objects.end());
    auto key = std::make_pair(c, nodes);
    auto found = column_index_.find(key);
    if (found != column_index_.end()) return found->second;
    std::vector<int> rows = col.objects;
    rows.push_back(n_ + c);
    std::vector<double> ones(rows.size(), 1.0);
    lp_.addColumn(static_cast<int>(rows.size()), rows.data(), ones.data(), 0.0, COIN_DBL_MAX, -col.reward);
    const int idx = static_cast<int>(columns_.size());
    columns_.push_back(std::move(col));
    column_index_[key] = idx;
    return idx;
  }

  // Sequential one-robot heuristic tours on the objects still free: the first incumbent.
  void seedIncumbent() {
    std::vector<char> used(n_, 0);
    std::map<std::string, int> index_of;
    for (int i = 0; i < n_; ++i) index_of[p_.objects[i].id] = i;
    std::vector<int> chosen;
    double value = 0.0;
    const double share = std::min(2.0, 0.05 * o_.base.time_limit_s) / std::max<std::size_t>(1, p_.numRobots());
    for (std::size_t c = 0; c < classes_.size(); ++c)
      for (std::size_t r = 0; r < classes_[c].robots.size(); ++r) {
        if (deadline_.expired()) break;
        const SearchProblem one = p_.robotProblem(classes_[c].robots[r]);
        SearchProblem rest = withoutViewpoints(one, [&](int obj, const Viewpoint&) { return used[obj] != 0; });
        if (rest.numObjects() == 0) continue;
        SolveOptions ho = o_.base;
        ho.budget = classes_[c].budget;
        ho.min_reward = 0.0;
        ho.time_limit_s = std::max(0.01, std::min(share, deadline_.secondsLeft()));
        ho.stop_on_stagnation = true;
        ho.initial_plan.reset();
        ho.on_progress = nullptr;
        ho.verbose = false;
        SolveResult hr;
        try {
          hr = HeuristicSolver().solve(rest, ho);
        } catch (const SolverError& e) {  // a seed only: column generation finds the tours anyway
          seed_failure_ = e.what();
          continue;
        }
        std::vector<int> nodes;
        for (const PlanStep& s : hr.plan.steps) {
          const int obj = index_of.at(rest.objects[s.object].id);
          nodes.push_back(p_.node(obj, s.viewpoint));  // whole objects dropped: viewpoint indices kept
          used[obj] = 1;
        }
        const int col = addColumn(static_cast<int>(c), nodes);
        if (!fitsBudget(columns_[col].time, classes_[c].budget)) continue;  // cannot happen; stay safe
        chosen.push_back(col);
        value += columns_[col].reward;
      }
    takeIncumbent(chosen, value);
    // A known plan (the team heuristic's, a previous solve's): its tours as columns and incumbent.
    if (o_.initial_team_plan && o_.initial_team_plan->tours.size() == p_.numRobots()) {
      const TeamPlanEvaluation ev = evaluateTeamPlan(p_, *o_.initial_team_plan);
      bool fits = ev.valid;
      for (std::size_t k = 0; fits && k < ev.within_budget.size(); ++k) fits = ev.within_budget[k];
      if (!fits)
        throw InputError("initial_team_plan: " +
                         (ev.valid ? std::string("a tour exceeds its robot's budget") : ev.error));
      std::vector<int> cols;
      double v = 0.0;
      for (std::size_t k = 0; k < p_.numRobots(); ++k) {
        std::vector<int> nodes;
        for (const PlanStep& st : o_.initial_team_plan->tours[k].steps)
          nodes.push_back(p_.node(st.object, st.viewpoint));
        const int col = addColumn(class_of_[k], nodes);
        cols.push_back(col);
        v += columns_[col].reward;
      }
      takeIncumbent(cols, v);
    }
  }

  void takeIncumbent(const std::vector<int>& cols, double value) {
    double time = 0.0;
    for (int c : cols) time += columns_[c].time;
    if (lexBetter(value, time, incumbent_value_, incumbent_time_)) {
      incumbent_ = cols;
      incumbent_value_ = value;
      incumbent_time_ = time;
      if (o_.base.on_progress) {
        SolveProgress pr;
        pr.solver = "branch-price";
        pr.reward = value;
        o_.base.on_progress(pr);
      }
    }
  }

  TeamPlan incumbentPlan() const {
    TeamPlan plan;
    plan.tours.assign(p_.numRobots(), Plan{});
    std::vector<std::size_t> next(classes_.size(), 0);
    for (int ci : incumbent_) {
      const Column& col = columns_[ci];
      const int robot = classes_[col.cls].robots[next[col.cls]++];
      for (int v : col.nodes) plan.tours[robot].steps.push_back({p_.objectOf(v), p_.viewpointIndexOf(v)});
    }
    return plan;
  }

  NodeRules rulesOf(const BbNode& node) const {
    const int nn = static_cast<int>(p_.numNodes());
    const std::size_t C = classes_.size();
    NodeRules r;
    r.row_lo.assign(n_, 0.0);
    r.row_up.assign(n_, 1.0);
    r.node_out.assign(C, std::vector<char>(nn, 0));
    r.arc_out.assign(C, {});
    r.object_fixed.assign(n_, 0);
    auto objectOut = [&](std::size_t c, int obj, int keep) {
      for (std::size_t j = 0; j < p_.objects[obj].viewpoints.size(); ++j) {
        const int w = p_.node(obj, static_cast<int>(j));
        if (w != keep) r.node_out[c][w] = 1;
      }
    };
    auto arcOut = [&](std::size_t c, int u, int v) {
      if (r.arc_out[c].empty()) r.arc_out[c].assign(static_cast<std::size_t>(nn) * nn, 0);
      r.arc_out[c][static_cast<std::size_t>(u) * nn + v] = 1;
    };
    for (const Fix& f : node.fixes) {
      switch (f.kind) {
        case Fix::Kind::ObjectOut:
          r.row_up[f.object] = 0.0;
          r.object_fixed[f.object] = 1;
          for (std::size_t c = 0; c < C; ++c) objectOut(c, f.object, -1);
          break;
        case Fix::Kind::ObjectIn:
          r.row_lo[f.object] = 1.0;
          r.object_fixed[f.object] = 1;
          break;
        case Fix::Kind::ArcOut: arcOut(f.cls, f.u, f.v); break;
        case Fix::Kind::ArcIn:
          for (int end : {f.u, f.v}) {
            if (end == 0) continue;
            for (std::size_t c = 0; c < C; ++c) objectOut(c, p_.objectOf(end), static_cast<int>(c) == f.cls ? end : -1);
          }
          for (int w = 0; w < nn; ++w) {
            if (f.u != 0 && w != f.v) arcOut(f.cls, f.u, w);
            if (f.v != 0 && w != f.u) arcOut(f.cls, w, f.v);
          }
          break;
      }
    }
    return r;
  }

  bool allowed(const Column& col, const NodeRules& r) const {
    const int nn = static_cast<int>(p_.numNodes());
    for (int v : col.nodes)
      if (r.node_out[col.cls][v]) return false;
    const std::vector<char>& arcs = r.arc_out[col.cls];
    if (arcs.empty() || col.nodes.empty()) return true;
    int here = 0;
    for (int v : col.nodes) {
      if (arcs[static_cast<std::size_t>(here) * nn + v]) return false;
      here = v;
    }
    return !arcs[static_cast<std::size_t>(here) * nn];
  }

  void applyRules(const NodeRules& r) {
    for (int i = 0; i < n_; ++i) {
      lp_.setRowBounds(i, r.row_lo[i], r.row_up[i]);
      lp_.setColumnUpper(i, r.row_lo[i] > 0 ? 1.0 : 0.0);  // the penalty column of a forced object
    }
    for (std::size_t j = 0; j < columns_.size(); ++j)
      lp_.setColumnUpper(n_ + static_cast<int>(j), allowed(columns_[j], r) ? COIN_DBL_MAX : 0.0);
  }

  // The arc of one class whose flow in the LP solution is closest to 1/2 (cls -1: none).
  Fix fractionalArc() const {
    const double* x = lp_.primalColumnSolution();
    std::map<std::tuple<int, int, int>, double> flow;
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      const double v = x[n_ + j];
      if (v <= 1e-9 || columns_[j].nodes.empty()) continue;
      int here = 0;
      for (int w : columns_[j].nodes) {
        flow[{columns_[j].cls, here, w}] += v;
        here = w;
      }
      flow[{columns_[j].cls, here, 0}] += v;
    }
    Fix best{Fix::Kind::ArcOut};
    double closest = 1.0;
    for (const auto& [arc, f] : flow) {
      const double frac = f - std::floor(f);
      if (frac > 1e-6 && frac < 1 - 1e-6 && std::abs(frac - 0.5) < closest) {
        closest = std::abs(frac - 0.5);
        best.cls = std::get<0>(arc);
        best.u = std::get<1>(arc);
        best.v = std::get<2>(arc);
      }
    }
    return best;
  }

  NodeOutcome solveNode(const BbNode& node) {
    NodeOutcome out;
    const NodeRules rules = rulesOf(node);
    applyRules(rules);
    bool first = true;
    for (;;) {
      if (deadline_.expired()) {
        out.stopped = true;
        out.why = cancelledOrTime();
        break;
      }
      if (first)
        lp_.dual();
      else
        lp_.primal();
      first = false;
      ++lp_solves_;
      if (!lp_.isProvenOptimal()) {  // the penalty columns keep it feasible: numerical trouble
        lp_.primal();
        if (!lp_.isProvenOptimal()) {
          out.stopped = true;
          out.why = "an LP CLP did not solve";
          break;
        }
      }
      const double* y = lp_.dualRowSolution();
      std::vector<double> pi(n_);
      for (int i = 0; i < n_; ++i) pi[i] = rules.row_lo[i] > 0 ? -y[i] : std::max(0.0, -y[i]);
      std::vector<double> mu(classes_.size());
      for (std::size_t c = 0; c < classes_.size(); ++c) mu[c] = std::max(0.0, -y[n_ + c]);
      checkIntegral(out);
      // Heuristic pricing first (local search from the LP's tours, then capped labels); exact
      // (and the bound) when they find nothing.
      int added = 0;
      for (std::size_t c = 0; c < classes_.size(); ++c)
        for (const auto& t : greedyTours(static_cast<int>(c), pi, mu[c], rules)) {
          addColumn(static_cast<int>(c), t);
          ++added;
        }
      if (added > 0) continue;
      for (std::size_t c = 0; c < classes_.size(); ++c) {
        const PricingResult pr =
            pricers_[c].price(pi, mu[c], rules.node_out[c], rules.arc_out[c], true, 20000, 30, deadline_);
        labels_ += pr.labels;
        for (const auto& t : pr.tours) {
          addColumn(static_cast<int>(c), t);
          ++added;
        }
      }
      if (added > 0) continue;
      double farley = 0.0;
      for (int i = 0; i < n_; ++i)
        if (rules.row_up[i] > 0) farley += pi[i];
      bool capped = false;
      for (std::size_t c = 0; c < classes_.size(); ++c) {
        double upper = kInf;
        for (;;) {  // decremental state-space relaxation
          const PricingResult pr = pricers_[c].price(pi, mu[c], rules.node_out[c], rules.arc_out[c], false,
                                                     limits_.max_labels_per_pricing, 30, deadline_);
          ++exact_pricings_;
          labels_ += pr.labels;
          upper = std::min(upper, pr.upper);
          for (const auto& t : pr.tours) {
            addColumn(static_cast<int>(c), t);
            ++added;
          }
          if (!pr.complete) capped = true;
          if (!pr.tours.empty() || !pr.complete || pr.repeated.empty()) break;
          for (int o : pr.repeated) pricers_[c].addCritical(o);
        }
        farley += static_cast<double>(classes_[c].robots.size()) * (mu[c] + std::max(0.0, upper));
      }
      // Lagrangian: valid for any multipliers (free on forced rows), whatever the penalties do.
      out.bound = std::min(out.bound, farley);
      if (added == 0) {
        if (capped) {
          out.stopped = true;
          out.why = deadline_.expired() ? cancelledOrTime() : "the pricing label limit";
        }
        break;
      }
      if (prunable(out.bound)) break;
    }
    out.coverage.assign(n_, 0.0);
    const double* x = lp_.primalColumnSolution();
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      const double v = x[n_ + j];
      if (v <= 1e-9) continue;
      for (int o : columns_[j].objects) out.coverage[o] += v;
    }
    checkIntegral(out);
    return out;
  }

  double tourTime(int k, const std::vector<int>& nodes) const {
    if (nodes.empty()) return 0.0;
    int here = 0;
    double t = 0.0;
    for (int v : nodes) {
      t += p_.travel(k, here, v);
      t += p_.observeTime(v);
      here = v;
    }
    return t + p_.travel(k, here, 0);
  }

  // Local search on reduced profit from every tour of class c the LP uses (and from the empty
  // tour): drop viewpoints of negative prize, insert / swap in the best prize per added second.
  std::vector<std::vector<int>> greedyTours(int c, const std::vector<double>& pi, double mu,
                                            const NodeRules& rules) const {
    const RobotClass& cls = classes_[c];
    const int k = cls.rep, nn = static_cast<int>(p_.numNodes());
    std::vector<double> prize(nn, 0.0);
    std::vector<int> candidates;
    for (int v = 1; v < nn; ++v) {
      prize[v] = p_.nodeReward(v) - pi[p_.objectOf(v)];
      if (!rules.node_out[c][v] && prize[v] > 1e-9 &&
          cls.start_lb[v] + p_.observeTime(v) + cls.home_lb[v] <= cls.budget)
        candidates.push_back(v);
    }
    std::vector<std::vector<int>> starts = {{}};
    const double* x = lp_.primalColumnSolution();
    for (std::size_t j = 0; j < columns_.size(); ++j)
      if (columns_[j].cls == c && x[n_ + j] > 1e-9) starts.push_back(columns_[j].nodes);
    std::vector<std::vector<int>> out;
    std::set<std::vector<int>> seen;
    std::vector<char> in_tour(n_, 0);
    for (std::vector<int> tour : starts) {
      tour.erase(std::remove_if(tour.begin(), tour.end(), [&](int v) { return rules.node_out[c][v] != 0; }),
                 tour.end());
      double time = tourTime(k, tour);
      if (!fitsBudget(time, cls.budget)) continue;
      for (int step = 0; step < 4 * nn; ++step) {
        bool changed = false;
        for (std::size_t i = 0; i < tour.size() && !changed; ++i) {  // drop a negative prize
          if (prize[tour[i]] >= 0) continue;
          std::vector<int> shorter = tour;
          shorter.erase(shorter.begin() + static_cast<long>(i));
          const double t = tourTime(k, shorter);
          if (fitsBudget(t, cls.budget)) {
            tour = std::move(shorter);
            time = t;
            changed = true;
          }
        }
        if (changed) continue;
        std::fill(in_tour.begin(), in_tour.end(), 0);
        for (int v : tour) in_tour[p_.objectOf(v)] = 1;
        // Best insertion by prize per added second, else the best swap by prize gained.
        double best_ratio = 0.0, best_gain = 1e-9;
        int bw = -1, bpos = -1;
        bool swap = false;
        for (int w : candidates) {
          if (in_tour[p_.objectOf(w)]) continue;
          for (std::size_t pos = 0; pos <= tour.size(); ++pos) {
            const int a = pos == 0 ? 0 : tour[pos - 1], b = pos == tour.size() ? 0 : tour[pos];
            const double base = tour.empty() ? 0.0 : p_.travel(k, a, b);
            const double added = p_.travel(k, a, w) + p_.observeTime(w) + p_.travel(k, w, b) - base;
            if (!fitsBudget(time + added, cls.budget)) continue;
            const double ratio = prize[w] / std::max(added, 1e-9);
            if (ratio > best_ratio) {
              best_ratio = ratio;
              bw = w;
              bpos = static_cast<int>(pos);
            }
          }
        }
        if (bw < 0)
          for (int w : candidates) {
            if (in_tour[p_.objectOf(w)]) continue;
            for (std::size_t pos = 0; pos < tour.size(); ++pos) {
              const double gain = prize[w] - prize[tour[pos]];
              if (gain <= best_gain) continue;
              const int a = pos == 0 ? 0 : tour[pos - 1], b = pos + 1 == tour.size() ? 0 : tour[pos + 1];
              const double delta =
                  p_.travel(k, a, w) + p_.observeTime(w) + p_.travel(k, w, b) -
                  (p_.travel(k, a, tour[pos]) + p_.observeTime(tour[pos]) + p_.travel(k, tour[pos], b));
              if (!fitsBudget(time + delta, cls.budget)) continue;
              best_gain = gain;
              bw = w;
              bpos = static_cast<int>(pos);
              swap = true;
            }
          }
        if (bw < 0) break;
        if (swap)
          tour[bpos] = bw;
        else
          tour.insert(tour.begin() + bpos, bw);
        time = tourTime(k, tour);
        if (!fitsBudget(time, cls.budget)) break;  // rounding of the incremental times: give up this start
      }
      if (!fitsBudget(time, cls.budget)) continue;
      double rc = -mu;
      for (int v : tour) rc += prize[v];
      Column probe;
      probe.cls = c;
      probe.nodes = tour;
      if (rc > kPriceEps && allowed(probe, rules) && seen.insert(tour).second) out.push_back(tour);
    }
    return out;
  }

  // An integral LP solution is a plan: take it as incumbent.
  void checkIntegral(NodeOutcome& out) {
    const double* x = lp_.primalColumnSolution();
    std::vector<int> cols;
    double value = 0.0;
    for (int i = 0; i < n_; ++i)
      if (x[i] > 1e-6) {
        out.integral = false;
        return;
      }
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      const double v = x[n_ + j];
      if (v > 1e-6 && v < 1 - 1e-6) {
        out.integral = false;
        return;
      }
      if (v >= 1 - 1e-6) {
        cols.push_back(static_cast<int>(j));
        value += columns_[j].reward;
      }
    }
    out.integral = true;
    takeIncumbent(cols, value);
  }

  // CBC over the generated columns (the restricted master as an integer program), in a child
  // process; with `node`, only its columns (its forbidden objects out, its forced ones in).
  void restrictedMasterIp(const BbNode* node = nullptr, bool final_run = false) {
    // CBC's child is killed kCbcGrace after its own limit: keep that inside the call's limit.
    constexpr double kCbcGrace = 1.0;
    const double final_left = final_.secondsLeft() - kCbcGrace;
    const double left = final_run ? final_left : std::min(final_left, 0.25 * deadline_.secondsLeft());
    if (left < 0.05 || columns_.empty() || cancelled(o_.base)) return;
    ++cbc_runs_;
    OsiClpSolverInterface m;
    m.messageHandler()->setLogLevel(0);
    const int rows = n_ + static_cast<int>(classes_.size());
    std::vector<double> row_lo(rows, 0.0), row_up(rows, 1.0);
    for (std::size_t c = 0; c < classes_.size(); ++c) row_up[n_ + c] = static_cast<double>(classes_[c].robots.size());
    std::optional<NodeRules> rules;
    if (node) {
      rules = rulesOf(*node);
      for (int i = 0; i < n_; ++i) {
        row_lo[i] = rules->row_lo[i];
        row_up[i] = rules->row_up[i];
      }
    }
    CoinPackedMatrix matrix(true, 0, 0);
    matrix.setDimensions(rows, 0);
    std::vector<double> col_lo, col_up, obj;
    for (const Column& col : columns_) {
      std::vector<int> r = col.objects;
      r.push_back(n_ + col.cls);
      std::vector<double> ones(r.size(), 1.0);
      matrix.appendCol(static_cast<int>(r.size()), r.data(), ones.data());
      col_lo.push_back(0.0);
      col_up.push_back(rules && !allowed(col, *rules) ? 0.0 : 1.0 * classes_[col.cls].robots.size());
      // Reward first; among equal rewards less time (the time term stays below any reward step
      // of the integral case and is a tie-break only).
      obj.push_back(-col.reward + (integral_rewards_ ? col.time * tieWeight() : 0.0));
    }
    m.loadProblem(matrix, col_lo.data(), col_up.data(), obj.data(), row_lo.data(), row_up.data());
    for (int j = 0; j < m.getNumCols(); ++j) m.setInteger(j);
    nameColumns(m);
    CbcSettings s;
    s.time_limit_s = left;
    s.cancel = o_.base.cancel;
    s.fault = cbcFault(o_.base);
    s.memory_limit_mb = o_.base.max_memory_mb;
    if (!node) {
      s.start.assign(columns_.size(), 0.0);
      for (int c : incumbent_) s.start[c] += 1.0;
    }
    const CbcOutcome r = solveWithCbc(m, s);
    if (r.x.size() != columns_.size()) return;
    std::vector<int> cols;
    double value = 0.0;
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      const long copies = std::lround(r.x[j]);
      for (long k = 0; k < copies; ++k) {
        cols.push_back(static_cast<int>(j));
        value += columns_[j].reward;
      }
    }
    if (packs(cols)) takeIncumbent(cols, value);
  }

  // Time weight of the restricted master's tie-break: the whole team's time below one reward unit.
  double tieWeight() const {
    double total = 0.0;
    for (const RobotClass& c : classes_) total += c.budget * static_cast<double>(c.robots.size());
    return 0.5 / (1.0 + total);
  }

  bool packs(const std::vector<int>& cols) const {
    std::vector<int> per_class(classes_.size(), 0);
    std::vector<char> seen(n_, 0);
    for (int c : cols) {
      if (++per_class[columns_[c].cls] > static_cast<int>(classes_[columns_[c].cls].robots.size())) return false;
      for (int o : columns_[c].objects) {
        if (seen[o]) return false;
        seen[o] = 1;
      }
    }
    return true;
  }

  const TeamProblem& p_;
  const TeamSolveOptions& o_;
  const BranchPriceLimits limits_;
  const int n_;
  Deadline final_;     // of the solve
  Deadline deadline_;  // of the search (85% of the limit, from the same start)
  std::vector<RobotClass> classes_;
  std::vector<int> class_of_;  // per robot
  std::vector<Pricer> pricers_;
  bool integral_rewards_ = false;
  double penalty_ = 1.0;
  ClpSimplex lp_;
  std::vector<Column> columns_;
  std::map<std::pair<int, std::vector<int>>, int> column_index_;
  std::vector<int> incumbent_;
  double incumbent_value_ = 0.0;
  double incumbent_time_ = 0.0;
  double root_bound_ = kInf;
  std::string seed_failure_;
  std::size_t nodes_ = 0, lp_solves_ = 0, labels_ = 0, exact_pricings_ = 0, cbc_runs_ = 0;
};

}  // namespace

TeamSolveResult TeamBranchPriceSolver::solve(const TeamProblem& problem, const TeamSolveOptions& options) {
  const auto t0 = Clock::now();
  validateTeamProblem(problem);
  validateOptions(options.base);
  if (options.base.min_reward > 0)
    throw InputError("min_reward: branch-price maximises the reward; the least-time query is not supported");
  if (problem.numObjects() > limits_.max_objects)
    throw ProblemTooLarge("branch-price: " + std::to_string(problem.numObjects()) + " objects (at most " +
                          std::to_string(limits_.max_objects) + ")");
  BranchPrice bp(problem, options, limits_);
  TeamSolveResult res = bp.run();
  res.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  finishTeamResult(problem, options, res);
  return res;
}

}  // namespace osp
