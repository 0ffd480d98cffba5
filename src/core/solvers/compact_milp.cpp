#include "object_search_planner/core/solvers/compact_milp.h"

#include <coin/OsiClpSolverInterface.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "core/solvers/arc_model.h"
#include "core/solvers/cbc_milp.h"
#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/solvers/insertion.h"

namespace osp {

double rewardGranularity(const SearchProblem& p) {
  // Rewards as integers in units of 1e-6; their gcd is the granularity, when they are exact.
  long long g = 0;
  for (int w = 1; w < static_cast<int>(p.numNodes()); ++w) {
    const double scaled = p.nodeReward(w) * 1e6;
    const double rounded = std::round(scaled);
    if (std::abs(scaled - rounded) > 1e-6 + 1e-12 * scaled || rounded > 1e15) return 0.0;
    g = std::gcd(g, static_cast<long long>(rounded));
  }
  return g > 0 ? static_cast<double>(g) * 1e-6 : 0.0;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The compact model's columns: y per viewpoint, x per arc between viewpoints of different
// objects and between the start and every viewpoint (arc_model.h).
using Layout = arc::Columns;

Layout makeLayout(const SearchProblem& p) {
  return arc::makeColumns(
      p.numNodes(), [](std::size_t) { return true; },
      [&](std::size_t u, std::size_t w) {
        return u == 0 || w == 0 || p.objectOf(static_cast<int>(u)) != p.objectOf(static_cast<int>(w));
      });
}

std::vector<double> startVector(const Layout& L, const std::vector<int>& nodes) {
  std::vector<double> s(L.cols, 0.0);
  int here = 0;
  for (int w : nodes) {
    s[L.y_col[w]] = 1.0;
    s[L.arc_col[here * L.n + w]] = 1.0;
    here = w;
  }
  if (!nodes.empty()) s[L.arc_col[here * L.n]] = 1.0;
  return s;
}

// Follows the arcs from the start; returns the visited nodes or, when the solution holds a
// subtour, the cuts that remove it.
std::vector<int> tourOf(const Layout& L, const std::vector<double>& sol, std::vector<SubtourCut>& cuts) {
  std::vector<double> y, x;
  cuts = arc::integerSubtourCuts(L, sol.data(), y, x);
  std::vector<int> nodes;
  if (!cuts.empty()) return nodes;
  int here = 0;
  for (std::size_t step = 0; step <= L.n; ++step) {
    int next = -1;
    for (std::size_t w = 0; w < L.n; ++w)
      if (x[here * L.n + w] > 0.5) next = static_cast<int>(w);
    if (next <= 0) break;
    nodes.push_back(next);
    here = next;
  }
  return nodes;
}

// One viewpoint per object; the budget; the reward (min_reward mode).
void addResourceRows(const SearchProblem& p, const SolveOptions& o, const Layout& L, arc::Rows& rows) {
  const std::size_t n = L.n;
  for (std::size_t i = 0; i < p.numObjects(); ++i) {
    std::vector<std::pair<int, double>> r;
    for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v)
      r.push_back({L.y_col[p.node(static_cast<int>(i), static_cast<int>(v))], 1.0});
    if (r.size() > 1) rows.add(r, -kInf, 1);
  }
  arc::Row reward;
  for (std::size_t v = 1; v < n; ++v) reward.push_back({L.y_col[v], p.nodeReward(static_cast<int>(v))});
  rows.add(arc::timeRow(
               L, [&](std::size_t v) { return p.observeTime(static_cast<int>(v)); },
               [&](int u, int w) { return p.travel(u, w); }),
           -kInf, o.budget + toleranceFor(o.budget));
  if (o.min_reward > 0) rows.add(reward, o.min_reward - toleranceFor(o.min_reward), kInf);
}

// Lexicographic by a weight that is exact for the reward granularity, when CBC can resolve it.
struct Objective {
  bool min_reward_mode = false;
  double granularity = 0.0;
  double weight = 0.0;
  bool weighted_ok = false;  // one weighted objective; otherwise the reward alone, then a second solve
  std::vector<double> coef;  // per column
};

Objective makeObjective(const SearchProblem& p, const SolveOptions& o, const Layout& L) {
  const std::size_t n = L.n;
  Objective obj;
  obj.granularity = rewardGranularity(p);
  obj.min_reward_mode = o.min_reward > 0;
  const double gran = obj.granularity;
  const double weight = obj.min_reward_mode ? 0.0 : (gran > 0 ? (o.budget + 1.0) / gran : 0.0);
  obj.weight = weight;
  // One weighted objective only while CBC can resolve it: integral coefficients (SOP files) up
  // to 1e9, else magnitudes up to 1e6. Real-valued p_success makes the granularity 1e-6 and the
  // weight ~1e8: CBC then never closes an absolute gap of 1e-9 (30 s on a 36-viewpoint office
  // problem) and Debian's CBC aborted in CbcModel::reducedCostFix on one such model. Those get
  // two solves instead: the reward first, then the fastest tour collecting it.
  bool integral = gran > 0 && std::abs(weight - std::round(weight)) < 1e-9;
  for (std::size_t w = 1; w < n && integral; ++w) {
    const double c = p.observeTime(static_cast<int>(w)) - weight * p.nodeReward(static_cast<int>(w));
    integral = std::abs(c - std::round(c)) < 1e-9 * std::max(1.0, std::abs(c));
  }
  for (std::size_t a = 0; a < L.arcs.size() && integral; ++a) {
    const double t = p.travel(L.arcs[a].first, L.arcs[a].second);
    integral = std::abs(t - std::round(t)) < 1e-9;
  }
  const double magnitude = weight * p.maxReward();
  obj.weighted_ok = obj.min_reward_mode || (gran > 0 && magnitude < (integral ? 1e9 : 1e6));
  obj.coef.assign(L.cols, 0.0);
  for (std::size_t v = 1; v < n; ++v) {
    const double o_v = p.observeTime(static_cast<int>(v)), r_v = p.nodeReward(static_cast<int>(v));
    obj.coef[L.y_col[v]] = obj.min_reward_mode ? o_v : (obj.weighted_ok ? o_v - weight * r_v : -r_v);
  }
  if (obj.weighted_ok || obj.min_reward_mode)
    for (std::size_t a = 0; a < L.arcs.size(); ++a)
      obj.coef[L.first_arc + static_cast<int>(a)] = p.travel(L.arcs[a].first, L.arcs[a].second);
  return obj;
}

void loadModel(const Layout& L, const arc::Rows& rows, const Objective& obj, OsiClpSolverInterface& model) {
  arc::load(rows, L.cols, obj.coef, model);
  for (int c = 0; c < L.cols; ++c) model.setInteger(c);
  nameColumns(model);
}

// The MIP start: the caller's plan, else the heuristic's (maximise mode), else greedy insertion
// up to min_reward; `ok` when it fits the budget (and reaches min_reward).
struct WarmStart {
  std::vector<int> nodes;
  bool ok = false;
};

WarmStart warmStart(const SearchProblem& p, const SolveOptions& o) {
  const bool min_reward_mode = o.min_reward > 0;
  WarmStart start;
  if (o.initial_plan) {
    start.nodes = nodesOfPlan(p, *o.initial_plan);
  } else if (!min_reward_mode) {
    SolveOptions ho = o;
    ho.time_limit_s = std::min(std::max(0.05, 0.1 * o.time_limit_s), 2.0);
    ho.stop_on_stagnation = true;
    start.nodes = nodesOfPlan(p, HeuristicSolver().solve(p, ho).plan);
  } else if (extendToReward(p, start.nodes, o.min_reward) && !fitsBudget(tourTime(p, start.nodes), o.budget)) {
    start.nodes.clear();
  }
  start.ok = fitsBudget(tourTime(p, start.nodes), o.budget) &&
             (!min_reward_mode || rewardReaches(tourReward(p, start.nodes), o.min_reward));
  return start;
}

struct CutLoop {
  CbcOutcome out;
  std::vector<int> tour;  // empty unless out has a solution without subtours
  int rounds = 0, added_rows = 0;
  int retried_without_start = 0;  // rounds whose CBC crashed with the MIP start, then ran without it
};

// CBC with the GSEC generator as lazy constraints; the cuts a solution slipped past become rows
// and CBC runs again, until a solution has no subtour, the time is up or `max_rounds` (> 0) ran.
// Each round gets the warm start as its MIP start until a CBC child crashes: that round runs
// again without it, and so do the later ones. On the office fixture
// (test/data/office_compact_milp_abort.yaml) the ninth round's CBC, given the start with 16 added
// rows, failed its CbcModel::reducedCostFix() assertion in 4 of 5 runs that got there; without
// the start (2 runs, 30 rounds) it never did. (The start only in the first round avoided it too, but made root-only
// rounds, -maxNodes 0, find subtour after subtour: 11-14 rounds where one or two did.) The start
// stays the answer's floor (solve()).
CutLoop solveWithLazyCuts(const Layout& L, const SolveOptions& o, const WarmStart& start, OsiClpSolverInterface& model,
                          const Deadline& deadline, int max_rounds) {
  arc::SubtourCutGenerator gsec(L, L.cols);
  CutLoop loop;
  bool use_start = start.ok;
  for (;;) {
    CbcSettings s;
    s.time_limit_s = std::max(0.05, deadline.secondsLeft());
    s.verbose = o.verbose;
    s.preprocess = false;  // the cut generator works on the original columns
    s.cut_generators.push_back({&gsec, "GSEC", true});
    s.cancel = o.cancel;
    s.fault = cbcFault(o);
    s.memory_limit_mb = o.max_memory_mb;
    s.extra_args = o.cbc_extra_args;
    if (use_start) s.start = startVector(L, start.nodes);
    loop.out = solveWithCbc(model, s);
    if (loop.out.crashed && use_start && !deadline.timeUp() && !cancelled(o)) {
      use_start = false;
      ++loop.retried_without_start;
      s.start.clear();
      s.time_limit_s = std::max(0.05, deadline.secondsLeft());
      loop.out = solveWithCbc(model, s);
    }
    ++loop.rounds;
    if (!loop.out.failure.empty()) break;
    if (loop.out.status != CbcOutcome::Status::Optimal && loop.out.status != CbcOutcome::Status::Feasible) break;
    std::vector<SubtourCut> cuts;
    loop.tour = tourOf(L, loop.out.x, cuts);
    if (cuts.empty()) break;
    loop.added_rows += arc::addSubtourRows(L, cuts, model);
    loop.tour.clear();
    if (deadline.timeUp() || (max_rounds > 0 && loop.rounds >= max_rounds)) {
      loop.out.status = CbcOutcome::Status::NoSolution;
      break;
    }
  }
  return loop;
}

// The result when CBC has no solution: the warm start (if any) and why.
void resultWithoutCbcSolution(const CutLoop& loop, const WarmStart& start, bool min_reward_mode, SolveResult& res,
                              std::vector<int>& tour) {
  const CbcOutcome& out = loop.out;
  if (!out.failure.empty()) {
    tour = start.ok ? start.nodes : std::vector<int>{};
    res.status = start.ok || !min_reward_mode ? SolveStatus::Feasible : SolveStatus::Infeasible;
    res.message = "compact-milp: " + out.failure + "; " +
                  (start.ok ? std::string("the plan is the heuristic's warm start, not proven optimal")
                            : std::string(min_reward_mode ? "no plan known" : "the plan is empty, not proven optimal"));
    res.stats["cbc_failed"] = 1;
  } else if (start.ok && !min_reward_mode) {
    tour = start.nodes;
    res.status = SolveStatus::Feasible;
    res.message = loop.rounds == 0
                      ? "compact-milp: time limit reached while building the model; the plan is the warm start, not "
                        "proven optimal"
                      : "compact-milp: time limit reached before CBC improved the warm start; not proven optimal";
  } else if (start.ok) {
    tour = start.nodes;
    res.status = SolveStatus::Feasible;
    res.message = "compact-milp: time limit reached; not proven fastest";
  } else {
    res.status = SolveStatus::Infeasible;
    res.message = out.status == CbcOutcome::Status::Infeasible
                      ? "no plan reaches min_reward within the budget"
                      : "compact-milp: time limit reached before any plan was found";
  }
}

// A reward bound from CBC's objective bound bb on time - weight * reward: it holds for every
// plan (the rows added are valid cuts), and time <= B, so reward <= (B - bb) / weight, rounded
// down to the reward granularity. Only a bb strictly below the incumbent's value is used: a run
// stopped before its root LP reports the incumbent's own value.
std::optional<double> rewardBoundFromCbc(const SearchProblem& p, const SolveOptions& o, const Objective& obj,
                                         const CbcOutcome& out, const std::vector<int>& tour) {
  if (!obj.weighted_ok || obj.weight <= 0 || !std::isfinite(out.best_bound) ||
      out.best_bound >= out.objective - toleranceFor(out.objective))
    return std::nullopt;
  const double raw = (o.budget + toleranceFor(o.budget) - out.best_bound) / obj.weight;
  return std::max(tourReward(p, tour), std::floor(raw / obj.granularity + 1e-6) * obj.granularity);
}

}  // namespace

SolveResult CompactMilpSolver::solve(const SearchProblem& p, const SolveOptions& o) {
  validateOptions(o);
  const Deadline deadline(o.time_limit_s);
  if (p.numNodes() > 1500)
    throw ProblemTooLarge("compact-milp: " + std::to_string(p.numNodes() - 1) +
                          " viewpoints need too many arc variables; use the heuristic");
  const bool min_reward_mode = o.min_reward > 0;
  // The warm start first: it is the answer when the model's build (seconds on large problems)
  // runs out of time. The time limit is checked between the build's stages.
  const WarmStart start = warmStart(p, o);
  const Layout L = makeLayout(p);
  Objective obj;
  OsiClpSolverInterface model;
  bool built = false;
  if (!deadline.timeUp()) {
    arc::Rows rows;
    arc::addDegreeRows(L, rows);
    if (!deadline.timeUp()) {
      addResourceRows(p, o, L, rows);
      obj = makeObjective(p, o, L);
      if (!deadline.timeUp()) {
        loadModel(L, rows, obj, model);
        built = !deadline.timeUp();
      }
    }
  }

  SolveResult res;
  res.solver = name();
  if (o.on_progress)
    o.on_progress(
        {"compact-milp (CBC)", deadline.elapsed(), start.ok ? tourReward(p, start.nodes) : 0.0, std::nullopt});
  CutLoop loop;
  if (built) loop = solveWithLazyCuts(L, o, start, model, deadline, settings_.max_cbc_rounds);
  const CbcOutcome& out = loop.out;
  res.stats["cbc_rounds"] = loop.rounds;
  if (loop.retried_without_start) res.stats["cbc_retried_without_start"] = loop.retried_without_start;
  res.stats["gsec_rows_added"] = loop.added_rows;
  res.stats["cbc_nodes"] = out.nodes;
  res.stats["arcs"] = static_cast<double>(L.arcs.size());
  std::vector<int> tour = loop.tour;
  const bool have = out.status == CbcOutcome::Status::Optimal || out.status == CbcOutcome::Status::Feasible;
  if (!have) {
    resultWithoutCbcSolution(loop, start, min_reward_mode, res, tour);
  } else {
    res.status = out.status == CbcOutcome::Status::Optimal ? SolveStatus::Optimal : SolveStatus::Feasible;
    if (!obj.weighted_ok && !min_reward_mode && res.status == SolveStatus::Optimal && tourReward(p, tour) > 0) {
      // Two solves: the reward is optimal; now the fastest tour collecting it.
      SolveOptions second = o;
      second.min_reward = tourReward(p, tour);
      second.time_limit_s = std::max(0.05, deadline.secondsLeft());
      second.initial_plan = planFromNodes(p, tour);
      const SolveResult fast = CompactMilpSolver().solve(p, second);
      if (fast.status != SolveStatus::Infeasible) tour = nodesOfPlan(p, fast.plan);
      if (fast.status != SolveStatus::Optimal) res.status = SolveStatus::Feasible;
    }
    // Later rounds run without the MIP start, so an unproven CBC plan may be worse than it.
    if (res.status == SolveStatus::Feasible && start.ok &&
        (min_reward_mode
             ? tourTime(p, start.nodes) < tourTime(p, tour)
             : lexBetter(tourReward(p, start.nodes), tourTime(p, start.nodes), tourReward(p, tour), tourTime(p, tour))))
      tour = start.nodes;
    if (res.status == SolveStatus::Feasible)
      res.message = "compact-milp: time limit reached; the plan is the best found, not proven optimal";
  }
  res.plan = planFromNodes(p, tour);
  if (!min_reward_mode && have) {
    if (res.status == SolveStatus::Optimal)
      res.bound = tourReward(p, tour);
    else if (const std::optional<double> b = rewardBoundFromCbc(p, o, obj, out, tour))
      res.bound = b;
  }
  res.solve_time_s = deadline.elapsed();
  finishResult(p, o, res);
  return res;
}

}  // namespace osp
