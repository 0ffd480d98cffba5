#include "object_search_planner/core/solvers/dp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <limits>
#include <memory>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/heuristic.h"

namespace osp {

std::vector<double> shortestPathClosure(const SearchProblem& p) {
  // Floyd-Warshall on arc costs t(u,w) + o_w: O(N^3), a fraction of a second for the sizes the
  // DP can handle anyway (at most 64 objects).
  const std::size_t n = p.numNodes();
  std::vector<double> d(n * n);
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t w = 0; w < n; ++w)
      d[u * n + w] =
          u == w ? 0.0 : p.travel(static_cast<int>(u), static_cast<int>(w)) + p.observeTime(static_cast<int>(w));
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t u = 0; u < n; ++u) {
      const double uk = d[u * n + k];
      double* row = &d[u * n];
      const double* krow = &d[k * n];
      for (std::size_t w = 0; w < n; ++w) row[w] = std::min(row[w], uk + krow[w]);
    }
  return d;
}

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// Share of the time limit the walk-bound table may take; past it the DP runs without the table
// (a 1 s call on 600 nodes would otherwise spend all of it there and return no plan).
constexpr double kWalkBoundShare = 0.25;
// The walk-bound table is built once the labels pass max(kWalkBoundMinLabels, its operations /
// kTableOperationsPerLabel): about when the labels have cost what the table will.
constexpr std::size_t kWalkBoundMinLabels = 2000;
constexpr double kTableOperationsPerLabel = 1000.0;
// Share of the time limit kept for the heuristic pass of a DP stopped without a known plan.
constexpr double kFallbackShare = 0.1;

struct DpLimits {
  Deadline deadline;              // of the label search (and the cancel flag)
  std::size_t storage_bytes = 0;  // labels + state table, as allocated, within max_memory_mb
  std::size_t walk_bound_entries = 0;
  std::optional<std::size_t> walk_bound_after_labels;  // DpSettings
};

struct Label {
  double time;
  double reward;
  std::uint64_t mask;
  std::uint32_t parent;
  std::uint32_t node;
  std::uint32_t next;  // next label of the same state (Pareto list)
  bool dead;
};

// Labels in blocks of 2^20: growing never copies (a vector's doubling copied gigabytes, unchecked
// by the clock, and held both copies at once) and freeing is one call per block. The first block
// starts small and doubles up to 2^20 (a 37-label solve paid for a 40 MB block; copying < 40 MB
// is cheap).
class LabelStore {
 public:
  static constexpr unsigned kBlockBits = 20;
  Label& operator[](std::size_t i) { return blocks_[i >> kBlockBits][i & kMask]; }
  const Label& operator[](std::size_t i) const { return blocks_[i >> kBlockBits][i & kMask]; }
  std::size_t size() const { return size_; }
  void push_back(const Label& l) {
    if (size_ == capacity_) grow();
    (*this)[size_++] = l;
  }
  std::size_t bytes() const { return capacity_ * sizeof(Label); }
  /// What the next push_back allocates (held beside the old first block while it is copied).
  std::size_t growBytes() const {
    if (size_ < capacity_) return 0;
    return (blocks_.empty() ? kFirstCapacity : capacity_ < kBlock ? 2 * capacity_ : kBlock) * sizeof(Label);
  }

 private:
  static constexpr std::size_t kBlock = std::size_t{1} << kBlockBits;
  static constexpr std::size_t kMask = kBlock - 1;
  static constexpr std::size_t kFirstCapacity = 256;
  void grow() {
    if (blocks_.empty()) {
      blocks_.emplace_back(new Label[kFirstCapacity]);
      capacity_ = kFirstCapacity;
    } else if (capacity_ < kBlock) {
      std::unique_ptr<Label[]> bigger(new Label[2 * capacity_]);
      std::copy(blocks_[0].get(), blocks_[0].get() + size_, bigger.get());
      blocks_[0] = std::move(bigger);
      capacity_ *= 2;
    } else {
      blocks_.emplace_back(new Label[kBlock]);
      capacity_ += kBlock;
    }
  }
  std::vector<std::unique_ptr<Label[]>> blocks_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

// The states of one layer, (mask, node) -> first label of its Pareto list: open addressing with
// linear probing in one array. An entry counts only in the layer whose stamp it carries, so the
// next layer starts in O(1) (std::unordered_map's clear freed every node: seconds at 50M states,
// unchecked by the clock) and the table is freed at once.
class StateTable {
 public:
  void nextLayer() {
    ++stamp_;
    size_ = 0;
  }
  std::size_t bytes() const { return slots_.size() * sizeof(Slot); }
  /// What the next headOf allocates (the old slots are freed after the rehash).
  std::size_t growBytes() const {
    return 2 * (size_ + 1) > slots_.size() ? std::max<std::size_t>(1024, 2 * slots_.size()) * sizeof(Slot) : 0;
  }
  // The head of (mask, node), inserted as kNone when new; valid until the next call.
  std::uint32_t& headOf(std::uint64_t mask, std::uint32_t node) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (std::size_t i = slot(mask, node);; i = (i + 1) & (slots_.size() - 1)) {
      Slot& s = slots_[i];
      if (s.stamp != stamp_) {
        s = {mask, node, kNone, stamp_};
        ++size_;
        return s.head;
      }
      if (s.mask == mask && s.node == node) return s.head;
    }
  }

 private:
  struct Slot {
    std::uint64_t mask;
    std::uint32_t node, head, stamp;
  };
  std::size_t slot(std::uint64_t mask, std::uint32_t node) const {
    std::uint64_t h = mask * 0x9E3779B97F4A7C15ULL ^ (static_cast<std::uint64_t>(node) + 0x632BE59BD9B4E019ULL);
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ULL;
    return static_cast<std::size_t>(h >> 32) & (slots_.size() - 1);
  }
  void grow() {
    std::vector<Slot> old(std::max<std::size_t>(1024, 2 * slots_.size()), Slot{0, 0, kNone, 0});
    old.swap(slots_);
    const std::uint32_t live = stamp_;
    size_ = 0;
    for (const Slot& s : old)
      if (s.stamp == live) {
        std::size_t i = slot(s.mask, s.node);
        while (slots_[i].stamp == live) i = (i + 1) & (slots_.size() - 1);
        slots_[i] = s;
        ++size_;
      }
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::uint32_t stamp_ = 1;  // slots start at 0: empty in every layer
};

std::vector<double> column0(const std::vector<double>& d, std::size_t n) {
  std::vector<double> h(n);
  for (std::size_t u = 0; u < n; ++u) h[u] = d[u * n];
  return h;
}

// Completion bound over (node, remaining time): the most reward a walk from v back to the start
// can collect within a remaining time, where the walk may revisit objects except that no object
// is visited twice within three consecutive stops (2-cycle-free, as in orienteering column
// generation). It ignores which objects are already identified, so the DP takes the minimum of it
// and the knapsack bound. Times are integer steps of delta: every arc weighs floor(c / delta)
// steps (>= 1, delta <= the cheapest arc), so a walk of length <= R takes <= floor(R / delta)
// steps and the table is a relaxation for any non-negative matrix; integer matrices use delta 1.
class TimeIndexedBound {
 public:
  static constexpr std::size_t kMaxSteps = 20000;
  static constexpr std::size_t kMaxEntries = 4000000;  // n x steps
  static constexpr std::size_t kBytesPerEntry = 20;
  static constexpr double kMaxOperations = 6e8;  // n x n x steps: about a second

  /// The most steps a table for n nodes may have within `max_entries` entries.
  static std::size_t maxSteps(std::size_t n, std::size_t max_entries) {
    if (n < 2) return 0;
    const std::size_t by_entries = std::min(kMaxEntries, max_entries) / n;
    return std::min({kMaxSteps, by_entries, static_cast<std::size_t>(kMaxOperations / (double(n) * n))});
  }

  TimeIndexedBound() : n_(0) {}
  TimeIndexedBound(const SearchProblem& p, double budget, const Deadline& deadline, std::size_t max_entries)
      : n_(p.numNodes()) {
    if (n_ < 2) return;
    std::vector<double> cost(n_ * n_, 0.0);
    double min_arc = std::numeric_limits<double>::infinity();
    bool integral = true;
    for (std::size_t v = 0; v < n_; ++v)
      for (std::size_t w = 0; w < n_; ++w) {
        if (!arcAllowed(p, v, w)) continue;
        const double c = p.travel(static_cast<int>(v), static_cast<int>(w)) + p.observeTime(static_cast<int>(w));
        cost[v * n_ + w] = c;
        min_arc = std::min(min_arc, c);
        integral = integral && c == std::floor(c) && c < 1e9;
      }
    if (!(min_arc > 0) || !std::isfinite(min_arc)) return;  // zero arcs would make the walk unbounded
    const double room = budget + toleranceFor(budget);
    const std::size_t max_steps = maxSteps(n_, max_entries);
    if (max_steps < 2) return;
    if (integral && min_arc >= 1 && room < static_cast<double>(max_steps - 1)) {
      delta_ = 1.0;
    } else {
      delta_ = room / static_cast<double>(max_steps - 1);
      if (delta_ > min_arc) return;  // too coarse: some arc would weigh 0 steps
      integral = false;
    }
    steps_ = static_cast<std::size_t>(std::floor(room / delta_ + (integral ? 0.0 : 1e-9))) + 1;
    steps_ = std::min(steps_, max_steps);
    std::vector<std::int32_t> arc(n_ * n_, -1);
    for (std::size_t v = 0; v < n_; ++v)
      for (std::size_t w = 0; w < n_; ++w) {
        if (!arcAllowed(p, v, w)) continue;
        const double c = cost[v * n_ + w];
        // Rounded down, slightly more for non-integer costs so that floating error never rounds up.
        const double s = integral ? c : std::floor(c / delta_ * (1.0 - 1e-12));
        // An arc longer than the table never fits (t < steps_): clamp before the cast, since
        // c / delta may exceed any int (UBSan caught 1e14 steps on a tight budget).
        arc[v * n_ + w] = static_cast<std::int32_t>(std::min(std::max(1.0, s), static_cast<double>(steps_)));
      }
    // Successors by step count, so that each step only scans the arcs that fit.
    std::vector<std::vector<std::pair<std::int32_t, std::uint32_t>>> successors(n_);
    for (std::size_t v = 0; v < n_; ++v) {
      for (std::size_t w = 1; w < n_; ++w)
        if (arc[v * n_ + w] >= 0) successors[v].push_back({arc[v * n_ + w], static_cast<std::uint32_t>(w)});
      std::sort(successors[v].begin(), successors[v].end());
    }
    std::vector<double> value(n_, 0.0);
    std::vector<int> object(n_, -1);
    for (std::size_t w = 1; w < n_; ++w) {
      object[w] = p.objectOf(static_cast<int>(w));
      value[w] = p.objects[object[w]].reward * p.viewpointAt(static_cast<int>(w)).p_success;
    }
    const double kNeg = -std::numeric_limits<double>::infinity();
    best_.assign(n_ * steps_, kNeg);
    second_.assign(n_ * steps_, kNeg);
    first_object_.assign(n_ * steps_, kNoObject);
    for (std::size_t t = 0; t < steps_; ++t) {
      if ((t & 63) == 0 && deadline.timeUp()) {
        steps_ = 0;  // not built in time: no bound (the knapsack bound still prunes)
        return;
      }
      for (std::size_t v = 0; v < n_; ++v) {
        double b1 = kNeg, b2 = kNeg;
        int o1 = kNoObject;
        auto offer = [&](double val, int obj) {
          if (val > b1) {
            if (obj != o1) b2 = b1;
            b1 = val;
            o1 = obj;
          } else if (obj != o1 && val > b2) {
            b2 = val;
          }
        };
        if (v != 0 && arc[v * n_] >= 0 && static_cast<std::size_t>(arc[v * n_]) <= t) offer(0.0, kDepot);
        const int ov = object[v];
        for (const auto& [a, w] : successors[v]) {
          if (static_cast<std::size_t>(a) > t) break;
          const double rest = valueExcluding(w, t - a, ov);
          if (rest == kNeg) continue;
          offer(value[w] + rest, object[w]);
        }
        best_[v * steps_ + t] = b1;
        second_[v * steps_ + t] = b2;
        first_object_[v * steps_ + t] = o1;
      }
    }
  }

  bool built() const { return steps_ > 0; }
  std::size_t bytes() const { return best_.capacity() * 16 + first_object_.capacity() * 4; }

  /// Upper bound on the reward still collectable from node v with `remaining` time, the walk's
  /// next object not being `excluded` (the object before v; -1 for none). -inf: cannot return.
  double bound(std::size_t v, double remaining, int excluded) const {
    if (remaining < 0) return -std::numeric_limits<double>::infinity();
    const double s = std::floor(remaining / delta_ + 1e-9);
    const std::size_t t = s >= static_cast<double>(steps_ - 1) ? steps_ - 1 : static_cast<std::size_t>(s);
    return valueExcluding(v, t, excluded);
  }

 private:
  static constexpr int kNoObject = -3;
  static constexpr int kDepot = -2;

  static bool arcAllowed(const SearchProblem& p, std::size_t v, std::size_t w) {
    if (v == w) return false;
    return v == 0 || w == 0 || p.objectOf(static_cast<int>(v)) != p.objectOf(static_cast<int>(w));
  }
  double valueExcluding(std::size_t w, std::size_t t, int excluded) const {
    const std::size_t i = w * steps_ + t;
    return first_object_[i] == excluded && excluded >= 0 ? second_[i] : best_[i];
  }

  std::size_t n_;
  double delta_ = 1.0;
  std::size_t steps_ = 0;
  std::vector<double> best_, second_;
  std::vector<int> first_object_;
};

class LabelSetting {
 public:
  LabelSetting(const SearchProblem& p, const SolveOptions& o, const DpLimits& limits)
      : p_(p), o_(o), n_(p.numNodes()), d_(shortestPathClosure(p)), h_(column0(d_, n_)), limits_(limits) {
    // The walk bound pays once the labels cost about as much as its table (~1000 table
    // operations a label); a small problem finishes first and never builds it.
    const std::size_t steps = TimeIndexedBound::maxSteps(n_, limits_.walk_bound_entries);
    walk_bound_after_ =
        limits_.walk_bound_after_labels
            ? *limits_.walk_bound_after_labels
            : std::max<std::size_t>(kWalkBoundMinLabels,
                                    static_cast<std::size_t>(double(n_) * n_ * steps / kTableOperationsPerLabel));
    // Cheapest arc into each node from any node of another object (or the start).
    std::vector<double> in(n_, std::numeric_limits<double>::infinity());
    for (std::size_t w = 0; w < n_; ++w)
      for (std::size_t u = 0; u < n_; ++u)
        if (u != w && (u == 0 || w == 0 || p.objectOf(static_cast<int>(u)) != p.objectOf(static_cast<int>(w))))
          in[w] = std::min(in[w], d_[u * n_ + w]);
    min_in_start_ = n_ > 1 ? in[0] : 0.0;
    object_weight_.assign(p.numObjects(), std::numeric_limits<double>::infinity());
    std::vector<double> value(p.numObjects(), 0.0);
    for (std::size_t j = 0; j < p.numObjects(); ++j) {
      for (std::size_t v = 0; v < p.objects[j].viewpoints.size(); ++v) {
        object_weight_[j] = std::min(object_weight_[j], in[p.node(static_cast<int>(j), static_cast<int>(v))]);
        value[j] = std::max(value[j], p.objects[j].reward * p.objects[j].viewpoints[v].p_success);
      }
      if (!p.objects[j].viewpoints.empty()) objects_by_ratio_.push_back(static_cast<int>(j));
    }
    // Best value per unit of time first; weightless objects lead.
    std::stable_sort(objects_by_ratio_.begin(), objects_by_ratio_.end(),
                     [&](int a, int b) { return value[a] * object_weight_[b] > value[b] * object_weight_[a]; });
  }

  SolveResult run() {
    SolveResult res;
    res.solver = "dp";
    const bool min_reward_mode = o_.min_reward > 0;
    // The empty plan (T = 0) is the first incumbent when no reward is required.
    if (!min_reward_mode) {
      have_best_ = true;
      best_reward_ = 0.0;
      best_time_ = 0.0;
      best_label_ = kNone;
    }
    // A known plan (e.g. the heuristic's) is the incumbent from the start: it prunes every label
    // whose completion bound cannot beat it.
    if (o_.initial_plan) {
      const PlanEvaluation ev = evaluatePlan(p_, *o_.initial_plan);
      const bool fits = ev.valid && fitsBudget(ev.mission_time, o_.budget);
      if (fits &&
          (min_reward_mode ? rewardReaches(ev.reward, o_.min_reward) && (!have_best_ || ev.mission_time < best_time_)
                           : lexBetter(ev.reward, ev.mission_time, best_reward_, best_time_))) {
        setBest(ev.reward, ev.mission_time, kNone);
        initial_is_best_ = true;
      }
    }
    labels_.push_back({0.0, 0.0, 0, kNone, 0, kNone, false});
    std::size_t layer_begin = 0, layer_end = 1;
    bool timed_out = false;
    for (std::size_t k = 0; k < p_.numObjects() && layer_begin < layer_end && !timed_out && !memory_full_; ++k) {
      states_.nextLayer();
      for (std::size_t li = layer_begin; li < layer_end && !memory_full_; ++li) {
        if ((li & 255) == 0) {
          if (limits_.deadline.expired()) {
            timed_out = true;
            break;
          }
          if (!walk_bound_tried_ && labels_.size() >= walk_bound_after_) buildWalkBound();
        }
        if (labels_[li].dead || !worthExpanding(li, min_reward_mode)) continue;
        expand(static_cast<std::uint32_t>(li), min_reward_mode);
      }
      layer_begin = layer_end;
      layer_end = labels_.size();
    }
    const bool stopped = timed_out || memory_full_;
    res.stats["labels"] = static_cast<double>(labels_.size());
    res.stats["walk_bound"] = walk_bound_.built() ? 1.0 : 0.0;
    res.stats["memory_limit_hit"] = memory_full_ ? 1.0 : 0.0;
    res.stats["memory_mb"] = static_cast<double>(peak_bytes_ + walk_bound_.bytes()) / (1 << 20);
    if (have_best_ && initial_is_best_) {
      res.plan = *o_.initial_plan;
      res.status = stopped ? SolveStatus::Feasible : SolveStatus::Optimal;
    } else if (have_best_) {
      std::vector<int> nodes;
      for (std::uint32_t l = best_label_; l != kNone && l != 0; l = labels_[l].parent)
        nodes.push_back(static_cast<int>(labels_[l].node));
      res.plan = planFromNodes(p_, std::vector<int>(nodes.rbegin(), nodes.rend()));
      res.status = stopped ? SolveStatus::Feasible : SolveStatus::Optimal;
    } else {
      res.status = SolveStatus::Infeasible;
    }
    if (stopped) {
      res.message = memory_full_ ? "dp: memory limit reached (max_memory_mb = " + std::to_string(o_.max_memory_mb) +
                                       ", " + std::to_string(labels_.size()) +
                                       " labels); the plan is the best found, not proven optimal"
                                 : "dp: time limit reached; the plan is the best found, not proven optimal";
      res.bound = p_.maxReward();
    } else if (res.status == SolveStatus::Optimal) {
      res.bound = min_reward_mode ? std::optional<double>() : std::optional<double>(best_reward_);
    } else {
      res.message = "no plan reaches min_reward within the budget";
    }
    return res;
  }

 private:
  // Completion bound: can this label still beat the incumbent?
  bool worthExpanding(std::size_t li, bool min_reward_mode) const {
    const Label& L = labels_[li];
    if (have_best_ && L.time + h_[L.node] >= best_time_ - toleranceFor(best_time_)) {
      // Cannot finish faster; in maximise mode it could still win on reward.
      if (min_reward_mode) return false;
    }
    // Two completion bounds, the cheaper first: the walk bound (time-aware, blind to the
    // identified set) and the knapsack bound (the reverse).
    const double left = o_.budget + toleranceFor(o_.budget) - L.time;
    double walk_ub = std::numeric_limits<double>::infinity();
    if (walk_bound_.built()) {
      const int excluded = L.parent == kNone ? -1 : p_.objectOf(static_cast<int>(labels_[L.parent].node));
      walk_ub = L.reward + std::max(0.0, walk_bound_.bound(L.node, left, excluded));
      if (!beatsIncumbent(walk_ub, L, min_reward_mode)) return false;
    }
    const double ub = knapsackBound(L, left);
    return beatsIncumbent(std::min(ub, walk_ub), L, min_reward_mode);
  }

  // Fractional knapsack over the objects still reachable within the budget: object j weighs at
  // least the cheapest arc into any of its viewpoints (closure, so valid for non-metric
  // matrices) and is worth at most r_j * max p; the return arc takes at least min_in_start_.
  double knapsackBound(const Label& L, double left) const {
    const double capacity = left - min_in_start_;
    double ub = L.reward, room = capacity;
    for (int j : objects_by_ratio_) {
      if (room <= 0) break;
      if (L.mask >> j & 1) continue;
      const SearchObject& obj = p_.objects[j];
      double best_p = 0.0;
      for (std::size_t v = 0; v < obj.viewpoints.size(); ++v) {
        const int w = p_.node(j, static_cast<int>(v));
        if (obj.viewpoints[v].p_success > best_p && fitsBudget(L.time + d_[L.node * n_ + w] + h_[w], o_.budget))
          best_p = obj.viewpoints[v].p_success;
      }
      if (best_p == 0.0) continue;
      const double value = obj.reward * best_p;
      if (object_weight_[j] <= room) {
        ub += value;
        room -= object_weight_[j];
      } else {
        ub += value * room / object_weight_[j];
        room = 0;
      }
    }
    return ub;
  }

  bool beatsIncumbent(double ub, const Label& L, bool min_reward_mode) const {
    if (min_reward_mode) return rewardReaches(ub, o_.min_reward);
    if (!have_best_) return true;
    const double tol = toleranceFor(best_reward_);
    if (ub < best_reward_ - tol) return false;
    if (ub <= best_reward_ + tol && L.time + h_[L.node] >= best_time_ - toleranceFor(best_time_)) return false;
    return true;
  }

  void expand(std::uint32_t li, bool min_reward_mode) {
    const Label L = labels_[li];
    for (std::size_t j = 0; j < p_.numObjects(); ++j) {
      if (L.mask >> j & 1) continue;
      const SearchObject& obj = p_.objects[j];
      const std::uint64_t mask = L.mask | (std::uint64_t{1} << j);
      for (std::size_t v = 0; v < obj.viewpoints.size(); ++v) {
        const std::uint32_t w = static_cast<std::uint32_t>(p_.node(static_cast<int>(j), static_cast<int>(v)));
        const double t =
            L.time + p_.travel(static_cast<int>(L.node), static_cast<int>(w)) + obj.viewpoints[v].observe_time;
        if (!fitsBudget(t + h_[w], o_.budget)) continue;
        const double r = L.reward + obj.reward * obj.viewpoints[v].p_success;
        const std::uint32_t id = insert(mask, w, t, r, li);
        if (id == kNone) continue;
        const double total = t + p_.travel(static_cast<int>(w), 0);
        if (!fitsBudget(total, o_.budget)) continue;
        if (min_reward_mode) {
          if (rewardReaches(r, o_.min_reward) && (!have_best_ || total < best_time_ - toleranceFor(best_time_)))
            setBest(r, total, id);
        } else if (!have_best_ || lexBetter(r, total, best_reward_, best_time_)) {
          setBest(r, total, id);
        }
      }
    }
  }

  void setBest(double r, double t, std::uint32_t id) {
    initial_is_best_ = false;
    have_best_ = true;
    best_reward_ = r;
    best_time_ = t;
    best_label_ = id;
  }

  // Adds a label to state (mask, w) unless dominated; removes the labels it dominates.
  std::uint32_t insert(std::uint64_t mask, std::uint32_t w, double t, double r, std::uint32_t parent) {
    // The storage as allocated, growth included, stays within the limit.
    const std::size_t peak = labels_.bytes() + labels_.growBytes() + states_.bytes() + states_.growBytes();
    if (peak > limits_.storage_bytes) {
      memory_full_ = true;  // the search stops; the incumbent stands
      return kNone;
    }
    peak_bytes_ = std::max(peak_bytes_, peak);
    std::uint32_t& head = states_.headOf(mask, w);  // valid until the next headOf
    std::uint32_t tail = kNone;  // last surviving label of the list (indices, not pointers: labels_ grows)
    for (std::uint32_t cur = head; cur != kNone;) {
      Label& e = labels_[cur];
      if (e.time <= t + toleranceFor(t) && e.reward >= r - toleranceFor(r)) return kNone;
      const std::uint32_t next = e.next;
      if (t <= e.time && r >= e.reward) {
        e.dead = true;
        (tail == kNone ? head : labels_[tail].next) = next;
      } else {
        tail = cur;
      }
      cur = next;
    }
    if (labels_.size() >= o_.max_states)
      throw ProblemTooLarge("dp: the state space exceeds max_states = " + std::to_string(o_.max_states) +
                            " labels; use a MILP or heuristic solver for this size");
    const std::uint32_t id = static_cast<std::uint32_t>(labels_.size());
    labels_.push_back({t, r, mask, parent, w, kNone, false});
    (tail == kNone ? head : labels_[tail].next) = id;
    return id;
  }

  const SearchProblem& p_;
  const SolveOptions& o_;
  const std::size_t n_;
  const std::vector<double> d_;  // shortest-path closure: a lower bound on reaching w from u (incl. o_w)
  const std::vector<double> h_;  // lower bound on returning to the start from u
  double min_in_start_ = 0.0;
  std::vector<double> object_weight_;
  std::vector<int> objects_by_ratio_;
  void buildWalkBound() {
    walk_bound_tried_ = true;
    walk_bound_ = TimeIndexedBound(p_, o_.budget, limits_.deadline.within(kWalkBoundShare * o_.time_limit_s),
                                   limits_.walk_bound_entries);
  }

  const DpLimits limits_;
  std::size_t walk_bound_after_ = 0;
  bool walk_bound_tried_ = false;
  bool memory_full_ = false;
  std::size_t peak_bytes_ = 0;
  TimeIndexedBound walk_bound_;
  LabelStore labels_;
  StateTable states_;
  bool have_best_ = false;
  double best_reward_ = 0.0;
  double best_time_ = 0.0;
  std::uint32_t best_label_ = kNone;
  bool initial_is_best_ = false;
};

}  // namespace

DpMemorySplit dpMemorySplit(std::size_t max_memory_mb) {
  const std::uint64_t bytes = static_cast<std::uint64_t>(max_memory_mb) << 20;
  DpMemorySplit m;
  // The walk-bound table takes at most a tenth of the limit, the labels the rest.
  m.walk_bound_entries = static_cast<std::size_t>(
      std::min<std::uint64_t>(TimeIndexedBound::kMaxEntries, bytes / 10 / TimeIndexedBound::kBytesPerEntry));
  m.storage_bytes = static_cast<std::size_t>(bytes - m.walk_bound_entries * TimeIndexedBound::kBytesPerEntry);
  return m;
}

std::vector<double> returnTimeLowerBounds(const SearchProblem& p) {
  return column0(shortestPathClosure(p), p.numNodes());
}

SolveResult DpSolver::solve(const SearchProblem& problem, const SolveOptions& options) {
  validateOptions(options);
  if (problem.numObjects() > 64)
    throw ProblemTooLarge("dp: at most 64 objects (the problem has " + std::to_string(problem.numObjects()) + ")");
  const Deadline whole(options.time_limit_s);
  SolveOptions o = options;
  if (o.max_states == 0) o.max_states = std::numeric_limits<std::uint32_t>::max() - 1;
  o.max_states = std::min<std::size_t>(o.max_states, std::numeric_limits<std::uint32_t>::max() - 1);
  const DpMemorySplit memory = dpMemorySplit(o.max_memory_mb);
  // Without a known plan a stopped DP falls back on a quick heuristic pass: it keeps a share of
  // the time for it (and for freeing the labels).
  const bool fallback = !o.initial_plan && o.min_reward <= 0;
  DpLimits limits;
  limits.deadline = Deadline(whole.start(), o.time_limit_s * (fallback ? 1.0 - kFallbackShare : 1.0), o.cancel);
  limits.storage_bytes = memory.storage_bytes;
  limits.walk_bound_entries = memory.walk_bound_entries;
  limits.walk_bound_after_labels = settings_.walk_bound_after_labels;
  SolveResult res;
  {
    LabelSetting search(problem, o, limits);
    res = search.run();
  }  // the labels are freed here, inside the time limit
  res.stats["memory_limit_mb"] = static_cast<double>(o.max_memory_mb);
  if (res.status == SolveStatus::Feasible && fallback && !cancelled(o)) {
    SolveOptions ho = o;
    ho.time_limit_s = std::max(0.01, whole.secondsLeft());
    ho.stop_on_stagnation = true;
    ho.initial_plan = res.plan;
    const SolveResult h = HeuristicSolver().solve(problem, ho);
    const PlanEvaluation now = evaluatePlan(problem, res.plan);
    if (lexBetter(h.reward, h.mission_time, now.reward, now.mission_time)) {
      res.plan = h.plan;
      res.message += "; the plan is a heuristic pass's";
    }
    res.stats["fallback_heuristic"] = 1.0;
  }
  res.solve_time_s = whole.elapsed();
  finishResult(problem, options, res);
  return res;
}

}  // namespace osp
