#include "object_search_planner/core/stochastic/adaptive.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/heuristic.h"

namespace osp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kHome = -1;
constexpr int kInfeasible = -2;
// Bits 0..57 of a state key: viewpoint node v is bit v - 1; bits 58..63: the position.
constexpr int kMaxViewpoints = 58;
constexpr int kPositionShift = 58;
constexpr std::uint32_t kNoPiece = std::numeric_limits<std::uint32_t>::max();

// The optimum of one state on the remaining times [lo, hi).
struct Piece {
  double lo, hi, reward, time;
  std::uint32_t next;   // the state's next piece
  std::int32_t action;  // viewpoint node to observe next, kHome or kInfeasible
};

// What one value piece costs as allocated, at worst: the piece three times (a vector growing
// holds its old and its doubled array at once) and six table slots of 12 bytes (a state per
// piece at most; the table's load is 1/4-1/2 and a rehash holds both arrays). The table's first
// 2^16 slots come on top. max_memory_mb / this caps the pieces (adaptiveMemoryCap).
constexpr std::size_t kSlotBytes = sizeof(std::uint64_t) + sizeof(std::uint32_t);
constexpr std::size_t kBytesPerPiece = 3 * sizeof(Piece) + 6 * kSlotBytes;
constexpr std::size_t kInitialSlots = std::size_t{1} << 16;

struct Value {
  double lo = -kInf, hi = kInf;
  double reward = 0.0;  // expected reward from here on
  double time = 0.0;    // expected time from here until back home
  int action = kInfeasible;
  bool feasible() const { return action != kInfeasible; }
};

// Open addressing (linear probing): state key -> its first piece.
class StateTable {
 public:
  StateTable() { rehash(kInitialSlots); }
  std::uint32_t find(std::uint64_t key) const {
    for (std::size_t i = slotOf(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return heads_[i];
      if (keys_[i] == kEmpty) return kNoPiece;
    }
  }
  // Sets the head of `key`'s piece list, inserting the key if new.
  void setHead(std::uint64_t key, std::uint32_t head) {
    if (2 * (size_ + 1) > keys_.size()) rehash(2 * keys_.size());
    std::size_t i = slotOf(key);
    while (keys_[i] != key && keys_[i] != kEmpty) i = (i + 1) & mask_;
    if (keys_[i] == kEmpty) ++size_, keys_[i] = key;
    heads_[i] = head;
  }
  std::size_t size() const { return size_; }
  std::size_t bytes() const { return keys_.size() * (sizeof(std::uint64_t) + sizeof(std::uint32_t)); }

 private:
  static constexpr std::uint64_t kEmpty = ~0ULL;  // position 63 never exists (<= 58 viewpoints)
  std::size_t slotOf(std::uint64_t key) const {
    std::uint64_t h = key * 0x9E3779B97F4A7C15ULL;
    h ^= h >> 31;
    return static_cast<std::size_t>(h) & mask_;
  }
  void rehash(std::size_t capacity) {
    std::vector<std::uint64_t> old_keys(capacity, kEmpty);
    std::vector<std::uint32_t> old_heads(capacity, kNoPiece);
    old_keys.swap(keys_);
    old_heads.swap(heads_);
    mask_ = capacity - 1;
    size_ = 0;
    for (std::size_t i = 0; i < old_keys.size(); ++i)
      if (old_keys[i] != kEmpty) {
        std::size_t j = slotOf(old_keys[i]);
        while (keys_[j] != kEmpty) j = (j + 1) & mask_;
        keys_[j] = old_keys[i];
        heads_[j] = old_heads[i];
        ++size_;
      }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> heads_;
  std::size_t mask_ = 0, size_ = 0;
};

struct Aborted {
  std::string why;
};

class AdaptiveDp {
 public:
  AdaptiveDp(const SearchProblem& p, const SolveOptions& o, std::size_t max_pieces, bool memory_binds,
             const Deadline& deadline)
      : p_(p),
        o_(o),
        n_(static_cast<int>(p.numNodes())),
        max_pieces_(max_pieces),
        memory_binds_(memory_binds),
        deadline_(deadline) {
    const std::vector<double> sp = shortestPathClosure(p);
    const std::vector<double> back = returnTimeLowerBounds(p);
    cost_.assign(static_cast<std::size_t>(n_) * n_, 0.0);
    through_.assign(static_cast<std::size_t>(n_) * n_, 0.0);
    for (int u = 0; u < n_; ++u)
      for (int w = 1; w < n_; ++w) {
        cost_[u * n_ + w] = p.travel(u, w) + p.observeTime(w);
        through_[u * n_ + w] = sp[u * n_ + w] + back[w];
      }
    back_ = back;
    object_mask_.assign(p.numObjects(), 0);
    for (int w = 1; w < n_; ++w) object_mask_[p.objectOf(w)] |= bit(w);
    all_mask_ = n_ > 1 ? (~0ULL >> (64 - (n_ - 1))) : 0;
  }

  static std::uint64_t bit(int node) { return 1ULL << (node - 1); }

  Value value(std::uint64_t used, int pos, double rem) {
    const std::uint64_t key = used | (static_cast<std::uint64_t>(pos) << kPositionShift);
    const std::uint32_t head = table_.find(key);
    for (std::uint32_t i = head; i != kNoPiece; i = pieces_[i].next) {
      const Piece& pc = pieces_[i];
      if (pc.lo <= rem && rem < pc.hi) {
        ++hits_;
        return {pc.lo, pc.hi, pc.reward, pc.time, pc.action};
      }
    }
    const Value v = compute(used, pos, rem);
    if (pieces_.size() >= max_pieces_ && memory_binds_) throw Aborted{memoryLimitReason()};
    if (pieces_.size() >= max_pieces_)
      throw ProblemTooLarge("adaptive: the state space exceeds max_states = " + std::to_string(max_pieces_) +
                            " value pieces (" + std::to_string(table_.size()) +
                            " states); raise --max-states or lower the budget");
    pieces_.push_back({v.lo, v.hi, v.reward, v.time, table_.find(key), v.action});
    table_.setHead(key, static_cast<std::uint32_t>(pieces_.size() - 1));
    return v;
  }

  // The used set after observing node w without success (an object out of looks or viewpoints
  // is marked done: all of its viewpoints used) and after identifying its object.
  std::uint64_t afterFailure(std::uint64_t used, int w) const {
    const std::uint64_t m = object_mask_[p_.objectOf(w)];
    std::uint64_t u = used | bit(w);
    if (o_.max_looks != kUnlimitedLooks && __builtin_popcountll(u & m) >= o_.max_looks) u |= m;
    return u;
  }
  std::uint64_t afterSuccess(std::uint64_t used, int w) const { return used | object_mask_[p_.objectOf(w)]; }

  double cost(int from, int to) const { return cost_[from * n_ + to]; }
  std::size_t pieces() const { return pieces_.size(); }
  std::size_t states() const { return table_.size(); }
  std::size_t computed() const { return computed_; }
  std::size_t hits() const { return hits_; }
  std::size_t pruned() const { return pruned_; }
  std::size_t bytes() const { return table_.bytes() + pieces_.capacity() * sizeof(Piece); }
  /// The memory cap, not max_states, limits the pieces.
  bool memoryBinds() const { return memory_binds_; }
  std::string memoryLimitReason() const {
    return "memory limit reached (max_memory_mb = " + std::to_string(o_.max_memory_mb) + ", " +
           std::to_string(max_pieces_) + " value pieces)";
  }

 private:
  // One option of a state: observe w (c = travel + observation), or kHome.
  struct Option {
    int w;
    double c, need, bound;
    double bound_any;          // the bound with unlimited time: below the best, never a rival
    double bound_next = kInf;  // remaining time at which `bound` next grows
    bool evaluated = false;    // children solved (else pruned by its bound, or no way home)
    Value value;               // when evaluated: its value, feasibility and interval
  };

  // Upper bound on option w's expected reward with `left` time after observing there: every
  // unused viewpoint that can still be observed and left for home counts, with its object's
  // chance to be identified by one of them. `excluded` (if given) receives the viewpoints out of
  // reach, with the time each would need, and `miss` the objects' miss probabilities.
  struct BoundParts {
    double others = 0.0, own_fail = 0.0;
    double next = kInf;  // the least time a viewpoint out of reach needs
  };
  BoundParts boundParts(std::uint64_t used, int w, double left, double* miss, std::pair<double, int>* excluded,
                        int* n_excluded) const {
    const int own = p_.objectOf(w);
    BoundParts b;
    int object = -1;
    auto flush = [&] {
      if (object < 0) return;
      const double term = p_.objects[object].reward * (1.0 - miss[object]);
      if (object == own)
        b.own_fail = term;
      else
        b.others += term;
    };
    if (n_excluded) *n_excluded = 0;
    // Unused viewpoints in node order, which groups them by object.
    for (std::uint64_t free = ~afterFailure(used, w) & all_mask_; free; free &= free - 1) {
      const int v = __builtin_ctzll(free) + 1;
      const int obj = p_.objectOf(v);
      if (obj != object) flush(), object = obj, miss[obj] = 1.0;
      const double d = through_[w * n_ + v];
      if (d <= left) {
        miss[obj] *= 1.0 - p_.viewpointAt(v).p_success;
      } else {
        b.next = std::min(b.next, d);
        if (excluded) excluded[(*n_excluded)++] = {d, v};
      }
    }
    flush();
    return b;
  }
  double combine(int w, const BoundParts& b) const {
    const double q = p_.viewpointAt(w).p_success;
    return b.others + q * p_.objects[p_.objectOf(w)].reward + (1.0 - q) * b.own_fail;
  }

  // The least remaining time (before going to w) at which option w's bound reaches `target`;
  // below it the option cannot beat a best of that reward. Infinite when it never does.
  double boundReaches(std::uint64_t used, int w, double c, double rem, double target) const {
    double miss[kMaxViewpoints];
    std::pair<double, int> excluded[kMaxViewpoints];
    int n = 0;
    const BoundParts b = boundParts(used, w, rem - c, miss, excluded, &n);
    double bound = combine(w, b);
    if (bound >= target) return rem;
    std::sort(excluded, excluded + n);
    const int own = p_.objectOf(w);
    const double q = p_.viewpointAt(w).p_success;
    for (int k = 0; k < n; ++k) {
      const int v = excluded[k].second;
      const int obj = p_.objectOf(v);
      const double before = miss[obj];
      miss[obj] *= 1.0 - p_.viewpointAt(v).p_success;
      bound += (obj == own ? 1.0 - q : 1.0) * p_.objects[obj].reward * (before - miss[obj]);
      if (bound >= target) return c + excluded[k].first;
    }
    return kInf;
  }

  Value compute(std::uint64_t used, int pos, double rem) {
    if ((++computed_ & 1023) == 0) {
      if (cancelled(o_)) throw Aborted{"cancelled"};
      if (deadline_.timeUp()) throw Aborted{"time limit reached"};
    }
    const double home = pos == 0 ? 0.0 : p_.travel(pos, 0);
    Value best;
    if (rem >= home) {
      best.action = kHome;
      best.time = home;
    }
    Option options[kMaxViewpoints];
    int count = 0;
    double miss[kMaxViewpoints];
    // Every object's chance to be identified by its unused viewpoints, time aside.
    double miss_any[kMaxViewpoints];
    double total_any = 0.0;
    const std::uint64_t free_all = ~used & all_mask_;
    for (std::size_t i = 0; i < object_mask_.size(); ++i) {
      miss_any[i] = 1.0;
      for (std::uint64_t f = free_all & object_mask_[i]; f; f &= f - 1)
        miss_any[i] *= 1.0 - p_.viewpointAt(__builtin_ctzll(f) + 1).p_success;
      total_any += p_.objects[i].reward * (1.0 - miss_any[i]);
    }
    for (std::uint64_t free = free_all; free; free &= free - 1) {
      Option& opt = options[count++];
      const int w = __builtin_ctzll(free) + 1;
      opt.w = w;
      opt.c = cost(pos, w);
      opt.need = opt.c + back_[w];  // no branch gets home sooner
      const int own = p_.objectOf(w);
      const double r = p_.objects[own].reward, q = p_.viewpointAt(w).p_success;
      double own_miss = 1.0;
      for (std::uint64_t f = ~afterFailure(used, w) & object_mask_[own]; f; f &= f - 1)
        own_miss *= 1.0 - p_.viewpointAt(__builtin_ctzll(f) + 1).p_success;
      opt.bound_any = total_any - r * (1.0 - miss_any[own]) + q * r + (1.0 - q) * r * (1.0 - own_miss);
      opt.bound = -1.0;
      if (opt.need <= rem) {
        const BoundParts b = boundParts(used, w, rem - opt.c, miss, nullptr, nullptr);
        opt.bound = combine(w, b);
        opt.bound_next = opt.c + b.next;
      }
    }
    std::sort(options, options + count, [](const Option& a, const Option& b) { return a.bound > b.bound; });
    int chosen = -1;
    for (int k = 0; k < count; ++k) {
      Option& opt = options[k];
      if (opt.bound < 0) break;  // no way home from here on
      if (best.feasible() && opt.bound < best.reward - toleranceFor(best.reward)) {
        pruned_ += count - k;
        break;  // sorted: no later option's bound reaches the best either
      }
      const int w = opt.w;
      const double left = rem - opt.c;
      opt.evaluated = true;
      Value& v = opt.value;
      const Value s = value(afterSuccess(used, w), w, left);
      if (!s.feasible()) {
        v.hi = opt.c + s.hi;
        continue;
      }
      const Value f = value(afterFailure(used, w), w, left);
      if (!f.feasible()) {
        v.hi = opt.c + f.hi;
        continue;
      }
      const double q = p_.viewpointAt(w).p_success;
      v.action = w;
      v.lo = opt.c + std::max(s.lo, f.lo);
      v.hi = opt.c + std::min(s.hi, f.hi);
      v.reward = q * (p_.objects[p_.objectOf(w)].reward + s.reward) + (1.0 - q) * f.reward;
      v.time = opt.c + q * s.time + (1.0 - q) * f.time;
      if (!best.feasible() || lexBetter(v.reward, v.time, best.reward, best.time)) {
        best.action = w;
        best.reward = v.reward;
        best.time = v.time;
        chosen = k;
      }
    }
    // The interval of remaining time on which this answer holds. Values only grow with the
    // time left, so an option not chosen stays not better below `rem`: the lower end is the
    // chosen option's. Above `rem`, each other option may improve at its own interval's end, or
    // once its bound reaches the best (whichever is later).
    double lo = -kInf, hi = kInf;
    if (best.feasible()) {
      const double target = best.reward - toleranceFor(best.reward);
      if (chosen >= 0) {
        lo = options[chosen].value.lo;
        hi = options[chosen].value.hi;
      } else {
        lo = home;
      }
      if (rem < home && target <= 0.0) hi = std::min(hi, home);
      // Rivals by a cheap lower estimate of where they could matter; the exact point (the
      // bound's growth replayed) only for those that may end the interval.
      struct Rival {
        double estimate, own_hi;
        int k;
        bool exact;
      };
      Rival rivals[kMaxViewpoints];
      int n_rivals = 0;
      for (int k = 0; k < count; ++k) {
        const Option& opt = options[k];
        if (k == chosen || opt.bound_any < target) continue;
        const double own_hi = opt.evaluated ? opt.value.hi : (opt.need > rem ? opt.need : rem);
        const bool exact = opt.bound >= target;  // the bound matters no longer: own_hi is the point
        const double estimate = exact ? own_hi : std::max(own_hi, opt.need > rem ? opt.need : opt.bound_next);
        if (estimate < hi) rivals[n_rivals++] = {estimate, own_hi, k, exact};
      }
      std::sort(rivals, rivals + n_rivals, [](const Rival& a, const Rival& b) { return a.estimate < b.estimate; });
      for (int i = 0; i < n_rivals && rivals[i].estimate < hi; ++i) {
        const Rival& rv = rivals[i];
        const Option& opt = options[rv.k];
        hi = std::min(hi, rv.exact ? rv.own_hi : std::max(rv.own_hi, boundReaches(used, opt.w, opt.c, rem, target)));
      }
    } else {
      hi = home;
      for (int k = 0; k < count; ++k) {
        const Option& opt = options[k];
        hi = std::min(hi, opt.evaluated ? opt.value.hi : opt.need);
      }
    }
    // Sums in another order may land an ulp beside `rem`; the piece must contain it.
    best.lo = best.feasible() ? std::min(lo, rem) : -kInf;
    best.hi = hi > rem ? hi : std::nextafter(rem, kInf);
    return best;
  }

  const SearchProblem& p_;
  const SolveOptions& o_;
  int n_;
  std::size_t max_pieces_;
  bool memory_binds_;
  const Deadline deadline_;
  std::vector<double> cost_;     // t(u, w) + o_w
  std::vector<double> through_;  // lower bound: leave u, observe w, get home
  std::vector<double> back_;     // lower bound: leave w, get home
  std::vector<std::uint64_t> object_mask_;
  std::uint64_t all_mask_ = 0;
  StateTable table_;
  std::vector<Piece> pieces_;
  std::size_t computed_ = 0, hits_ = 0, pruned_ = 0;
};

// Unfolds the optimal decisions into a Policy; a sub-policy reached again with the same state,
// time left and time used (e.g. found vs out of looks) is shared.
class PolicyBuilder {
 public:
  PolicyBuilder(const SearchProblem& p, AdaptiveDp& dp, std::size_t max_nodes)
      : p_(p), dp_(dp), max_nodes_(max_nodes) {}

  int build(std::uint64_t used, int pos, double rem, double t) {
    const Value v = dp_.value(used, pos, rem);
    if (!v.feasible()) throw SolverError("adaptive: a chosen branch has no way home (a bug)");
    if (v.action == kHome) return -1;
    const Key key{used | (static_cast<std::uint64_t>(pos) << kPositionShift), rem, t};
    if (auto it = shared_.find(key); it != shared_.end()) return it->second;
    if (policy.nodes.size() >= max_nodes_ && dp_.memoryBinds()) throw Aborted{dp_.memoryLimitReason()};
    if (policy.nodes.size() >= max_nodes_)
      throw ProblemTooLarge("adaptive: the policy exceeds " + std::to_string(max_nodes_) + " nodes");
    const int w = v.action;
    const double arrival = t + p_.travel(pos, w);
    const double leave = arrival + p_.observeTime(w);
    const double left = rem - dp_.cost(pos, w);
    const int index = static_cast<int>(policy.nodes.size());
    policy.nodes.push_back({p_.objectOf(w), p_.viewpointIndexOf(w), arrival, -1, -1});
    const int s = build(dp_.afterSuccess(used, w), w, left, leave);
    const int f = build(dp_.afterFailure(used, w), w, left, leave);
    policy.nodes[index].on_success = s;
    policy.nodes[index].on_failure = f;
    shared_.emplace(key, index);
    return index;
  }

  Policy policy;

 private:
  struct Key {
    std::uint64_t state;
    double rem, t;
    bool operator==(const Key& o) const { return state == o.state && rem == o.rem && t == o.t; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      const std::hash<double> h;
      return std::hash<std::uint64_t>()(k.state) * 31 + h(k.rem) * 17 + h(k.t);
    }
  };
  const SearchProblem& p_;
  AdaptiveDp& dp_;
  std::size_t max_nodes_;
  std::unordered_map<Key, int, KeyHash> shared_;
};

}  // namespace

std::size_t adaptiveMemoryCap(std::size_t max_memory_mb) {
  const std::uint64_t bytes = static_cast<std::uint64_t>(max_memory_mb) << 20;
  const std::uint64_t fixed = kInitialSlots * kSlotBytes;
  return bytes > fixed ? static_cast<std::size_t>((bytes - fixed) / kBytesPerPiece) : 0;
}

SolveResult AdaptiveSolver::solve(const SearchProblem& problem, const SolveOptions& options) {
  validateOptions(options);
  if (options.max_looks < 1)
    throw InputError("max_looks: must be >= 1 (got " + std::to_string(options.max_looks) + ")");
  if (options.min_reward > 0)
    throw InputError("min_reward: the adaptive solver maximises the expected reward; it has no min-reward query");
  if (options.expected_time_constraint)
    throw InputError("expected_time_constraint: adaptive keeps every branch within the budget (adaptive-milp only)");
  if (problem.numViewpoints() > static_cast<std::size_t>(kMaxViewpoints))
    throw ProblemTooLarge("adaptive: at most " + std::to_string(kMaxViewpoints) + " viewpoints (the problem has " +
                          std::to_string(problem.numViewpoints()) + ")");
  const Deadline deadline(options.time_limit_s);  // the clock only: the cancel flag is read first, for its own message
  // Piece indices are 32-bit; the smaller of max_states and the memory cap wins.
  const std::size_t state_cap =
      std::min<std::size_t>(options.max_states ? options.max_states : kDefaultAdaptiveMaxStates,
                            std::numeric_limits<std::uint32_t>::max() - 1);
  const std::size_t memory_cap = adaptiveMemoryCap(options.max_memory_mb);
  const std::size_t max_pieces = std::min(state_cap, memory_cap);

  SolveResult r;
  r.solver = name();
  // The tolerance of fitsBudget, once, so that comparisons inside are exact.
  const double budget = options.budget + toleranceFor(options.budget);
  AdaptiveDp dp(problem, options, max_pieces, memory_cap < state_cap, deadline);
  double dp_reward = 0.0;
  bool memory_hit = false;
  try {
    if (cancelled(options)) throw Aborted{"cancelled"};
    const Value root = dp.value(0, 0, budget);
    PolicyBuilder builder(problem, dp, max_pieces);
    builder.policy.root = builder.build(0, 0, budget, 0.0);
    r.policy = std::make_shared<const Policy>(std::move(builder.policy));
    dp_reward = root.reward;
    r.status = SolveStatus::Optimal;
  } catch (const Aborted& a) {
    // The best policy known: the one-look plan of the heuristic, followed whatever happens.
    SolveOptions ho = options;
    ho.time_limit_s = std::clamp(0.1 * options.time_limit_s, 0.05, 1.0);
    ho.stop_on_stagnation = true;
    const SolveResult h = HeuristicSolver().solve(problem, ho);
    r.policy = std::make_shared<const Policy>(policyFromPlan(problem, h.plan));
    r.status = SolveStatus::Feasible;
    memory_hit = dp.memoryBinds() && a.why == dp.memoryLimitReason();
    r.message =
        "adaptive: " + a.why + " after " + std::to_string(dp.states()) +
        " states; returned the heuristic's one-look plan as a policy (every outcome follows it), not proven optimal";
  }

  const PolicyEvaluation ev = evaluatePolicy(problem, *r.policy, options.budget, options.max_looks);
  if (!ev.valid) throw SolverError("adaptive returned an invalid policy: " + ev.error);
  if (r.status == SolveStatus::Optimal && std::abs(ev.expected_reward - dp_reward) > 1e-6 * (1.0 + std::abs(dp_reward)))
    throw SolverError("adaptive: the policy's expected reward " + std::to_string(ev.expected_reward) +
                      " differs from the recursion's " + std::to_string(dp_reward));
  r.plan = allSuccessBranch(*r.policy);
  r.policy_summary = summarizePolicy(*r.policy, ev);
  r.stats["states"] = static_cast<double>(dp.states());
  r.stats["value_pieces"] = static_cast<double>(dp.pieces());
  r.stats["expansions"] = static_cast<double>(dp.computed());
  r.stats["memo_hits"] = static_cast<double>(dp.hits());
  r.stats["pruned_options"] = static_cast<double>(dp.pruned());
  r.stats["memory_mb"] = static_cast<double>(dp.bytes()) / (1024.0 * 1024.0);
  r.stats["memory_limit_mb"] = static_cast<double>(options.max_memory_mb);
  r.stats["memory_limit_hit"] = memory_hit ? 1.0 : 0.0;
  finishResult(problem, options, r);
  r.solve_time_s = deadline.elapsed();
  return r;
}

}  // namespace osp
