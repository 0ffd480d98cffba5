#include "object_search_planner/core/iterative.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/solvers/dmdp_milp.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/insertion.h"

namespace osp {

std::vector<std::string> iterativeStrategies() { return {"ascending", "descending", "bisect", "direct"}; }

namespace {

std::vector<double> dedupe(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x > out.back() + toleranceFor(out.back())) out.push_back(x);
  return out;
}

using Clock = std::chrono::steady_clock;

}  // namespace

std::vector<double> achievableRewardLevels(const SearchProblem& p, std::size_t cap) {
  std::vector<double> levels{0.0};
  for (const auto& obj : p.objects) {
    std::vector<double> next = levels;
    for (const auto& v : obj.viewpoints)
      for (double l : levels) next.push_back(l + obj.reward * v.p_success);
    levels = dedupe(std::move(next));
    if (levels.size() > cap)
      throw ProblemTooLarge("dmdp-milp: more than " + std::to_string(cap) + " distinct reward levels for Alg. 1");
  }
  return levels;
}

namespace {

class IterativeMilp {
 public:
  IterativeMilp(const SearchProblem& p, const SolveOptions& o, const IterativeLimits& limits)
      : p_(p), o_(o), limits_(limits), milp_(p, o.max_states, o.max_memory_mb), deadline_(Deadline::of(o)) {
    milp_.setRunControls(o.cancel, cbcFault(o), o.cbc_extra_args);
  }

  SolveResult run() {
    res_.solver = "dmdp-milp";
    res_.strategy = o_.strategy.empty() ? "ascending" : o_.strategy;
    res_.stats["states"] = static_cast<double>(milp_.dmdp().states().size());
    res_.stats["state_actions"] = static_cast<double>(milp_.dmdp().actions().size());
    if (o_.min_reward > 0) {
      minRewardQuery();
    } else {
      const std::vector<double> all = achievableRewardLevels(p_);
      // Only levels that the objects reachable on their own within the budget can add up to.
      const double reachable = reachableReward();
      for (double l : all)
        if (l > 0 && l <= reachable + toleranceFor(reachable)) levels_.push_back(l);
      if (res_.strategy == "ascending")
        ascending();
      else if (res_.strategy == "descending")
        descending();
      else if (res_.strategy == "bisect")
        bisect();
      else if (res_.strategy == "direct")
        direct();
      else
        throw InputError("strategy: unknown strategy '" + res_.strategy + "' (ascending, descending, bisect, direct)");
      if (!proven_) keepFallbacks();
      res_.plan = planFromNodes(p_, best_);
      res_.status = proven_ ? SolveStatus::Optimal : SolveStatus::Feasible;
      if (proven_)
        res_.bound = tourReward(p_, best_);
      else if (res_.message.empty())
        res_.message = "dmdp-milp: time limit reached; the plan is the best found, not proven optimal";
    }
    if (!failure_.empty()) {
      res_.message = "dmdp-milp: " + failure_ + "; the plan is the best found before it, not proven optimal";
      if (res_.status == SolveStatus::Optimal) res_.status = SolveStatus::Feasible;
      res_.bound.reset();
    }
    res_.stats["milps"] = static_cast<double>(res_.iterations.size());
    return res_;
  }

 private:
  std::string failure_;  // set when a CBC child crashed, hung or was cancelled
  bool outOfWork() const {
    return deadline_.expired() || !failure_.empty() ||
           (limits_.max_milps > 0 && res_.iterations.size() >= limits_.max_milps);
  }

  // One MILP.7 solve at R_min = level, recorded as an Alg. 1 iteration.
  DmdpMilp::Solution solveAt(double level, const std::vector<int>* start) {
    milp_.setMinReward(level);
    DmdpMilp::Solution sol = milp_.solve(std::max(0.05, deadline_.secondsLeft()), start, o_.verbose);
    if (!sol.failure.empty()) failure_ = sol.failure;  // CBC's child crashed: no more MILPs
    if (o_.on_progress && hasPlan(sol))
      o_.on_progress({"dmdp-milp", deadline_.elapsed(), evaluatePlan(p_, sol.plan).reward, std::nullopt});
    IterationRecord it;
    it.min_reward = level;
    it.solved = sol.status != MilpStatus::NoSolution;  // a limit, cancel or fault stopped it
    it.solve_time_s = sol.seconds;
    it.mission_time = evaluatePlan(p_, sol.plan).mission_time;
    it.status = sol.status == MilpStatus::Optimal    ? SolveStatus::Optimal
                : sol.status == MilpStatus::Feasible ? SolveStatus::Feasible
                                                     : SolveStatus::Infeasible;
    res_.iterations.push_back(it);
    return sol;
  }

  static bool hasPlan(const DmdpMilp::Solution& s) {
    return s.status == MilpStatus::Optimal || s.status == MilpStatus::Feasible;
  }

  double reachableReward() const {
    const std::vector<double> d = shortestPathClosure(p_);
    const std::size_t n = p_.numNodes();
    double total = 0.0;
    for (std::size_t j = 0; j < p_.numObjects(); ++j) {
      double best = 0.0;
      for (std::size_t v = 0; v < p_.objects[j].viewpoints.size(); ++v) {
        const int w = p_.node(static_cast<int>(j), static_cast<int>(v));
        if (fitsBudget(d[w] + d[w * n], o_.budget)) best = std::max(best, p_.nodeReward(w));
      }
      total += best;
    }
    return total;
  }

  // Index of the first level above `reward` (levels reached by a plan need no MILP of their own).
  std::size_t firstLevelAbove(double reward) const {
    std::size_t i = 0;
    while (i < levels_.size() && levels_[i] <= reward + toleranceFor(reward)) ++i;
    return i;
  }

  // Offers a plan that fits the budget as the incumbent: kept only if lexicographically better
  // (more reward, or as much and faster), so no iteration can lose a better plan found earlier.
  void accept(const DmdpMilp::Solution& s) {
    std::vector<int> nodes = nodesOfPlan(p_, s.plan);
    const double r = tourReward(p_, nodes), t = tourTime(p_, nodes);
    if (!lexBetter(r, t, tourReward(p_, best_), tourTime(p_, best_))) return;
    best_ = std::move(nodes);
    best_exact_ = s.status == MilpStatus::Optimal;
  }

  // A search stopped early (time or work limit) still returns at least the greedy-insertion
  // plan and the caller's initial plan when they beat every plan the MILPs found.
  void keepFallbacks() {
    std::vector<std::vector<int>> candidates{greedyInsertion(p_, o_.budget)};
    if (o_.initial_plan) {
      const PlanEvaluation ev = evaluatePlan(p_, *o_.initial_plan);
      if (ev.valid && fitsBudget(ev.mission_time, o_.budget)) candidates.push_back(nodesOfPlan(p_, *o_.initial_plan));
    }
    for (auto& c : candidates)
      if (fitsBudget(tourTime(p_, c), o_.budget) &&
          lexBetter(tourReward(p_, c), tourTime(p_, c), tourReward(p_, best_), tourTime(p_, best_))) {
        best_ = std::move(c);
        best_exact_ = false;
        res_.message =
            "dmdp-milp: stopped before the MILPs beat the greedy-insertion or initial plan; not proven optimal";
      }
  }

  void ascending() {
    bool complete = true;
    for (std::size_t i = 0; i < levels_.size();) {
      if (outOfWork()) {
        complete = false;
        break;
      }
      // Warm start: the last plan extended by cheapest insertions until it reaches the level.
      std::vector<int> start = best_;
      const bool have_start = extendToReward(p_, start, levels_[i]);
      const DmdpMilp::Solution s = solveAt(levels_[i], have_start ? &start : nullptr);
      if (s.status == MilpStatus::Infeasible) break;
      if (!hasPlan(s)) {
        complete = false;
        break;
      }
      const double t = evaluatePlan(p_, s.plan).mission_time;
      if (!fitsBudget(t, o_.budget)) {
        complete = s.status == MilpStatus::Optimal;  // a faster plan might exist otherwise
        break;
      }
      accept(s);
      i = firstLevelAbove(evaluatePlan(p_, s.plan).reward);
    }
    proven_ = complete && best_exact_;
  }

  // Descending and bisection share one search over the level indices (1-based; index i means
  // levels_[i - 1]). Invariant: levels 1..lo are reached by the incumbent (lo = 0: the empty
  // plan) and level hi is not reachable within the budget (hi = levels + 1: past the end); the
  // fastest time grows with R_min, so the answer is level lo once hi = lo + 1.
  //   descending (gallop): probes hi - 1, hi - 2, hi - 4, ... below the last level that did not
  //     fit, so it starts at the top as Alg. 1 read downwards does, but never walks every level;
  //     once a plan fits, bisection closes the gap (about 2 log2(m) MILPs for an optimum m levels
  //     below the top instead of m).
  //   bisect: the midpoint each time.
  // A plan that fits and collects R proves every level up to R (lo jumps past them).
  void levelSearch(bool gallop) {
    bool complete = true;
    std::size_t lo = 0, hi = levels_.size() + 1;
    std::size_t step = 1;
    std::vector<std::vector<int>> over_budget;  // plans seen, all with reward >= their level
    while (hi - lo > 1) {
      if (outOfWork()) {
        complete = false;
        break;
      }
      std::size_t mid = (lo + hi) / 2;
      if (gallop && lo == 0) {
        mid = hi > step + 1 ? hi - step : 1;
        step *= 2;
      }
      const double level = levels_[mid - 1];
      // Warm start: the fastest known plan reaching the level (a plan of a higher level is
      // feasible for MILP.7 at this one, which has no budget row), else the incumbent extended.
      std::vector<int> start;
      bool have_start = false;
      for (const auto& plan : over_budget)
        if (rewardReaches(tourReward(p_, plan), level) && (!have_start || tourTime(p_, plan) < tourTime(p_, start))) {
          start = plan;
          have_start = true;
        }
      if (!have_start) {
        start = best_;
        have_start = extendToReward(p_, start, level);
      }
      const DmdpMilp::Solution s = solveAt(level, have_start ? &start : nullptr);
      if (s.status == MilpStatus::Infeasible) {
        hi = mid;
        continue;
      }
      if (!hasPlan(s)) {
        complete = false;
        hi = mid;
        continue;
      }
      const PlanEvaluation ev = evaluatePlan(p_, s.plan);
      if (fitsBudget(ev.mission_time, o_.budget)) {
        accept(s);
        lo = std::max(mid, firstLevelAbove(ev.reward));  // levels 1..lo are reached
        if (lo >= hi) {                                  // only when an unproven (time-limited) MILP set hi
          complete = false;
          break;
        }
      } else {
        if (s.status != MilpStatus::Optimal) complete = false;
        over_budget.push_back(nodesOfPlan(p_, s.plan));
        hi = mid;
      }
    }
    proven_ = complete && best_exact_;
  }

  void descending() { levelSearch(true); }
  void bisect() { levelSearch(false); }

  void direct() {
    milp_.setBudgetRow(o_.budget);
    milp_.setMinReward(0.0);
    // Rewards of two plans differ by at least the smallest gap between levels, so a weight M
    // with M * gap > budget makes "time - M * reward" lexicographic. Use it while the scale stays
    // numerically safe for CBC's tolerances; otherwise solve twice.
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < levels_.size(); ++i) gap = std::min(gap, levels_[i] - (i ? levels_[i - 1] : 0.0));
    const double top = levels_.empty() ? 0.0 : levels_.back();
    const double weight = levels_.empty() ? 0.0 : (o_.budget + 1.0) / gap;
    const std::vector<int> start = greedyInsertion(p_, o_.budget);
    DmdpMilp::Solution s;
    if (weight * top < 1e7) {
      milp_.setObjectiveWeights(1.0, weight);
      s = solveAt(0.0, &start);
      res_.message = "";
    } else {
      milp_.setObjectiveWeights(0.0, 1.0);
      const DmdpMilp::Solution most = solveAt(0.0, &start);
      if (!hasPlan(most)) {
        proven_ = false;
        return;
      }
      accept(most);  // fits (budget row); kept should the second MILP find nothing in time
      if (outOfWork()) {
        proven_ = false;
        return;
      }
      milp_.setObjectiveWeights(1.0, 0.0);
      const std::vector<int> best_reward = nodesOfPlan(p_, most.plan);
      s = solveAt(tourReward(p_, best_reward), &best_reward);
      if (most.status != MilpStatus::Optimal) s.status = MilpStatus::Feasible;
    }
    milp_.setObjectiveWeights(1.0, 0.0);
    if (hasPlan(s)) accept(s);
    proven_ = s.status == MilpStatus::Optimal;
  }

  // The CMDP query: the fastest plan with reward >= min_reward, infeasible if over the budget.
  void minRewardQuery() {
    std::vector<int> start;
    const bool have_start = extendToReward(p_, start, o_.min_reward);
    const DmdpMilp::Solution s = solveAt(o_.min_reward, have_start ? &start : nullptr);
    res_.status = SolveStatus::Infeasible;
    if (!hasPlan(s)) {
      res_.message = s.status == MilpStatus::Infeasible
                         ? "no plan reaches min_reward"
                         : "dmdp-milp: time limit reached before any plan reaching min_reward was found";
      return;
    }
    const double t = evaluatePlan(p_, s.plan).mission_time;
    if (!fitsBudget(t, o_.budget)) {
      res_.message = s.status == MilpStatus::Optimal
                         ? "the fastest plan reaching min_reward needs more than the budget"
                         : "dmdp-milp: time limit reached; no plan reaching min_reward within the budget was found";
      return;
    }
    res_.plan = s.plan;
    res_.status = s.status == MilpStatus::Optimal ? SolveStatus::Optimal : SolveStatus::Feasible;
    if (res_.status == SolveStatus::Feasible) res_.message = "dmdp-milp: time limit reached; not proven fastest";
  }

  const SearchProblem& p_;
  const SolveOptions& o_;
  const IterativeLimits limits_;
  DmdpMilp milp_;
  const Deadline deadline_;
  SolveResult res_;
  std::vector<double> levels_;
  std::vector<int> best_;   // incumbent within the budget (starts as the empty plan)
  bool best_exact_ = true;  // the incumbent is the proven-fastest plan of its level
  bool proven_ = false;
};

}  // namespace

SolveResult solveIterativeMilp(const SearchProblem& problem, const SolveOptions& options) {
  return solveIterativeMilp(problem, options, IterativeLimits{});
}

SolveResult solveIterativeMilp(const SearchProblem& problem, const SolveOptions& options,
                               const IterativeLimits& limits) {
  const auto t0 = Clock::now();
  SolveResult r = IterativeMilp(problem, options, limits).run();
  r.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace osp
