#include "object_search_planner/core/stochastic/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "object_search_planner/core/errors.h"

namespace osp {

namespace {

struct MissionRecord {
  double reward = 0.0;
  double mission_time = 0.0;
  int identified = 0;
  int looks = 0;
  std::size_t decisions = 0;
  double decision_time_s = 0.0;
  double max_decision_time_s = 0.0;
};

// Throws SolverError for a move the model forbids.
void checkMove(const SearchProblem& p, const OnlinePolicy& policy, const MissionState& s, const Move& m,
               int max_looks) {
  if (m.node <= 0 || m.node >= static_cast<int>(p.numNodes()))
    throw SolverError(policy.name() + ": move to node " + std::to_string(m.node) + ", not a viewpoint");
  if (!m.observe) return;
  const int o = p.objectOf(m.node);
  if (s.used[m.node])
    throw SolverError(policy.name() + ": viewpoint node " + std::to_string(m.node) + " observed twice");
  if (s.identified[o])
    throw SolverError(policy.name() + ": object " + p.objects[o].id + " observed after it was identified");
  if (s.looks[o] >= max_looks) throw SolverError(policy.name() + ": more than max_looks looks at " + p.objects[o].id);
}

// One mission; `found(node)` draws the look's result.
MissionRecord runMission(const SearchProblem& p, OnlinePolicy& policy, int max_looks,
                         const std::function<bool(int)>& found) {
  using Clock = std::chrono::steady_clock;
  MissionRecord rec;
  MissionState s = MissionState::start(p);
  policy.begin();
  // Every move observes a new viewpoint or passes a planned one: bounded by twice the nodes.
  const std::size_t max_moves = 2 * p.numNodes() + 2;
  for (std::size_t moves = 0;; ++moves) {
    if (moves > max_moves) throw SolverError(policy.name() + ": more moves than viewpoints (a loop)");
    const auto t0 = Clock::now();
    const Move m = policy.next(s);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    ++rec.decisions;
    rec.decision_time_s += dt;
    rec.max_decision_time_s = std::max(rec.max_decision_time_s, dt);
    if (m.home()) {
      rec.mission_time = s.here == 0 ? s.time_used : s.time_used + p.travel(s.here, 0);
      return rec;
    }
    checkMove(p, policy, s, m, max_looks);
    const int o = p.objectOf(m.node);
    if (!m.observe) {  // passing a planned viewpoint without looking
      s.time_used += p.travel(s.here, m.node);
      s.here = m.node;
      continue;
    }
    const bool identified = found(m.node);
    s.time_used += p.travel(s.here, m.node) + p.observeTime(m.node);
    s.here = m.node;
    s.used[m.node] = 1;
    ++s.looks[o];
    ++rec.looks;
    if (identified) {
      s.identified[o] = 1;
      rec.reward += p.objects[o].reward;
      ++rec.identified;
    }
    policy.observed(m.node, identified);
  }
}

}  // namespace

SimulationResult simulate(const SearchProblem& p, OnlinePolicy& policy, const SimulationOptions& o) {
  if (o.runs <= 0) throw InputError("runs: must be > 0");
  if (!std::isfinite(o.budget) || o.budget < 0) throw InputError("budget: must be a finite number >= 0");
  SimulationResult r;
  r.runs = o.runs;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<double> draw(p.numNodes());
  // Streamed: Welford's mean and squared deviations (a sum of squares cancels over 1e8 runs).
  double mean = 0.0, m2 = 0.0, time_sum = 0.0, identified_sum = 0.0, looks_sum = 0.0, decision_sum = 0.0;
  for (int run = 0; run < o.runs; ++run) {
    for (double& d : draw) d = u01(rng);
    const MissionRecord m =
        runMission(p, policy, o.max_looks, [&](int node) { return draw[node] < p.viewpointAt(node).p_success; });
    const double delta = m.reward - mean;
    mean += delta / static_cast<double>(run + 1);
    m2 += delta * (m.reward - mean);
    if (o.keep_run_rewards) r.run_rewards.push_back(m.reward);
    time_sum += m.mission_time;
    r.max_mission_time = std::max(r.max_mission_time, m.mission_time);
    if (!fitsBudget(m.mission_time, o.budget)) ++r.budget_violations;
    if (p.numObjects() > 0) identified_sum += static_cast<double>(m.identified) / static_cast<double>(p.numObjects());
    looks_sum += m.looks;
    r.decisions += m.decisions;
    decision_sum += m.decision_time_s;
    r.max_decision_time_s = std::max(r.max_decision_time_s, m.max_decision_time_s);
  }
  const double n = o.runs;
  r.mean_reward = mean;
  const double var = o.runs > 1 ? std::max(0.0, m2 / (n - 1)) : 0.0;
  r.std_error = std::sqrt(var / n);
  r.mean_mission_time = time_sum / n;
  r.identified_fraction = identified_sum / n;
  r.mean_looks = looks_sum / n;
  r.mean_decision_time_s = r.decisions ? decision_sum / static_cast<double>(r.decisions) : 0.0;
  return r;
}

ExactOutcome enumerateOutcomes(const SearchProblem& p, OnlinePolicy& policy, double budget, int max_looks,
                               std::size_t max_branches) {
  ExactOutcome ex;
  bool any = false;
  // Depth first: at every look the policy and the state are copied for the found branch, the
  // missed branch goes on with the originals; each decision of the tree is made once.
  std::function<void(OnlinePolicy&, MissionState&, double, double)> expand = [&](OnlinePolicy& pol, MissionState& s,
                                                                                 double probability, double reward) {
    const std::size_t max_moves = 2 * p.numNodes() + 2;
    for (std::size_t moves = 0;; ++moves) {
      if (moves > max_moves) throw SolverError(pol.name() + ": more moves than viewpoints (a loop)");
      const Move m = pol.next(s);
      if (m.home()) {
        const double t = s.here == 0 ? s.time_used : s.time_used + p.travel(s.here, 0);
        if (++ex.branches > max_branches)
          throw InputError("enumerateOutcomes: more than " + std::to_string(max_branches) + " outcome branches");
        ex.expected_reward += probability * reward;
        ex.expected_mission_time += probability * t;
        ex.worst_mission_time = any ? std::max(ex.worst_mission_time, t) : t;
        any = true;
        if (!fitsBudget(t, budget)) ex.over_budget_probability += probability;
        return;
      }
      checkMove(p, pol, s, m, max_looks);
      if (!m.observe) {
        s.time_used += p.travel(s.here, m.node);
        s.here = m.node;
        continue;
      }
      const int o = p.objectOf(m.node);
      s.time_used += p.travel(s.here, m.node) + p.observeTime(m.node);
      s.here = m.node;
      s.used[m.node] = 1;
      ++s.looks[o];
      const double q = p.viewpointAt(m.node).p_success;
      if (q > 0.0) {
        std::unique_ptr<OnlinePolicy> found_policy = q < 1.0 ? pol.clone() : nullptr;
        OnlinePolicy& fp = found_policy ? *found_policy : pol;
        MissionState found = s;
        found.identified[o] = 1;
        fp.observed(m.node, true);
        expand(fp, found, probability * q, reward + p.objects[o].reward);
      }
      if (!(q < 1.0)) return;
      probability *= 1.0 - q;
      pol.observed(m.node, false);
    }
  };
  MissionState s = MissionState::start(p);
  policy.begin();
  expand(policy, s, 1.0, 0.0);
  return ex;
}

}  // namespace osp
