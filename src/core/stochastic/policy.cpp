#include "object_search_planner/core/stochastic/policy.h"

#include <algorithm>
#include <functional>
#include <map>
#include <utility>

namespace osp {

namespace {

struct SubResult {
  double reward = 0.0;  // expected reward collected from here on
  double time = 0.0;    // expected mission time at the end of the branch
  double worst = 0.0;   // longest branch among those with probability > 0
  double looks = 0.0;
  std::size_t branches = 0;
};

std::size_t saturatingAdd(std::size_t a, std::size_t b) {
  return a > static_cast<std::size_t>(-1) - b ? static_cast<std::size_t>(-1) : a + b;
}

// Walks every branch; a node reached twice with the same history is evaluated once.
class PolicyChecker {
 public:
  PolicyChecker(const SearchProblem& p, const Policy& pol, double budget, int max_looks)
      : p_(p),
        pol_(pol),
        budget_(budget),
        max_looks_(max_looks),
        identified_(p.numObjects(), 0),
        used_(p.numNodes(), 0),
        looks_(p.numObjects(), 0) {}

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  // The branch continues at `index` from node `here`, having left it at time `departure`.
  SubResult walk(int index, int here, double departure, const std::string& branch) {
    SubResult home;
    if (index < 0) {
      home.time = departure + p_.travel(here, 0);
      if (here == 0) home.time = departure;  // never left: mission time 0
      home.worst = home.time;
      home.branches = 1;
      if (!fitsBudget(home.time, budget_))
        fail(branch + ": back home at " + std::to_string(home.time) + " s, over the budget " + std::to_string(budget_) +
             " s");
      return home;
    }
    if (index >= static_cast<int>(pol_.nodes.size())) {
      fail(branch + ": node index " + std::to_string(index) + " out of range");
      return home;
    }
    const PolicyNode& n = pol_.nodes[index];
    if (n.object < 0 || n.object >= static_cast<int>(p_.numObjects()) || n.viewpoint < 0 ||
        n.viewpoint >= static_cast<int>(p_.objects[n.object].viewpoints.size())) {
      fail(branch + ": no such object/viewpoint");
      return home;
    }
    const int node = p_.node(n.object, n.viewpoint);
    const std::string where = branch + " -> " + p_.objects[n.object].id + "[" + std::to_string(n.viewpoint) + "]";
    const double expected_arrival = departure + p_.travel(here, node);
    if (std::abs(expected_arrival - n.arrival) > toleranceFor(expected_arrival) * 1e3) {
      fail(where + ": arrival " + std::to_string(n.arrival) + " s, the travel times give " +
           std::to_string(expected_arrival) + " s");
      return home;
    }
    if (identified_[n.object]) {
      fail(where + ": the object is already identified on this branch");
      return home;
    }
    if (used_[node]) {
      fail(where + ": the viewpoint is used twice on this branch");
      return home;
    }
    if (looks_[n.object] >= max_looks_) {
      fail(where + ": more than " + std::to_string(max_looks_) + " looks at the object");
      return home;
    }
    const auto key = std::make_pair(index, historyKey());
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;

    const Viewpoint& vp = p_.viewpointAt(node);
    const double leave = n.arrival + vp.observe_time;
    const double p = vp.p_success;
    used_[node] = 1;
    ++looks_[n.object];
    identified_[n.object] = 1;
    const SubResult s = walk(n.on_success, node, leave, where + " (found)");
    identified_[n.object] = 0;
    SubResult f;
    if (!failed()) f = walk(n.on_failure, node, leave, where + " (missed)");
    --looks_[n.object];
    used_[node] = 0;

    SubResult r;
    r.reward = p * (p_.objects[n.object].reward + s.reward) + (1.0 - p) * f.reward;
    r.time = p * s.time + (1.0 - p) * f.time;
    r.looks = 1.0 + p * s.looks + (1.0 - p) * f.looks;
    r.worst = p < 1.0 ? std::max(s.worst, f.worst) : s.worst;
    r.branches = saturatingAdd(s.branches, f.branches);
    memo_.emplace(key, r);
    return r;
  }

 private:
  // What the rest of a branch may still do, which is all its checks and values depend on: the
  // viewpoints it may not observe (used, or of an identified object, or of an object out of
  // looks) and, with a finite cap, the looks left at the others. Finding an object and missing
  // its last viewpoint lead to the same key, so a DAG that shares those sub-policies is walked
  // once per node, not once per history (which is exponential).
  std::string historyKey() const {
    std::string k(p_.numNodes(), '\0');
    for (std::size_t w = 1; w < p_.numNodes(); ++w) {
      const int o = p_.objectOf(static_cast<int>(w));
      k[w] = used_[w] || identified_[o] || looks_[o] >= max_looks_;
    }
    if (max_looks_ != kUnlimitedLooks)
      for (std::size_t o = 0; o < p_.numObjects(); ++o)
        k.push_back(identified_[o] || looks_[o] >= max_looks_ ? '\xff' : static_cast<char>(std::min(looks_[o], 254)));
    return k;
  }
  void fail(const std::string& why) {
    if (error_.empty()) error_ = why;
  }

  const SearchProblem& p_;
  const Policy& pol_;
  double budget_;
  int max_looks_;
  std::vector<char> identified_, used_;
  std::vector<int> looks_;
  std::map<std::pair<int, std::string>, SubResult> memo_;
  std::string error_;
};

}  // namespace

PolicyEvaluation evaluatePolicy(const SearchProblem& problem, const Policy& policy, double budget, int max_looks) {
  PolicyEvaluation ev;
  PolicyChecker checker(problem, policy, budget, max_looks);
  const SubResult r = checker.walk(policy.root, 0, 0.0, "root");
  if (checker.failed()) {
    ev.valid = false;
    ev.error = checker.error();
    return ev;
  }
  ev.expected_reward = r.reward;
  ev.expected_mission_time = r.time;
  ev.worst_mission_time = r.worst;
  ev.expected_looks = r.looks;
  ev.branches = r.branches;
  return ev;
}

double latestReturnBelow(const SearchProblem& problem, const Policy& policy, int node) {
  std::vector<double> memo(policy.nodes.size(), -1.0);
  std::vector<char> done(policy.nodes.size(), 0);
  // Children always come from a later decision, so the recursion ends; depth <= viewpoints.
  std::function<double(int)> latest = [&](int i) -> double {
    if (done[i]) return memo[i];
    const PolicyNode& n = policy.nodes[i];
    const int v = problem.node(n.object, n.viewpoint);
    const double leave = n.arrival + problem.viewpointAt(v).observe_time;
    const auto end = [&](int child) { return child < 0 ? leave + problem.travel(v, 0) : latest(child); };
    double t = end(n.on_success);
    if (problem.viewpointAt(v).p_success < 1.0) t = std::max(t, end(n.on_failure));
    done[i] = 1;
    return memo[i] = t;
  };
  return node < 0 ? -1.0 : latest(node);
}

Policy subPolicy(const Policy& policy, int node) {
  Policy out;
  if (node < 0) return out;
  std::vector<int> renumbered(policy.nodes.size(), -1);
  std::function<int(int)> copy = [&](int i) -> int {
    if (i < 0) return -1;
    if (renumbered[i] >= 0) return renumbered[i];
    const int k = static_cast<int>(out.nodes.size());
    renumbered[i] = k;
    out.nodes.push_back(policy.nodes[i]);
    const int s = copy(policy.nodes[i].on_success);
    const int f = copy(policy.nodes[i].on_failure);
    out.nodes[k].on_success = s;
    out.nodes[k].on_failure = f;
    return k;
  };
  out.root = copy(node);
  return out;
}

Plan allSuccessBranch(const Policy& policy) {
  Plan plan;
  for (int i = policy.root;
       i >= 0 && i < static_cast<int>(policy.nodes.size()) && plan.steps.size() <= policy.nodes.size();
       i = policy.nodes[i].on_success)
    plan.steps.push_back({policy.nodes[i].object, policy.nodes[i].viewpoint});
  return plan;
}

Policy policyFromPlan(const SearchProblem& problem, const Plan& plan) {
  Policy pol;
  const PlanEvaluation ev = evaluatePlan(problem, plan);
  if (!ev.valid) return pol;  // an invalid plan has no policy; callers check plans first
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const int next = k + 1 < plan.steps.size() ? static_cast<int>(k + 1) : -1;
    pol.nodes.push_back({plan.steps[k].object, plan.steps[k].viewpoint, ev.arrival[k], next, next});
  }
  pol.root = pol.nodes.empty() ? -1 : 0;
  return pol;
}

PolicySummary summarizePolicy(const Policy& policy, const PolicyEvaluation& ev) {
  PolicySummary s;
  s.expected_reward = ev.expected_reward;
  s.expected_mission_time = ev.expected_mission_time;
  s.worst_mission_time = ev.worst_mission_time;
  s.expected_looks = ev.expected_looks;
  s.policy_nodes = policy.nodes.size();
  s.branches = ev.branches;
  return s;
}

}  // namespace osp
