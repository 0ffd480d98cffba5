#include "object_search_planner/core/stochastic/online_policies.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "object_search_planner/core/errors.h"

namespace osp {

MissionState MissionState::start(const SearchProblem& p) {
  MissionState s;
  s.identified.assign(p.numObjects(), 0);
  s.used.assign(p.numNodes(), 0);
  s.looks.assign(p.numObjects(), 0);
  return s;
}

void closeUnderShortestPaths(SearchProblem& p) {
  const std::size_t n = p.numNodes();
  auto& t = p.travelMatrix();
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) t[a * n + b] = std::min(t[a * n + b], t[a * n + k] + t[k * n + b]);
}

std::vector<std::string> onlinePolicyNames() { return {"adaptive", "replan", "replan-multi", "open-loop", "rollout"}; }

namespace {

bool hasLooksLeft(const MissionState& s, int object, int max_looks) {
  return !s.identified[object] && s.looks[object] < max_looks;
}

// Copies the travel times between the kept nodes: row 0 is the current node's, column 0 home's.
void fillTravel(const SearchProblem& p, int here, RemainingProblem& r) {
  const std::size_t n = r.original_node.size();
  auto& m = r.problem.travelMatrix();
  m.assign(n * n, 0.0);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      if (a == b) continue;
      const int from = a == 0 ? here : r.original_node[a];
      const int to = b == 0 ? 0 : r.original_node[b];
      m[a * n + b] = p.travel(from, to);
    }
  r.problem.finalize();
}

RemainingProblem emptyRemaining(const SearchProblem& p, const MissionState& s) {
  RemainingProblem r;
  r.problem.name = p.name + "_remaining";
  r.problem.start = p.poseOf(s.here);
  r.original_node.push_back(s.here);
  return r;
}

// Real time of observing `route` (original nodes) from the current node, back home.
double routeTime(const SearchProblem& p, int here, const std::vector<int>& route, std::size_t from = 0) {
  double t = 0.0;
  int at = here;
  for (std::size_t k = from; k < route.size(); ++k) {
    t += p.travel(at, route[k]) + p.observeTime(route[k]);
    at = route[k];
  }
  return at == 0 ? t : t + p.travel(at, 0);
}

}  // namespace

RemainingProblem remainingProblem(const SearchProblem& p, const MissionState& s, int max_looks) {
  RemainingProblem r = emptyRemaining(p, s);
  for (std::size_t i = 0; i < p.numObjects(); ++i) {
    if (!hasLooksLeft(s, static_cast<int>(i), max_looks)) continue;
    SearchObject o = p.objects[i];
    o.viewpoints.clear();
    for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v) {
      const int node = p.node(static_cast<int>(i), static_cast<int>(v));
      if (s.used[node]) continue;
      o.viewpoints.push_back(p.objects[i].viewpoints[v]);
      r.original_node.push_back(node);
    }
    if (!o.viewpoints.empty()) r.problem.objects.push_back(std::move(o));
  }
  fillTravel(p, s.here, r);
  return r;
}

MultiLookProblem multiLookProblem(const SearchProblem& p, const MissionState& s, int max_looks,
                                  const std::vector<std::vector<int>>& fixed) {
  MultiLookProblem r;
  static_cast<RemainingProblem&>(r) = emptyRemaining(p, s);
  for (std::size_t i = 0; i < p.numObjects(); ++i) {
    if (!hasLooksLeft(s, static_cast<int>(i), max_looks)) continue;
    const std::size_t left = static_cast<std::size_t>(max_looks - s.looks[i]);
    const double reward = p.objects[i].reward;
    std::vector<char> taken(p.numNodes(), 0);
    double missed = 1.0;  // probability that every fixed look so far fails
    std::size_t k = 0;
    if (i < fixed.size())
      for (int node : fixed[i]) {
        if (k >= left || s.used[node] || taken[node] || p.objectOf(node) != static_cast<int>(i) || !(missed > 0.0))
          continue;
        taken[node] = 1;
        SearchObject look;
        look.id = p.objects[i].id + "#" + std::to_string(++k);
        look.reward = reward * missed;
        look.viewpoints.push_back(p.viewpointAt(node));
        missed *= 1.0 - p.viewpointAt(node).p_success;
        r.problem.objects.push_back(std::move(look));
        r.original_node.push_back(node);
        r.source_object.push_back(static_cast<int>(i));
        r.open.push_back(0);
      }
    if (k >= left || !(reward * missed > 0.0)) continue;
    SearchObject look;
    look.id = p.objects[i].id + "#" + std::to_string(k + 1);
    look.reward = reward * missed;
    for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v) {
      const int node = p.node(static_cast<int>(i), static_cast<int>(v));
      if (s.used[node] || taken[node]) continue;
      look.viewpoints.push_back(p.objects[i].viewpoints[v]);
      r.original_node.push_back(node);
    }
    if (look.viewpoints.empty()) continue;
    r.problem.objects.push_back(std::move(look));
    r.source_object.push_back(static_cast<int>(i));
    r.open.push_back(1);
  }
  fillTravel(p, s.here, r);
  return r;
}

double openLoopValue(const SearchProblem& p, const MissionState& s, const std::vector<int>& route) {
  std::vector<double> missed(p.numObjects(), 1.0);
  for (int node : route) missed[p.objectOf(node)] *= 1.0 - p.viewpointAt(node).p_success;
  double value = 0.0;
  for (std::size_t i = 0; i < p.numObjects(); ++i)
    if (!s.identified[i]) value += p.objects[i].reward * (1.0 - missed[i]);
  return value;
}

namespace {

struct PlannedRoute {
  std::vector<int> route;  // original nodes
  double claimed = 0.0;    // the model's value of the route (one-look: sum r p; multi-look: open-loop value)
};

// The plan of `problem` (a remaining or multi-look problem) visiting the original nodes `route`
// in order, skipping those it does not have; nullopt unless it is within `budget`.
std::optional<Plan> planOfRoute(const RemainingProblem& r, const std::vector<int>& route, double budget,
                                std::size_t nodes) {
  std::vector<int> local(nodes, -1);
  for (std::size_t k = 1; k < r.original_node.size(); ++k) local[r.original_node[k]] = static_cast<int>(k);
  std::vector<int> picked;
  for (int n : route)
    if (local[n] >= 0) picked.push_back(local[n]);
  if (picked.empty()) return std::nullopt;
  const Plan plan = planFromNodes(r.problem, picked);
  const PlanEvaluation ev = evaluatePlan(r.problem, plan);
  if (!ev.valid || !fitsBudget(ev.mission_time, budget)) return std::nullopt;
  return plan;
}

SolveOptions remainingOptions(const OnlinePolicyOptions& o, const MissionState& s, double time_limit) {
  SolveOptions so;
  so.budget = std::max(0.0, o.budget - s.time_used);
  so.time_limit_s = time_limit;
  so.max_memory_mb = o.max_memory_mb;
  so.seed = o.seed;
  so.stop_on_stagnation = o.stop_on_stagnation;
  return so;
}

std::vector<int> routeOf(const RemainingProblem& r, const Plan& plan) {
  std::vector<int> route;
  for (const PlanStep& step : plan.steps) route.push_back(r.original_node[r.problem.node(step.object, step.viewpoint)]);
  return route;
}

// The one-look remaining problem solved; `seed_route` is the solver's incumbent when it fits.
PlannedRoute solveOneLook(const SearchProblem& p, const MissionState& s, const OnlinePolicyOptions& o,
                          const std::vector<int>& seed_route) {
  PlannedRoute out;
  const RemainingProblem r = remainingProblem(p, s, o.max_looks);
  if (r.problem.objects.empty()) return out;
  SolveOptions so = remainingOptions(o, s, o.time_limit_s);
  so.initial_plan = planOfRoute(r, seed_route, so.budget, p.numNodes());
  const SolveResult res = makeSolver(o.solver)->solve(r.problem, so);
  out.claimed = res.reward;
  out.route = routeOf(r, res.plan);
  return out;
}

bool lookable(const SearchProblem& p, int max_looks, const MissionState& s, int node) {
  const int o = p.objectOf(node);
  return !s.identified[o] && !s.used[node] && s.looks[o] < max_looks;
}

// The next move along a committed route (original nodes; `next` is the first not yet done):
// observe its next look at an object still unidentified, or, when looks are skipped, take the
// shortest way to that look (or home) through the skipped viewpoints in the planned order, each
// optional: never longer than the route as planned, so a route that fits keeps fitting.
Move followRoute(const SearchProblem& p, int max_looks, const std::vector<int>& route, std::size_t& next,
                 const MissionState& s) {
  std::size_t j = next;
  while (j < route.size() && !lookable(p, max_looks, s, route[j])) ++j;
  if (j == next && j < route.size()) {
    ++next;
    return {route[j], true};
  }
  const int target = j < route.size() ? route[j] : 0;
  std::vector<int> chain{s.here};
  chain.insert(chain.end(), route.begin() + static_cast<std::ptrdiff_t>(next),
               route.begin() + static_cast<std::ptrdiff_t>(j));
  chain.push_back(target);
  const std::size_t m = chain.size();
  std::vector<double> to_target(m, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> hop(m, m - 1);
  to_target[m - 1] = 0.0;
  for (std::size_t a = m - 1; a-- > 0;)
    for (std::size_t b = m - 1; b > a; --b) {  // ties: the longer jump (the direct arc first)
      const double c = p.travel(chain[a], chain[b]) + to_target[b];
      if (c < to_target[a]) {
        to_target[a] = c;
        hop[a] = b;
      }
    }
  if (hop[0] == m - 1) {
    next = j < route.size() ? j + 1 : route.size();
    return j < route.size() ? Move{target, true} : Move{};
  }
  next += hop[0];  // chain[hop[0]] is route[next + hop[0] - 1]
  return {chain[hop[0]], false};
}

// Follows a Policy tree.
class TreePolicy : public OnlinePolicy {
 public:
  TreePolicy(const SearchProblem& p, const Policy& tree) : p_(p), tree_(tree) {}
  std::string name() const override { return "adaptive"; }
  std::unique_ptr<OnlinePolicy> clone() const override { return std::make_unique<TreePolicy>(*this); }
  void begin() override { at_ = tree_.root; }
  Move next(const MissionState&) override {
    if (at_ < 0) return {};
    const PolicyNode& n = tree_.nodes.at(static_cast<std::size_t>(at_));
    return {p_.node(n.object, n.viewpoint), true};
  }
  void observed(int, bool identified) override {
    const PolicyNode& n = tree_.nodes.at(static_cast<std::size_t>(at_));
    at_ = identified ? n.on_success : n.on_failure;
  }

 private:
  const SearchProblem& p_;
  const Policy& tree_;
  int at_ = -1;
};

// replan, replan-multi and open-loop: a committed route, replaced after outcomes by a new plan
// when that fits the budget.
class PlanningPolicy : public OnlinePolicy {
 public:
  PlanningPolicy(const SearchProblem& p, const OnlinePolicyOptions& o, bool multi_look, bool replan)
      : p_(p), o_(o), multi_look_(multi_look), replan_(replan) {}
  std::string name() const override { return replan_ ? (multi_look_ ? "replan-multi" : "replan") : "open-loop"; }
  std::unique_ptr<OnlinePolicy> clone() const override { return std::make_unique<PlanningPolicy>(*this); }
  void begin() override {
    route_.clear();
    next_ = 0;
    need_plan_ = true;
    at_start_ = true;
  }
  void observed(int, bool) override { need_plan_ = replan_; }

  Move next(const MissionState& s) override {
    if (need_plan_) {
      need_plan_ = false;
      replanFrom(s);
    }
    at_start_ = false;
    return followRoute(p_, o_.max_looks, route_, next_, s);
  }

  // The plan made from the start, kept across missions (every mission starts in that state).
  const PlannedRoute& rootPlan(const MissionState& s) {
    if (!root_) root_ = plan(s, {});
    return *root_;
  }

 private:
  PlannedRoute plan(const MissionState& s, const std::vector<int>& seed) const {
    if (!multi_look_) return solveOneLook(p_, s, o_, seed);
    const MultiLookPlan m = planMultiLook(p_, s, o_, seed);
    return {m.route, m.open_loop_value};
  }

  void replanFrom(const MissionState& s) {
    if (at_start_) {
      route_ = rootPlan(s).route;
      next_ = 0;
      return;
    }
    std::vector<int> rest(route_.begin() + static_cast<std::ptrdiff_t>(next_), route_.end());
    const PlannedRoute fresh = plan(s, rest);
    // Accept only a route whose real time (the current node's way home included) fits.
    if (fitsBudget(s.time_used + routeTime(p_, s.here, fresh.route), o_.budget)) {
      route_ = fresh.route;
      next_ = 0;
    }
  }

  const SearchProblem& p_;
  OnlinePolicyOptions o_;
  bool multi_look_, replan_;
  std::vector<int> route_;
  std::size_t next_ = 0;
  bool need_plan_ = true, at_start_ = true;
  std::optional<PlannedRoute> root_;
};

// rollout: one step of lookahead on the multi-look model. Candidates for the next look: the
// committed route's next look and the nearest other looks; each is worth
// p (r + V(found)) + (1 - p) V(missed), V the open-loop value of a multi-look plan made from that
// outcome's state; the best is taken and the plan of the outcome that happens becomes the route.
class RolloutPolicy : public OnlinePolicy {
 public:
  RolloutPolicy(const SearchProblem& p, const OnlinePolicyOptions& o, int candidates)
      : p_(p), o_(o), candidates_(candidates) {}
  std::string name() const override { return "rollout"; }
  std::unique_ptr<OnlinePolicy> clone() const override { return std::make_unique<RolloutPolicy>(*this); }
  void begin() override {
    route_.clear();
    next_ = 0;
    have_choice_ = false;
  }
  void observed(int, bool identified) override {
    if (!have_choice_) return;
    route_ = identified ? choice_.found_route : choice_.missed_route;
    next_ = 0;
    have_choice_ = false;
  }
  Move next(const MissionState& s) override {
    const bool at_start =
        s.time_used == 0.0 && s.here == 0 && std::none_of(s.used.begin(), s.used.end(), [](char u) { return u; });
    if (at_start) {  // every mission starts here: its plan and first choice are made once
      if (!root_) {
        root_route_ = planMultiLook(p_, s, o_).route;
        route_ = root_route_;
        next_ = 0;
        root_ = choose(s);
      }
      route_ = root_route_;
      next_ = 0;
      choice_ = *root_;
    } else {
      choice_ = choose(s);
    }
    if (choice_.node >= 0) {
      have_choice_ = true;
      return {choice_.node, true};
    }
    return followRoute(p_, o_.max_looks, route_, next_, s);
  }

 private:
  struct Choice {
    int node = -1;  // -1: follow the committed route
    std::vector<int> found_route, missed_route;
  };

  Choice choose(const MissionState& s) const {
    Choice best;
    // The committed route's next look, if it has one, seeds both outcomes' plans.
    const Move planned = [&] {
      std::size_t j = next_;
      while (j < route_.size() && !lookable(p_, o_.max_looks, s, route_[j])) ++j;
      return j < route_.size() ? Move{route_[j], true} : Move{};
    }();
    std::vector<std::pair<double, int>> near;
    for (int w = 1; w < static_cast<int>(p_.numNodes()); ++w) {
      if (w == planned.node || !lookable(p_, o_.max_looks, s, w)) continue;
      const double leave = p_.travel(s.here, w) + p_.observeTime(w);
      if (fitsBudget(s.time_used + leave + p_.travel(w, 0), o_.budget)) near.push_back({leave, w});
    }
    std::sort(near.begin(), near.end());
    std::vector<int> candidates;
    if (!planned.home()) candidates.push_back(planned.node);
    for (const auto& [leave, w] : near)
      if (static_cast<int>(candidates.size()) < candidates_) candidates.push_back(w);
    double best_value = 0.0;
    std::vector<int> rest;
    for (int w : candidates) {
      std::vector<int> seed;
      if (w == planned.node) {
        const auto it = std::find(route_.begin() + static_cast<std::ptrdiff_t>(next_), route_.end(), w);
        seed.assign(it + 1, route_.end());
      }
      MissionState after = s;
      const int o = p_.objectOf(w);
      after.time_used += p_.travel(s.here, w) + p_.observeTime(w);
      after.here = w;
      after.used[w] = 1;
      ++after.looks[o];
      const MultiLookPlan missed = planMultiLook(p_, after, o_, seed);
      after.identified[o] = 1;
      const MultiLookPlan found = planMultiLook(p_, after, o_, seed);
      // Both outcomes' routes must get home within the budget (with non-metric times an empty plan may not).
      const bool fits = fitsBudget(after.time_used + routeTime(p_, w, found.route), o_.budget) &&
                        fitsBudget(after.time_used + routeTime(p_, w, missed.route), o_.budget);
      if (!fits) continue;
      const double q = p_.viewpointAt(w).p_success;
      const double value = q * (p_.objects[o].reward + found.open_loop_value) + (1.0 - q) * missed.open_loop_value;
      if (best.node < 0 || value > best_value + toleranceFor(best_value)) {
        best.node = w;
        best.found_route = found.route;
        best.missed_route = missed.route;
        best_value = value;
      }
    }
    return best;
  }

  const SearchProblem& p_;
  OnlinePolicyOptions o_;
  int candidates_;
  std::vector<int> route_;
  std::size_t next_ = 0;
  Choice choice_;
  bool have_choice_ = false;
  std::optional<Choice> root_;
  std::vector<int> root_route_;
};

}  // namespace

MultiLookPlan planMultiLook(const SearchProblem& p, const MissionState& s, const OnlinePolicyOptions& o,
                            const std::vector<int>& seed_route) {
  MultiLookPlan best;
  best.open_loop_value = 0.0;
  std::vector<int> previous = seed_route;
  for (int round = 0; round < kMultiLookRounds; ++round) {
    // The looks the last route took, per object in route order: this round's fixed looks.
    std::vector<std::vector<int>> fixed(p.numObjects());
    for (int node : previous)
      if (!s.identified[p.objectOf(node)]) fixed[p.objectOf(node)].push_back(node);
    const MultiLookProblem r = multiLookProblem(p, s, o.max_looks, fixed);
    if (r.problem.objects.empty()) break;
    SolveOptions so = remainingOptions(o, s, o.time_limit_s / kMultiLookRounds);
    so.initial_plan = planOfRoute(r, previous, so.budget, p.numNodes());
    const SolveResult res = makeSolver(o.solver)->solve(r.problem, so);
    ++best.rounds;
    const std::vector<int> route = routeOf(r, res.plan);
    const double value = openLoopValue(p, s, route);
    // The claim is exact when the route keeps every fixed look (each gain assumes the earlier ones).
    std::vector<char> in_route(r.problem.numObjects(), 0);
    bool took_open = false;
    for (const PlanStep& step : res.plan.steps) {
      in_route[step.object] = 1;
      took_open = took_open || r.open[step.object];
    }
    bool exact = true;
    for (std::size_t j = 0; j < r.problem.numObjects(); ++j)
      if (!r.open[j] && !in_route[j]) exact = false;
    if (round == 0 || value > best.open_loop_value + toleranceFor(best.open_loop_value)) {
      best.route = route;
      best.claimed_value = res.reward;
      best.claim_exact = exact;
      best.open_loop_value = value;
    }
    // No new look taken: the next round's problem would offer nothing new.
    if (!took_open) break;
    previous = route;
  }
  return best;
}

std::unique_ptr<OnlinePolicy> makeOnlinePolicy(const std::string& name, const SearchProblem& problem,
                                               const OnlinePolicyOptions& o, const Policy* tree) {
  if (!std::isfinite(o.budget) || o.budget < 0) throw InputError("budget: must be a finite number >= 0");
  if (o.max_looks < 1) throw InputError("max_looks: must be >= 1");
  if (!std::isfinite(o.time_limit_s) || !(o.time_limit_s > 0))
    throw InputError("time_limit: must be a finite number > 0");
  if (name == "adaptive") {
    if (!tree) throw InputError("policy: adaptive needs a policy tree");
    return std::make_unique<TreePolicy>(problem, *tree);
  }
  if (name == "rollout") {
    makeSolver(o.solver);
    return std::make_unique<RolloutPolicy>(problem, o, o.rollout_candidates);
  }
  if (name == "replan" || name == "replan-multi" || name == "open-loop") {
    makeSolver(o.solver);  // an unknown solver is bad input now, not at the first decision
    return std::make_unique<PlanningPolicy>(problem, o, name != "replan", name != "open-loop");
  }
  std::string known;
  for (const auto& n : onlinePolicyNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("policy: unknown policy '" + name + "' (known: " + known + ")");
}

}  // namespace osp
