#include "object_search_planner/core/solvers/dmdp_milp.h"

#include <coin/CoinPackedMatrix.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <chrono>
#include <cmath>
#include <limits>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/iterative.h"
#include "core/solvers/cbc_milp.h"

namespace osp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

struct DmdpMilp::Model : OsiClpSolverInterface {};

DmdpMilp::DmdpMilp(const SearchProblem& problem, std::size_t max_states, std::size_t max_memory_mb)
    : problem_(problem),
      dmdp_(problem, max_states ? max_states : kDefaultDmdpMaxStates, max_memory_mb),
      model_(std::make_unique<Model>()),
      max_memory_mb_(max_memory_mb) {
  const auto& actions = dmdp_.actions();
  const int flow_rows = dmdp_.finalState();  // every state but the final one; states are 0..final-1
  reward_row_ = flow_rows;
  budget_row_ = flow_rows + 1;
  const int rows = flow_rows + 2;
  // Column-ordered arrays, handed to CLP in one piece (appending columns one by one is quadratic).
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> index;
  std::vector<double> value;
  index.reserve(4 * actions.size());
  value.reserve(4 * actions.size());
  std::vector<double> col_lb(actions.size(), 0.0), col_ub(actions.size(), 1.0), obj(actions.size());
  for (std::size_t a = 0; a < actions.size(); ++a) {
    const DmdpAction& act = actions[a];
    index.push_back(act.from), value.push_back(1.0);                                   // leaves s
    if (act.to != dmdp_.finalState()) index.push_back(act.to), value.push_back(-1.0);  // enters s'
    index.push_back(reward_row_), value.push_back(act.reward);
    index.push_back(budget_row_), value.push_back(act.cost);
    starts.push_back(static_cast<CoinBigIndex>(index.size()));
    obj[a] = act.cost;
  }
  CoinPackedMatrix matrix(true, rows, static_cast<int>(actions.size()), static_cast<CoinBigIndex>(index.size()),
                          value.data(), index.data(), starts.data(), nullptr);
  std::vector<double> row_lb(rows, 0.0), row_ub(rows, 0.0);
  row_lb[dmdp_.initialState()] = row_ub[dmdp_.initialState()] = 1.0;  // alpha_{s0} = 1
  // Reward and time rows are sums of non-negative terms: 0 as their unused lower bound is exact,
  // and no row is left free (-inf, inf), which CBC was seen to mishandle in adaptive-milp.
  row_lb[reward_row_] = 0.0;
  row_ub[reward_row_] = kInf;
  row_lb[budget_row_] = 0.0;
  row_ub[budget_row_] = kInf;
  model_->loadProblem(matrix, col_lb.data(), col_ub.data(), obj.data(), row_lb.data(), row_ub.data());
  for (int c = 0; c < model_->getNumCols(); ++c) model_->setInteger(c);
  model_->setObjSense(1.0);
  nameColumns(*model_);
}

DmdpMilp::~DmdpMilp() = default;

void DmdpMilp::setMinReward(double r) { model_->setRowLower(reward_row_, r > 0 ? r - toleranceFor(r) : 0.0); }

void DmdpMilp::setBudgetRow(std::optional<double> b) {
  model_->setRowUpper(budget_row_, b ? *b + toleranceFor(*b) : kInf);
}

void DmdpMilp::setObjectiveWeights(double time_weight, double reward_weight) {
  const auto& actions = dmdp_.actions();
  for (std::size_t a = 0; a < actions.size(); ++a)
    model_->setObjCoeff(static_cast<int>(a), time_weight * actions[a].cost - reward_weight * actions[a].reward);
}

std::vector<int> DmdpMilp::pathOf(const std::vector<double>& x) const {
  const auto& states = dmdp_.states();
  const auto& actions = dmdp_.actions();
  std::vector<int> nodes;
  std::size_t on_path = 0, chosen_total = 0;
  for (double v : x) chosen_total += v > 0.5;
  for (int s = dmdp_.initialState(); s != dmdp_.finalState();) {
    int chosen = -1;
    for (int a = states[s].first_action; a < states[s].first_action + states[s].num_actions; ++a) {
      if (x[a] > 0.5) {
        if (chosen >= 0) throw SolverError("MILP.7 solution violates Theorem 1: two actions chosen in one state");
        chosen = a;
      } else if (x[a] > 1e-6) {
        throw SolverError("MILP.7 solution violates Theorem 1: fractional occupation measure");
      }
    }
    if (chosen < 0)
      throw SolverError("MILP.7 solution violates Theorem 1: the path from s0 stops before the final state");
    ++on_path;
    if (actions[chosen].viewpoint != 0) nodes.push_back(actions[chosen].viewpoint);
    s = actions[chosen].to;
  }
  if (on_path != chosen_total)
    throw SolverError("MILP.7 solution violates Theorem 1: occupation measures off the path from s0");
  return nodes;
}

std::vector<double> DmdpMilp::occupationOf(const std::vector<int>& nodes) const {
  const auto& states = dmdp_.states();
  const auto& actions = dmdp_.actions();
  std::vector<double> x(actions.size(), 0.0);
  int s = dmdp_.initialState();
  auto take = [&](int viewpoint) {
    for (int a = states[s].first_action; a < states[s].first_action + states[s].num_actions; ++a)
      if (actions[a].viewpoint == viewpoint) {
        x[a] = 1.0;
        s = actions[a].to;
        return;
      }
    throw SolverError("plan is not a path of the DMDP");
  };
  for (int w : nodes) take(w);
  take(0);
  return x;
}

DmdpMilp::Solution DmdpMilp::solve(double time_limit_s, const std::vector<int>* start_nodes, bool verbose) const {
  CbcSettings settings;
  settings.time_limit_s = time_limit_s;
  settings.verbose = verbose;
  // CBC's preprocessing (probing thousands of flow binaries) took ~95% of the solve time on
  // MILP.7 (6 objects x 4 viewpoints: 4.6 s with it, 0.22 s without); the LP is near-integral.
  settings.preprocess = false;
  if (start_nodes) settings.start = occupationOf(*start_nodes);
  settings.cancel = cancel_;
  settings.memory_limit_mb = max_memory_mb_;
  settings.fault = fault_;
  settings.extra_args = extra_args_;
  const CbcOutcome out = solveWithCbc(*model_, settings);
  Solution sol;
  sol.failure = out.failure;
  sol.status = out.status;
  sol.objective = out.objective;
  sol.best_bound = out.best_bound;
  sol.seconds = out.seconds;
  if (out.status == CbcOutcome::Status::Optimal || out.status == CbcOutcome::Status::Feasible)
    sol.plan = planFromNodes(problem_, pathOf(out.x));
  return sol;
}

DmdpMilp::Relaxation DmdpMilp::solveRelaxation() const {
  OsiClpSolverInterface lp(*model_);
  for (int c = 0; c < lp.getNumCols(); ++c) lp.setContinuous(c);
  lp.messageHandler()->setLogLevel(0);
  lp.getModelPtr()->messageHandler()->setLogLevel(0);
  lp.initialSolve();
  Relaxation r;
  if (!lp.isProvenOptimal()) return r;
  r.feasible = true;
  r.objective = lp.getObjValue();
  r.x.assign(lp.getColSolution(), lp.getColSolution() + lp.getNumCols());
  const auto& states = dmdp_.states();
  const auto& actions = dmdp_.actions();
  for (int s = 0; s < dmdp_.finalState(); ++s) {
    int positive = 0;
    for (int a = states[s].first_action; a < states[s].first_action + states[s].num_actions; ++a)
      positive += r.x[a] > 1e-7;
    r.fractional_states += positive > 1;
  }
  // Eq. 3: pi(s, a) = x_{s,a} / sum_a x_{s,a}; follow the most probable action.
  for (int s = dmdp_.initialState(); s != dmdp_.finalState();) {
    int best = -1;
    for (int a = states[s].first_action; a < states[s].first_action + states[s].num_actions; ++a)
      if (best < 0 || r.x[a] > r.x[best]) best = a;
    if (actions[best].viewpoint != 0) r.argmax_path_nodes.push_back(actions[best].viewpoint);
    s = actions[best].to;
  }
  return r;
}

SolveResult DmdpMilpSolver::solve(const SearchProblem& problem, const SolveOptions& options) {
  validateOptions(options);
  SolveResult res = solveIterativeMilp(problem, options);
  finishResult(problem, options, res);
  return res;
}

SolveResult DmdpLpSolver::solve(const SearchProblem& problem, const SolveOptions& options) {
  validateOptions(options);
  const auto t0 = std::chrono::steady_clock::now();
  DmdpMilp milp(problem, options.max_states, options.max_memory_mb);
  milp.setMinReward(options.min_reward);
  milp.setBudgetRow(options.budget);
  const DmdpMilp::Relaxation rel = milp.solveRelaxation();
  SolveResult res;
  res.solver = name();
  res.stats["states"] = static_cast<double>(milp.dmdp().states().size());
  res.stats["state_actions"] = static_cast<double>(milp.dmdp().actions().size());
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!rel.feasible) {
    res.status = SolveStatus::Infeasible;
    res.message = "LP.2 + Eq. 4 is infeasible within the budget";
    return res;
  }
  res.stats["lp_mission_time"] = rel.objective;
  res.stats["fractional_states"] = rel.fractional_states;
  res.plan = planFromNodes(problem, rel.argmax_path_nodes);
  const PlanEvaluation ev = evaluatePlan(problem, res.plan);
  const bool ok = fitsBudget(ev.mission_time, options.budget) && rewardReaches(ev.reward, options.min_reward);
  res.status = ok ? SolveStatus::Feasible : SolveStatus::Infeasible;
  res.message = "LP relaxation (diagnostic): the policy is stochastic in " + std::to_string(rel.fractional_states) +
                " states; the plan follows the most probable action of Eq. 3" +
                (ok ? "" : " and breaks the budget or min_reward");
  res.reward = ev.reward;
  res.mission_time = ev.mission_time;
  if (!ok) res.plan = {};
  if (!ok) res.reward = res.mission_time = 0.0;
  return res;
}

}  // namespace osp
