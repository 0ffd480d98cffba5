#include "object_search_planner/core/stochastic/adaptive_milp.h"

#include <coin/CoinPackedMatrix.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <limits>
#include <unordered_map>

#include "object_search_planner/core/deadline.h"
#include "object_search_planner/core/errors.h"
#include "core/solvers/cbc_milp.h"
#include "object_search_planner/core/solvers/heuristic.h"

namespace osp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct MdpAction {
  int node = 0;         // viewpoint observed; 0 = go home (terminal)
  double cost = 0.0;    // travel + observe (home: travel home)
  double reward = 0.0;  // p_v r_i
  double p = 1.0;       // success probability
  int on_success = -1;  // state ids; -1: none (home, or a failure of probability 0 not enumerated)
  int on_failure = -1;
};

struct MdpState {
  int position = 0;
  double time = 0.0;  // departure time from `position` (0 at the start)
  int first_action = 0;
  int num_actions = 0;
  int fallback = -1;      // action index taken where the MILP decides nothing (unreached states)
  double max_mass = 0.0;  // the most probability any policy can put on this state (X_max)
};

struct Stopped {};  // the time limit or the cancel flag stopped the enumeration

// Enumerates the reachable history states depth-first. Every-branch mode keeps only states from
// which some policy gets home within the budget on every branch ("viable"), and only actions
// whose both outcomes are viable. Expected mode keeps every action some policy within the
// budget in expectation may take: a history of probability q that leaves viewpoint w at time t
// adds at least q (t + the shortest travel home from w) to the expected mission time, so q is
// part of its state there.
class HistoryMdp {
 public:
  HistoryMdp(const SearchProblem& p, const SolveOptions& o, bool every_branch, std::size_t max_states,
             std::function<bool()> stop)
      : p_(p),
        budget_(o.budget),
        max_looks_(o.max_looks),
        every_branch_(every_branch),
        max_states_(max_states),
        stop_(std::move(stop)),
        identified_(p.numObjects(), 0),
        used_(p.numNodes(), 0),
        looks_(p.numObjects(), 0) {
    // Shortest travel home from every node (Floyd-Warshall; the matrix may be non-metric).
    const int n = static_cast<int>(p.numNodes());
    std::vector<double> d = p.travelMatrix();
    for (int k = 0; k < n; ++k) {
      if (stop_()) throw Stopped{};  // O(n^3): 3000 viewpoints took 15 s past a 0.001 s limit
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);
    }
    shortest_home_.resize(n);
    for (int i = 0; i < n; ++i) shortest_home_[i] = d[i * n];
    root_ = explore(0, 0.0, 1.0);
    // X_max per state: the mass of its parents times the transition's probability, summed
    // (parents have higher ids: states are stored in post-order).
    states_[root_].max_mass = 1.0;
    for (int s = root_; s >= 0; --s)
      for (int a = states_[s].first_action; a < states_[s].first_action + states_[s].num_actions; ++a) {
        const MdpAction& act = actions_[a];
        if (act.on_success >= 0) states_[act.on_success].max_mass += states_[s].max_mass * act.p;
        if (act.on_failure >= 0) states_[act.on_failure].max_mass += states_[s].max_mass * (1.0 - act.p);
      }
    for (auto& st : states_) st.max_mass = std::min(1.0, st.max_mass);
  }

  int root() const { return root_; }
  const std::vector<MdpState>& states() const { return states_; }
  const std::vector<MdpAction>& actions() const { return actions_; }
  std::size_t visited() const { return memo_.size(); }
  std::size_t merged() const { return merged_; }

 private:
  std::string key(int position, double time, double reach) const {
    const std::size_t head = sizeof(int) + sizeof(double) + (every_branch_ ? 0 : sizeof(double));
    std::string k(head + (identified_.size() + used_.size() + 7) / 8, '\0');
    std::memcpy(&k[0], &position, sizeof(int));
    std::memcpy(&k[sizeof(int)], &time, sizeof(double));
    if (!every_branch_) std::memcpy(&k[sizeof(int) + sizeof(double)], &reach, sizeof(double));
    std::size_t bit = 0;
    char* bits = &k[head];
    for (char c : identified_) bits[bit / 8] |= static_cast<char>((c ? 1 : 0) << (bit % 8)), ++bit;
    for (char c : used_) bits[bit / 8] |= static_cast<char>((c ? 1 : 0) << (bit % 8)), ++bit;
    return k;
  }

  // The state's id, or -1 when (every-branch mode) no policy from it gets home within the budget.
  // `reach`: the probability of the history that got here (expected mode only).
  int explore(int position, double time, double reach) {
    std::string k = key(position, time, reach);
    if (auto it = memo_.find(k); it != memo_.end()) {
      ++merged_;  // another history (another order) reached the same state
      return it->second;
    }
    if (memo_.size() >= max_states_)
      throw ProblemTooLarge("adaptive-milp: more than max_states = " + std::to_string(max_states_) +
                            " history states (position, time, identified, used viewpoints); a smaller instance or "
                            "a larger --max-states");
    if ((memo_.size() & 1023) == 0 && stop_()) throw Stopped{};
    std::vector<MdpAction> local;
    const double home_time = position == 0 ? time : time + p_.travel(position, 0);
    if (!every_branch_ || fitsBudget(home_time, budget_)) local.push_back({0, home_time - time, 0.0, 1.0, -1, -1});
    for (int w = 1; w < static_cast<int>(p_.numNodes()); ++w) {
      const int o = p_.objectOf(w);
      if (identified_[o] || used_[w] || looks_[o] >= max_looks_) continue;
      const double leave = time + p_.travel(position, w) + p_.observeTime(w);
      const double q = p_.viewpointAt(w).p_success;
      if (!fitsBudget((every_branch_ ? 1.0 : reach) * (leave + shortest_home_[w]), budget_)) continue;
      used_[w] = 1;
      ++looks_[o];
      identified_[o] = 1;
      const int succ = explore(w, leave, reach * q);
      identified_[o] = 0;
      // A failure of probability 0 still needs a way home for the policy to be valid on every
      // branch; in expected mode that branch simply goes home (it carries no mass).
      const int fail = (every_branch_ ? succ >= 0 : q < 1.0) ? explore(w, leave, reach * (1.0 - q)) : -1;
      --looks_[o];
      used_[w] = 0;
      if (every_branch_ && (succ < 0 || fail < 0)) continue;
      local.push_back({w, leave - time, q * p_.objects[o].reward, q, succ, fail});
    }
    int id = -1;
    if (!local.empty()) {
      id = static_cast<int>(states_.size());
      MdpState s;
      s.position = position;
      s.time = time;
      s.first_action = static_cast<int>(actions_.size());
      s.num_actions = static_cast<int>(local.size());
      s.fallback = s.first_action;  // home when it fits (it comes first), else the first viable action
      states_.push_back(s);
      actions_.insert(actions_.end(), local.begin(), local.end());
    }
    memo_.emplace(std::move(k), id);
    return id;
  }

  const SearchProblem& p_;
  double budget_;
  int max_looks_;
  bool every_branch_;
  std::size_t max_states_;
  std::function<bool()> stop_;
  std::vector<char> identified_, used_;
  std::vector<int> looks_;
  std::vector<double> shortest_home_;
  std::unordered_map<std::string, int> memo_;
  std::size_t merged_ = 0;
  std::vector<MdpState> states_;
  std::vector<MdpAction> actions_;
  int root_ = -1;
};

// The MILP over the states reachable with positive probability (the others carry no mass).
class OccupationMilp {
 public:
  OccupationMilp(const HistoryMdp& mdp, bool expected_mode, double budget) : mdp_(mdp) {
    const auto& states = mdp.states();
    const auto& actions = mdp.actions();
    row_of_state_.assign(states.size(), -1);
    std::vector<int> stack{mdp.root()};
    row_of_state_[mdp.root()] = 0;
    lp_states_.push_back(mdp.root());
    while (!stack.empty()) {
      const int s = stack.back();
      stack.pop_back();
      for (int a = states[s].first_action; a < states[s].first_action + states[s].num_actions; ++a) {
        lp_actions_.push_back(a);
        for (int child : {actions[a].on_success, actions[a].p < 1.0 ? actions[a].on_failure : -1})
          if (child >= 0 && row_of_state_[child] < 0) {
            row_of_state_[child] = static_cast<int>(lp_states_.size());
            lp_states_.push_back(child);
            stack.push_back(child);
          }
      }
    }
    const int n_states = static_cast<int>(lp_states_.size());
    const int n_actions = static_cast<int>(lp_actions_.size());
    // A binary d only where there is a choice: a state with one action passes its mass on.
    d_col_.assign(n_actions, -1);
    std::vector<int> state_of_action(n_actions), choice_row_of_state(states.size(), -1);
    int n_d = 0, n_choice = 0;
    for (int c = 0; c < n_actions; ++c) {
      const int s = state_of_action[c] = owner(lp_actions_[c]);
      if (states[s].num_actions < 2) continue;
      d_col_[c] = n_actions + n_d++;
      if (choice_row_of_state[s] < 0) choice_row_of_state[s] = n_choice++;
    }
    // Rows: flow per state, x <= X_max d per binary, sum d <= 1 per state with a choice, reward,
    // expected time.
    const int link0 = n_states, choice0 = n_states + n_d;
    reward_row_ = choice0 + n_choice;
    time_row_ = reward_row_ + 1;
    const int rows = time_row_ + 1;
    std::vector<CoinBigIndex> starts{0};
    std::vector<int> index;
    std::vector<double> value;
    index.reserve(8 * static_cast<std::size_t>(n_actions));
    value.reserve(8 * static_cast<std::size_t>(n_actions));
    for (int c = 0; c < n_actions; ++c) {  // x columns
      const MdpAction& act = actions[lp_actions_[c]];
      index.push_back(row_of_state_[state_of_action[c]]), value.push_back(1.0);
      if (act.on_success >= 0) index.push_back(row_of_state_[act.on_success]), value.push_back(-act.p);
      if (act.on_failure >= 0 && act.p < 1.0)
        index.push_back(row_of_state_[act.on_failure]), value.push_back(-(1.0 - act.p));
      if (d_col_[c] >= 0) index.push_back(link0 + d_col_[c] - n_actions), value.push_back(1.0);
      // No explicit zeros in the matrix (CBC's cut generators may take them for entries).
      if (act.reward != 0.0) index.push_back(reward_row_), value.push_back(act.reward);
      if (act.cost != 0.0) index.push_back(time_row_), value.push_back(act.cost);
      starts.push_back(static_cast<CoinBigIndex>(index.size()));
    }
    // x(s,a) <= X_max(s) d(s,a) with X_max(s) the state's largest possible mass, not 1: a policy
    // that reaches a state without merged histories puts exactly that mass on it, so the LP's d
    // is integral there (with X_max = 1, d = x < 1 made CBC branch on every state).
    for (int c = 0; c < n_actions; ++c) {  // d columns
      if (d_col_[c] < 0) continue;
      index.push_back(link0 + d_col_[c] - n_actions), value.push_back(-states[state_of_action[c]].max_mass);
      index.push_back(choice0 + choice_row_of_state[state_of_action[c]]), value.push_back(1.0);
      starts.push_back(static_cast<CoinBigIndex>(index.size()));
    }
    const int cols = n_actions + n_d;
    CoinPackedMatrix matrix(true, rows, cols, static_cast<CoinBigIndex>(index.size()), value.data(), index.data(),
                            starts.data(), nullptr);
    std::vector<double> col_lb(cols, 0.0), col_ub(cols, 1.0), obj(cols, 0.0);
    std::vector<double> row_lb(rows, 0.0), row_ub(rows, 0.0);
    row_lb[0] = row_ub[0] = 1.0;  // the root's row: initial mass 1
    for (int r = link0; r < choice0; ++r) row_lb[r] = -kInf;
    for (int r = choice0; r < reward_row_; ++r) row_lb[r] = -kInf, row_ub[r] = 1.0;
    // Both sums are >= 0 anyway; a free row (-inf, inf) instead made CBC stop at a worse
    // solution and call it optimal (seed 2 of the tests: 0.71 for 1.10).
    row_lb[reward_row_] = 0.0, row_ub[reward_row_] = kInf;
    row_lb[time_row_] = 0.0;
    row_ub[time_row_] = expected_mode ? budget + toleranceFor(budget) : kInf;
    model_.loadProblem(matrix, col_lb.data(), col_ub.data(), obj.data(), row_lb.data(), row_ub.data());
    for (int c = n_actions; c < cols; ++c) model_.setInteger(c);
    model_.setObjSense(1.0);
    nameColumns(model_);
  }

  /// The expected reward of a solution, sum r(s,a) x(s,a).
  double rewardOf(const std::vector<double>& sol) const {
    double r = 0.0;
    for (std::size_t c = 0; c < lp_actions_.size(); ++c) r += mdp_.actions()[lp_actions_[c]].reward * sol[c];
    return r;
  }

  int numStates() const { return static_cast<int>(lp_states_.size()); }
  int numColumns() const { return model_.getNumCols(); }

  /// Objective: minimise -expected reward (maximise it) or the expected mission time.
  void maximiseReward() {
    for (int c = 0; c < static_cast<int>(lp_actions_.size()); ++c)
      model_.setObjCoeff(c, -mdp_.actions()[lp_actions_[c]].reward);
  }
  void minimiseTime() {
    for (int c = 0; c < static_cast<int>(lp_actions_.size()); ++c)
      model_.setObjCoeff(c, mdp_.actions()[lp_actions_[c]].cost);
  }
  void setMinReward(double r) { model_.setRowLower(reward_row_, r > 0 ? r - toleranceFor(r) : 0.0); }

  /// The column vector of "stay home": the root's home action (every-branch mode: it always fits).
  std::vector<double> stayHome() const {
    std::vector<double> x(model_.getNumCols(), 0.0);
    const MdpState& root = mdp_.states()[mdp_.root()];
    for (int c = 0; c < static_cast<int>(lp_actions_.size()); ++c)
      if (lp_actions_[c] == root.first_action && mdp_.actions()[root.first_action].node == 0)
        x[c] = 1.0, x[d_col_[c] >= 0 ? d_col_[c] : c] = 1.0;  // d too, when the root has a choice
    return x;
  }

  /// CBC stops itself at `share` of the time limit: its feasibility pump ran seconds past CBC's
  /// own limit on the expected-time MILP, and the child, killed at the limit, lost its incumbent.
  CbcOutcome solve(CbcSettings settings, double share = 0.75) const {
    settings.extra_args.insert(settings.extra_args.begin(),
                               {"-seconds", std::to_string(std::max(0.01, share * settings.time_limit_s))});
    return solveWithCbc(model_, settings);
  }

  /// The action of every MDP state: the one d(s,a) picks (the largest x among them), else the
  /// state's fallback (states without mass, or outside the MILP).
  std::vector<int> chosenActions(const std::vector<double>& sol) const {
    const auto& states = mdp_.states();
    std::vector<int> chosen(states.size());
    for (std::size_t s = 0; s < states.size(); ++s) chosen[s] = states[s].fallback;
    std::vector<double> best_x(states.size(), -1.0);
    const int n = static_cast<int>(lp_actions_.size());
    for (int c = 0; c < n; ++c) {
      if (d_col_[c] < 0 || sol[d_col_[c]] < 0.5) continue;  // one action: the fallback is it
      const int s = owner(lp_actions_[c]);
      if (sol[c] > best_x[s]) best_x[s] = sol[c], chosen[s] = lp_actions_[c];
    }
    return chosen;
  }

 private:
  int owner(int action) const {
    // States own contiguous action ranges in increasing order: binary search on first_action.
    const auto& states = mdp_.states();
    int lo = 0, hi = static_cast<int>(states.size()) - 1;
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (states[mid].first_action <= action)
        lo = mid;
      else
        hi = mid - 1;
    }
    return lo;
  }

  const HistoryMdp& mdp_;
  OsiClpSolverInterface model_;
  std::vector<int> row_of_state_;  // MDP state -> flow row (-1: not reachable with mass)
  std::vector<int> lp_states_;     // flow row -> MDP state
  std::vector<int> lp_actions_;    // x column -> MDP action
  std::vector<int> d_col_;         // x column -> its d column (-1: the state's only action)
  int reward_row_ = 0, time_row_ = 0;
};

Policy policyOf(const SearchProblem& p, const HistoryMdp& mdp, const std::vector<int>& chosen) {
  Policy pol;
  std::vector<int> node_of_state(mdp.states().size(), -2);  // -2: not built yet
  std::function<int(int)> build = [&](int s) -> int {
    if (s < 0) return -1;
    if (node_of_state[s] != -2) return node_of_state[s];
    const MdpState& st = mdp.states()[s];
    const MdpAction& a = mdp.actions()[chosen[s]];
    if (a.node == 0) return node_of_state[s] = -1;
    const int index = static_cast<int>(pol.nodes.size());
    pol.nodes.push_back(
        {p.objectOf(a.node), p.viewpointIndexOf(a.node), st.time + p.travel(st.position, a.node), -1, -1});
    const int succ = build(a.on_success);
    const int fail = build(a.on_failure);
    pol.nodes[index].on_success = succ;
    pol.nodes[index].on_failure = fail;
    return node_of_state[s] = index;
  };
  pol.root = build(mdp.root());
  return pol;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

}  // namespace

namespace {
// One MILP of the two solves, as Alg. 1's iterations are recorded; NoSolution = stopped unsolved.
IterationRecord iterationOf(double min_reward, const CbcOutcome& outcome) {
  IterationRecord it;
  it.min_reward = min_reward;
  it.solved = outcome.status != CbcOutcome::Status::NoSolution;
  it.status = outcome.status == CbcOutcome::Status::Optimal    ? SolveStatus::Optimal
              : outcome.status == CbcOutcome::Status::Feasible ? SolveStatus::Feasible
                                                               : SolveStatus::Infeasible;
  it.solve_time_s = outcome.seconds;
  return it;
}
}  // namespace

SolveResult AdaptiveMilpSolver::solve(const SearchProblem& problem, const SolveOptions& o) {
  validateOptions(o);
  if (o.max_looks < 1) throw InputError("max_looks: must be >= 1");
  validateProblem(problem);
  const Deadline deadline = Deadline::of(o);
  const bool expected_mode = o.expected_time_constraint;
  const std::string mode =
      expected_mode ? "expected mission time <= budget (branches may overrun)" : "every branch home within the budget";
  SolveResult res;
  res.solver = name();
  res.strategy = expected_mode ? "expected-time" : "every-branch";
  std::optional<double> reward_bound;  // CBC's bound on the expected reward, when it stopped early
  auto finish = [&](const Policy& policy, SolveStatus status, std::string message) {
    const PolicyEvaluation ev = evaluatePolicy(problem, policy, expected_mode ? kInf : o.budget, o.max_looks);
    if (!ev.valid) throw SolverError("adaptive-milp produced an invalid policy: " + ev.error);
    if (expected_mode && !fitsBudget(ev.expected_mission_time, o.budget + 1e-6 * (1.0 + o.budget)))
      throw SolverError("adaptive-milp: the policy's expected mission time " +
                        std::to_string(ev.expected_mission_time) + " s is over the budget");
    if (o.min_reward > 0 && status != SolveStatus::Infeasible &&
        !rewardReaches(ev.expected_reward, o.min_reward - 1e-6 * (1.0 + o.min_reward)))
      throw SolverError("adaptive-milp: the policy's expected reward is below min_reward");
    res.status = status;
    res.policy = std::make_shared<const Policy>(policy);
    res.plan = allSuccessBranch(policy);
    // As for `adaptive`: reward and mission_time are the all-success plan's, the policy's
    // expectations are in policy_summary (in expected mode that plan may be over the budget).
    const PlanEvaluation plan = evaluatePlan(problem, res.plan);
    res.reward = plan.reward;
    res.mission_time = plan.mission_time;
    res.policy_summary = summarizePolicy(policy, ev);
    res.policy_summary->expected_reward_bound = reward_bound;
    if (expected_mode)
      message += "; worst branch " + seconds(ev.worst_mission_time) + " s" +
                 (fitsBudget(ev.worst_mission_time, o.budget) ? " (within the budget)" : " (over the budget)");
    res.message = "adaptive-milp (" + mode + "): " + message;
    if (status == SolveStatus::Optimal && o.min_reward <= 0)
      res.policy_summary->expected_reward_bound = ev.expected_reward;
    res.solve_time_s = deadline.elapsed();
    if (o.on_progress) o.on_progress({name(), res.solve_time_s, ev.expected_reward, std::nullopt});
    return res;
  };
  const Policy stay_home;
  // Stopped before a proven policy: the heuristic's one-look plan followed whatever happens (as
  // `adaptive` does); a min-reward query has no such answer.
  auto fallback = [&](const std::string& why) {
    if (o.min_reward > 0) return finish(stay_home, SolveStatus::Infeasible, why + "; staying home, not proven optimal");
    SolveOptions ho = o;
    ho.time_limit_s = std::clamp(0.1 * o.time_limit_s, 0.05, 1.0);
    ho.stop_on_stagnation = true;
    ho.cancel = nullptr;
    ho.expected_time_constraint = false;
    const SolveResult h = HeuristicSolver().solve(problem, ho);
    return finish(
        policyFromPlan(problem, h.plan), SolveStatus::Feasible,
        why + "; returned the heuristic's one-look plan as a policy (every outcome follows it), not proven optimal");
  };

  const std::size_t max_states = o.max_states ? o.max_states : kDefaultDmdpMaxStates;
  auto out_of_time = [&] { return deadline.expired(); };
  std::unique_ptr<HistoryMdp> mdp;
  try {
    mdp = std::make_unique<HistoryMdp>(problem, o, !expected_mode, max_states, out_of_time);
  } catch (const Stopped&) {
    return fallback(std::string(cancelled(o) ? "cancelled" : "the time limit stopped") +
                    " the enumeration of the history states");
  } catch (const ProblemTooLarge& e) {
    // The same answer as a shorter limit that stopped the enumeration: more time never gives less.
    return fallback(e.what());
  }
  res.stats["enumerated_states"] = static_cast<double>(mdp->visited());
  res.stats["mdp_states"] = static_cast<double>(mdp->states().size());
  res.stats["merged_histories"] = static_cast<double>(mdp->merged());
  res.stats["mdp_actions"] = static_cast<double>(mdp->actions().size());
  if (o.on_progress) o.on_progress({name(), deadline.elapsed(), 0.0, std::nullopt});

  OccupationMilp milp(*mdp, expected_mode, o.budget);
  res.stats["states"] = milp.numStates();
  res.stats["columns"] = milp.numColumns();

  CbcSettings settings;
  settings.verbose = o.verbose;
  settings.cancel = o.cancel;
  settings.fault = cbcFault(o);
  settings.memory_limit_mb = o.max_memory_mb;
  settings.preprocess = false;  // as for MILP.7: the probing of many flow binaries costs more than it saves
  // The expected-time MILP branches, and CBC's heuristics overran its limit by half of it there.
  const double cbc_share = expected_mode ? 0.5 : 0.75;
  auto stopReason = [&](const CbcOutcome& out) {
    if (!out.failure.empty()) return "CBC: " + out.failure;
    return std::string(cancelled(o) ? "cancelled" : "the time limit stopped CBC");
  };
  // The policy d(s,a) picks; its exact value must be the MILP's (a modelling bug otherwise).
  auto policyFrom = [&](const std::vector<double>& x) {
    Policy pol = policyOf(problem, *mdp, milp.chosenActions(x));
    const double exact = evaluatePolicy(problem, pol, kInf, o.max_looks).expected_reward, milp_value = milp.rewardOf(x);
    if (std::abs(exact - milp_value) > 1e-6 * (1.0 + std::abs(exact)))
      throw SolverError("adaptive-milp: the policy's expected reward " + std::to_string(exact) +
                        " differs from the MILP's occupation measures' " + std::to_string(milp_value));
    return pol;
  };

  // Stage 1: the best expected reward (or, with min_reward, directly the fastest policy reaching it).
  const bool min_reward_mode = o.min_reward > 0;
  if (min_reward_mode) {
    milp.setMinReward(o.min_reward);
    milp.minimiseTime();
  } else {
    milp.maximiseReward();
    settings.start = milp.stayHome();  // stay home: always valid in every-branch mode, cost 0 in expected mode
  }
  if (deadline.expired()) return fallback("no time left for the MILP after the enumeration");
  settings.time_limit_s = deadline.secondsLeft();
  const CbcOutcome first = milp.solve(settings, cbc_share);
  res.stats["cbc_nodes"] = first.nodes;
  res.stats["cbc_seconds"] = first.seconds;
  res.iterations.push_back(iterationOf(o.min_reward, first));
  if (first.status == CbcOutcome::Status::Infeasible) {
    if (!min_reward_mode) throw SolverError("adaptive-milp: the MILP is infeasible although staying home is a policy");
    return finish(stay_home, SolveStatus::Infeasible, "no policy reaches min_reward " + std::to_string(o.min_reward));
  }
  if (first.status == CbcOutcome::Status::NoSolution) return fallback(stopReason(first) + " before a solution");
  const Policy first_policy = policyFrom(first.x);
  if (first.status == CbcOutcome::Status::Feasible) {
    if (!min_reward_mode) reward_bound = -first.best_bound;
    return finish(first_policy, SolveStatus::Feasible,
                  stopReason(first) + "; the best policy found, not proven optimal (bound " +
                      std::to_string(-first.best_bound) + ")");
  }
  if (min_reward_mode)
    return finish(first_policy, SolveStatus::Optimal, "the fastest policy reaching min_reward in expectation");

  // Stage 2: the reward held at its optimum, the expected mission time minimised.
  const double best_reward = -first.objective;
  if (!(best_reward > 0)) return finish(stay_home, SolveStatus::Optimal, "no policy collects any reward; staying home");
  milp.setMinReward(best_reward);
  milp.minimiseTime();
  settings.start = first.x;
  if (deadline.expired())
    return finish(first_policy, SolveStatus::Feasible,
                  "the best expected reward; no time left to minimise the expected time");
  settings.time_limit_s = deadline.secondsLeft();
  const CbcOutcome second = milp.solve(settings, cbc_share);
  res.stats["cbc_nodes"] += second.nodes;
  res.stats["cbc_seconds"] += second.seconds;
  res.iterations.push_back(iterationOf(best_reward, second));
  if (second.status == CbcOutcome::Status::Optimal) {
    // CBC's row tolerance (1e-7) may trade a sliver of reward for time: keep the better of the two
    // in the lexicographic order, by their exact values.
    const Policy second_policy = policyFrom(second.x);
    const PolicyEvaluation a = evaluatePolicy(problem, first_policy, kInf, o.max_looks);
    const PolicyEvaluation b = evaluatePolicy(problem, second_policy, kInf, o.max_looks);
    const bool keep_first =
        lexBetter(a.expected_reward, a.expected_mission_time, b.expected_reward, b.expected_mission_time);
    return finish(keep_first ? first_policy : second_policy, SolveStatus::Optimal,
                  "optimal (the best expected reward, then the least expected time)");
  }
  if (second.status == CbcOutcome::Status::Feasible)
    return finish(policyFrom(second.x), SolveStatus::Feasible,
                  "the best expected reward; " + stopReason(second) + " while minimising the expected time");
  return finish(
      first_policy, SolveStatus::Feasible,
      "the best expected reward; " +
          (second.status == CbcOutcome::Status::Infeasible ? std::string("the time-minimising MILP failed numerically")
                                                           : stopReason(second)) +
          ", its expected time not minimised");
}

}  // namespace osp
