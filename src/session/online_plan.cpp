#include "object_search_planner/session/online_plan.h"

namespace osp {

OnlineRoute timedRoute(const SearchProblem& p, std::vector<int> nodes) {
  OnlineRoute r;
  r.nodes = std::move(nodes);
  double t = 0.0;
  int at = 0;
  for (int node : r.nodes) {
    t += p.travel(at, node);
    r.arrival.push_back(t);
    t += p.observeTime(node);
    r.departure.push_back(t);
    at = node;
  }
  r.mission_time = r.nodes.empty() ? 0.0 : t + p.travel(at, 0);
  r.value = openLoopValue(p, MissionState::start(p), r.nodes);
  return r;
}

OnlineRoute multiLookRoute(const SearchProblem& p, const OnlinePolicyOptions& options) {
  const MultiLookPlan plan = planMultiLook(p, MissionState::start(p), options);
  OnlineRoute r = timedRoute(p, plan.route);
  r.rounds = plan.rounds;
  return r;
}

}  // namespace osp
