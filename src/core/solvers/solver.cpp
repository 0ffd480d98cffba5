#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/solvers/bounds.h"

#include <sys/prctl.h>

#include <cmath>
#include <csignal>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/isolation.h"
#include "object_search_planner/core/solvers/milp.h"
#include "object_search_planner/core/solvers/compact_milp.h"
#include "object_search_planner/core/solvers/dmdp_milp.h"
#include "object_search_planner/core/solvers/dp.h"
#include "object_search_planner/core/solvers/heuristic.h"
#include "object_search_planner/core/stochastic/adaptive.h"
#include "object_search_planner/core/stochastic/adaptive_milp.h"

namespace osp {

std::string toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::Optimal: return "optimal";
    case SolveStatus::Feasible: return "feasible";
    case SolveStatus::Infeasible: return "infeasible";
  }
  return "unknown";
}

namespace {

// Picks by size: a DP probe of a few thousand labels (small problems end here), then the
// heuristic (an incumbent in a fraction of the time), then the exact DP
// seeded with it while its state space fits, then the compact MILP while the arc model is
// small, else the heuristic's plan. Says what it chose in SolveResult::auto_choice.
constexpr std::size_t kAutoMaxMilpNodes = 400;  // arc model: ~N^2 binaries
// Before the heuristic, the DP alone up to this many labels (about a millisecond), within a
// small share of the time limit: it proves most small problems outright.
constexpr std::size_t kAutoDpProbeLabels = 20000;
constexpr double kAutoDpProbeShare = 0.05;
constexpr double kAutoDpProbeSeconds = 0.05;
// Share of the time limit an unproven result spends on the bound stage (lpBoundFor): the object
// LP converged in 0.1-6 s on 20-100-object missions, 22-60 s on 200; the viewpoint model's LP
// needs 6-12 s at 50 x 4-8 (bench/README.bound.md); a round stopped early still bounds. Beyond
// dp and compact-milp (the bound before the heuristic) only the object LP runs: the stronger
// models did not finish a first LP in 18 s at 100 x 4-12, and the heuristic keeps 80%.
constexpr double kAutoBoundShare = 0.3;
constexpr double kAutoLargeBoundShare = 0.2;
// Above this many objects the LP (one arc column per object pair) does not converge within any
// share of a planning timeout (22-26 s at 200 objects), and its time is better the heuristic's.
constexpr std::size_t kAutoMaxLpObjects = 300;

// The bound runs CLP in a child process (core/isolation.h): a CLP assert or an LP that does not
// look at the clock (1000+ objects) ends the child, never the caller or the deadline. First
// lpRewardBound's LP over the objects (0.1-0.4 s up to 100 objects), then, in the time left, the
// LP of the strongest model of objectRewardBound whose columns fit (bench/README.bound.md: at
// 50 x 8 the viewpoint model's LP bound is 10% above the heuristic's reward in 12 s, the
// object LP's 26%). CBC's branch-and-cut over those models is not used here: on 20k+ columns its
// root does not look at the clock (killed at its limit, 20 x 8 and larger).
constexpr std::size_t kAutoMaxViewpointPairs = 200000;  // Viewpoints: ~one column per viewpoint pair
constexpr std::size_t kAutoMaxArcEndColumns = 300000;   // ArcEnds: ~2 x viewpoints x objects
std::optional<ObjectBoundModel> strongBoundModel(const SearchProblem& p) {
  const std::size_t v = p.numViewpoints();
  if (v * v <= kAutoMaxViewpointPairs) return ObjectBoundModel::Viewpoints;
  if (2 * v * (p.numObjects() + 1) <= kAutoMaxArcEndColumns) return ObjectBoundModel::ArcEnds;
  return std::nullopt;
}

struct AutoBound : LpBound {
  ObjectBoundModel model = ObjectBoundModel::Objects;  // the model whose LP gave the value
};

// An LpBound across a process boundary (the bound stage's children).
void encodeLpBound(const std::optional<LpBound>& b, ByteWriter& w) {
  w.put<char>(b.has_value());
  if (b) w.put(b->value), w.put(b->cut_rounds), w.put(b->cuts), w.put<char>(b->converged);
}

// Throws std::runtime_error on a short payload.
std::optional<LpBound> decodeLpBound(ByteReader& r) {
  if (!r.get<char>()) return std::nullopt;
  LpBound b;
  b.value = r.get<double>();
  b.cut_rounds = r.get<int>();
  b.cuts = r.get<int>();
  b.converged = r.get<char>() != 0;
  return b;
}

std::optional<LpBound> decodeLpBound(const std::string& payload) {
  try {
    ByteReader r(payload);
    return decodeLpBound(r);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<AutoBound> lpBoundFor(const SearchProblem& p, const SolveOptions& o, double seconds, bool strong_models) {
  if (o.min_reward > 0 || seconds < 0.05 || cancelled(o) || p.numObjects() > kAutoMaxLpObjects) return std::nullopt;
  constexpr double kGrace = 0.2;
  const IsolatedRun run = runIsolated(
      [&] {
        const Deadline deadline(seconds);
        ByteWriter w;
        // 0.1 s of the grace for the answer's way back (the LP stops between rounds).
        std::optional<LpBound> b = lpRewardBound(p, o.budget, std::max(0.05, seconds - 0.1));
        char which = static_cast<char>(ObjectBoundModel::Objects);
        const std::optional<ObjectBoundModel> model = strong_models ? strongBoundModel(p) : std::nullopt;
        if (model && deadline.secondsLeft() > 0.3) {
          ObjectBoundSettings s;
          s.model = *model;
          s.branch_and_cut = false;
          // Its own child, killed before ours: its model's build does not look at the clock, and
          // the object LP's value must come back whatever happens to it.
          const double strong_s = deadline.secondsLeft() - 0.1;
          const IsolatedRun strong = runIsolated(
              [&] {
                // Dies with the bound stage's child (killed at its deadline or on cancel).
                ::prctl(PR_SET_PDEATHSIG, SIGKILL);
                ByteWriter sw;
                encodeLpBound(objectRewardBound(p, o.budget, strong_s, s), sw);
                return sw.take();
              },
              strong_s + 0.05, nullptr, o.max_memory_mb);
          if (strong.ok() && strong_s > 0)
            if (const std::optional<LpBound> sb = decodeLpBound(strong.payload); sb && (!b || sb->value < b->value))
              b = sb, which = static_cast<char>(*model);
        }
        encodeLpBound(b, w);
        w.put(which);
        return w.take();
      },
      seconds + kGrace, o.cancel, o.max_memory_mb);
  if (!run.ok()) return std::nullopt;
  try {
    ByteReader r(run.payload);
    const std::optional<LpBound> b = decodeLpBound(r);
    if (!b) return std::nullopt;
    AutoBound a;
    static_cast<LpBound&>(a) = *b;
    a.model = static_cast<ObjectBoundModel>(r.get<char>());
    return a;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Tightens an unproven result's bound with an LP bound.
void tightenWithLpBound(const std::optional<AutoBound>& lp, SolveResult& r) {
  if (r.status != SolveStatus::Feasible || !lp) return;
  r.stats["lp_bound"] = lp->value;
  r.stats["lp_bound_cuts"] = lp->cuts;
  r.stats["lp_bound_converged"] = lp->converged;
  r.stats["lp_bound_model"] = static_cast<double>(lp->model);  // 0 objects, 1 arc ends, 2 viewpoints
  const double value = std::max(lp->value, r.reward);
  r.bound = r.bound ? std::min(*r.bound, value) : value;
}

class AutoSolver : public Solver {
 public:
  std::string name() const override { return "auto"; }
  SolveResult solve(const SearchProblem& p, const SolveOptions& o) override {
    validateOptions(o);
    const Deadline deadline(o.time_limit_s);
    auto stage = [&](const std::string& name, double reward, std::optional<double> bound = std::nullopt) {
      if (o.on_progress) o.on_progress({name, deadline.elapsed(), reward, bound});
    };
    const bool exact_possible = p.numObjects() <= 64 || p.numNodes() <= kAutoMaxMilpNodes;
    const double bound_time = kAutoBoundShare * o.time_limit_s;
    if (!exact_possible) {
      // The LP bound first: it stops within its share, and the heuristic uses all that is left.
      stage("lp-bound", 0.0);
      const std::optional<AutoBound> lp = lpBoundFor(p, o, kAutoLargeBoundShare * o.time_limit_s, false);
      stage("heuristic", 0.0, lp ? std::optional<double>(lp->value) : std::nullopt);
      SolveOptions ho = o;
      ho.time_limit_s = std::max(0.05, deadline.secondsLeft());
      SolveResult h = HeuristicSolver().solve(p, ho);
      tightenWithLpBound(lp, h);
      h.auto_choice = "heuristic (" + std::to_string(p.numObjects()) + " objects, " +
                      std::to_string(p.numViewpoints()) + " viewpoints: beyond dp and compact-milp) and the LP bound";
      h.solve_time_s = deadline.elapsed();
      return h;
    }
    if (p.numObjects() <= 64) {
      // Small problems: the DP alone proves them in well under a millisecond, where the
      // heuristic's stagnation test alone takes thousands of iterations (every replan paid it).
      SolveOptions po = o;
      po.max_states = o.max_states ? std::min(o.max_states, kAutoDpProbeLabels) : kAutoDpProbeLabels;
      po.time_limit_s = std::min(kAutoDpProbeShare * o.time_limit_s, kAutoDpProbeSeconds);
      try {
        SolveResult r = DpSolver().solve(p, po);
        if (r.status != SolveStatus::Feasible) {
          r.auto_choice = "dp (" + std::to_string(static_cast<long long>(r.stats["labels"])) +
                          " labels: proven before any heuristic)";
          r.solve_time_s = deadline.elapsed();
          return r;
        }
      } catch (const ProblemTooLarge&) {
        // more labels than the probe's: the heuristic's incumbent first, as below
      }
    }
    SolveOptions ho = o;
    ho.time_limit_s = std::min(std::max(0.1, 0.1 * o.time_limit_s), 5.0);
    ho.stop_on_stagnation = true;
    stage("heuristic", 0.0);
    SolveResult h = HeuristicSolver().solve(p, ho);
    std::string why =
        "heuristic incumbent " + std::to_string(h.reward) + " in " + std::to_string(h.solve_time_s) + " s";
    SolveOptions eo = o;
    if (h.status != SolveStatus::Infeasible) eo.initial_plan = h.plan;
    auto finish = [&](SolveResult r, const std::string& choice) {
      r.auto_choice = choice + " (" + why + ")";
      r.solve_time_s = deadline.elapsed();
      return r;
    };
    if (cancelled(o)) {
      h.message = "auto: cancelled after the heuristic incumbent; not proven optimal";
      return finish(h, "heuristic (cancelled)");
    }
    bool dp_ran_out = false;
    if (p.numObjects() <= 64) {
      stage("dp", h.reward, h.bound);
      // The LP bound's share stays in reserve: a DP that runs out the clock (50 x 12 missions,
      // once the incumbent is good enough to keep it under its label cap) left none for it.
      eo.time_limit_s = std::max(0.05, deadline.secondsLeft() - bound_time);
      try {
        SolveResult r = DpSolver().solve(p, eo);
        if (r.status != SolveStatus::Feasible) return finish(r, "dp");
        if (r.stats.count("memory_limit_hit") && r.stats.at("memory_limit_hit") > 0) {
          why += "; dp stopped at the memory limit (max_memory_mb = " + std::to_string(o.max_memory_mb) + ")";
        } else {
          why += "; dp hit the time limit";
          dp_ran_out = true;
        }
        if (lexBetter(r.reward, r.mission_time, h.reward, h.mission_time)) h = r;
      } catch (const ProblemTooLarge& e) {
        why += std::string("; dp refused: ") + e.what();
      }
    } else {
      why += "; dp needs <= 64 objects";
    }
    // Nothing proven yet: the LP bound next (0.01-0.3 s up to 50 objects), within its share and
    // half of what is left (all of it after a DP that used its time); compact-milp or the
    // heuristic get the rest.
    const double left = deadline.secondsLeft();
    stage("lp-bound", h.reward, h.bound);
    const double lp_seconds = dp_ran_out ? left : std::min(bound_time, 0.5 * left);
    const std::optional<AutoBound> lp = lpBoundFor(p, o, lp_seconds, true);
    if (lp) stage("lp-bound", h.reward, std::max(lp->value, h.reward));
    if (p.numNodes() <= kAutoMaxMilpNodes && deadline.secondsLeft() > 0.5 && !cancelled(o)) {
      stage("compact-milp", h.reward, lp ? std::optional<double>(std::max(lp->value, h.reward)) : h.bound);
      eo.time_limit_s = deadline.secondsLeft();
      SolveResult r = CompactMilpSolver().solve(p, eo);
      tightenWithLpBound(lp, r);
      r.stats["lp_bound_seconds"] = lp_seconds;
      return finish(r, "compact-milp");
    }
    // No exact method fits: the rest of the time goes to the heuristic, from its incumbent.
    if (deadline.secondsLeft() > 0.2 && !cancelled(o)) {
      stage("heuristic", h.reward, lp ? std::optional<double>(std::max(lp->value, h.reward)) : h.bound);
      SolveOptions rest = eo;
      rest.time_limit_s = deadline.secondsLeft();
      rest.stop_on_stagnation = false;
      SolveResult r = HeuristicSolver().solve(p, rest);
      if (!lexBetter(h.reward, h.mission_time, r.reward, r.mission_time)) h = r;
    }
    tightenWithLpBound(lp, h);
    h.stats["lp_bound_seconds"] = lp_seconds;  // what the bound stage was given
    return finish(h, "heuristic");
  }
};

// The one list of solvers: adding one is its own files plus one line here.
struct SolverEntry {
  const char* name;
  const char* description;  // one line, for --help and error messages
  std::unique_ptr<Solver> (*make)();
};

template <class S>
std::unique_ptr<Solver> make() {
  return std::make_unique<S>();
}

const SolverEntry kSolvers[] = {
    {"auto", "picks by size: heuristic incumbent, then dp, compact-milp or the heuristic", make<AutoSolver>},
    {"dp", "exact label-setting DP over the DMDP (at most 64 objects)", make<DpSolver>},
    {"compact-milp", "exact arc MILP with lazy subtour cuts (CBC)", make<CompactMilpSolver>},
    {"heuristic", "anytime variable neighbourhood search", make<HeuristicSolver>},
    {"dmdp-milp", "the paper's Alg. 1: iterated MILP.7 over the DMDP (CBC)", make<DmdpMilpSolver>},
    {"dmdp-lp", "diagnostic: the LP relaxation of MILP.7; its plan follows the most probable actions",
     make<DmdpLpSolver>},
    {"adaptive", "stochastic identification: the exact optimal policy that may look again (DP over the history)",
     make<AdaptiveSolver>},
    {"adaptive-milp",
     "stochastic identification: the paper's CMDP over the history MDP as a MILP (CBC), small instances",
     make<AdaptiveMilpSolver>},
};

}  // namespace

std::vector<std::string> solverNames() {
  std::vector<std::string> names;
  for (const SolverEntry& e : kSolvers) names.push_back(e.name);
  return names;
}

std::string solverDescription(const std::string& name) {
  for (const SolverEntry& e : kSolvers)
    if (name == e.name) return e.description;
  return "";
}

std::unique_ptr<Solver> makeSolver(const std::string& name) {
  for (const SolverEntry& e : kSolvers)
    if (name == e.name) return e.make();
  std::string known;
  for (const auto& n : solverNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("solver: unknown solver '" + name + "' (known: " + known + ")");
}

void validateOptions(const SolveOptions& o) {
  if (!std::isfinite(o.budget) || o.budget < 0) throw InputError("budget: must be a finite number >= 0");
  if (!std::isfinite(o.min_reward) || o.min_reward < 0) throw InputError("min_reward: must be a finite number >= 0");
  if (!std::isfinite(o.time_limit_s) || !(o.time_limit_s > 0))
    throw InputError("time_limit: must be a finite number > 0");
  if (o.max_memory_mb < 1 || o.max_memory_mb > (std::size_t{1} << 30))
    throw InputError("max_memory_mb: must be between 1 and 2^30 MiB");
  if (o.time_limit_s > kMaxTimeLimitS)
    throw InputError("time_limit: must be at most 1e6 s (got " + std::to_string(o.time_limit_s) + ")");
  cbcFault(o);  // throws for an unknown fault name
}

void finishResult(const SearchProblem& p, const SolveOptions& o, SolveResult& r) {
  const PlanEvaluation ev = evaluatePlan(p, r.plan);
  if (!ev.valid) throw SolverError(r.solver + " returned an invalid plan: " + ev.error);
  r.reward = ev.reward;
  r.mission_time = ev.mission_time;
  if (r.status == SolveStatus::Infeasible) return;
  if (!fitsBudget(ev.mission_time, o.budget)) throw SolverError(r.solver + " returned a plan over the budget");
  if (o.min_reward > 0 && !rewardReaches(ev.reward, o.min_reward))
    throw SolverError(r.solver + " returned a plan below min_reward");
  // Every solver reports at least the knapsack bound (a heuristic would otherwise report none);
  // a proven optimum's bound is its reward already.
  if (o.min_reward <= 0 && !(r.status == SolveStatus::Optimal && r.bound)) {
    const double knapsack = std::max(knapsackRewardBound(p, o.budget), r.reward);
    r.bound = r.bound ? std::min(*r.bound, knapsack) : knapsack;
  }
}

}  // namespace osp
