#include "object_search_planner/core/problem.h"

#include <cmath>
#include <set>
#include <sstream>

#include "object_search_planner/core/errors.h"

namespace osp {

void indexNodes(const std::vector<SearchObject>& objects, std::vector<int>& node_object, std::vector<int>& first_node) {
  node_object.assign(1, -1);
  first_node.clear();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    first_node.push_back(static_cast<int>(node_object.size()));
    node_object.insert(node_object.end(), objects[i].viewpoints.size(), static_cast<int>(i));
  }
  if (node_object.size() > kMaxProblemNodes)
    throw InputError("objects: " + std::to_string(node_object.size() - 1) + " viewpoints exceed the limit of " +
                     std::to_string(kMaxProblemNodes - 1));
}

double maxRewardOf(const std::vector<SearchObject>& objects) {
  double total = 0.0;
  for (const auto& o : objects) {
    double best_p = 0.0;
    for (const auto& v : o.viewpoints) best_p = std::max(best_p, v.p_success);
    total += o.reward * best_p;
  }
  return total;
}

void SearchProblem::finalize(double speed_for_euclidean) {
  indexNodes(objects, node_object_, first_node_);
  if (travel_.empty()) {
    if (!(speed_for_euclidean > 0.0) || !std::isfinite(speed_for_euclidean))
      throw InputError("speed: must be a finite number > 0 when travel_time is absent");
    const std::size_t n = numNodes();
    travel_.assign(n * n, 0.0);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        const Pose2D& pa = poseOf(static_cast<int>(a));
        const Pose2D& pb = poseOf(static_cast<int>(b));
        travel_[a * n + b] = std::hypot(pa.x - pb.x, pa.y - pb.y) / speed_for_euclidean;
      }
  }
}

bool SearchProblem::isSymmetric() const {
  const std::size_t n = numNodes();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (travel_[a * n + b] != travel_[b * n + a]) return false;
  return true;
}

double SearchProblem::maxReward() const { return maxRewardOf(objects); }

namespace {
void requireFinite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw InputError(field + ": must be a finite number");
}
}  // namespace

void validateObjects(const std::vector<SearchObject>& objects) {
  std::set<std::string> ids;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SearchObject& o = objects[i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (o.id.empty()) throw InputError(where + ".id: must be a non-empty string");
    if (!ids.insert(o.id).second) throw InputError(where + ".id: duplicate object id '" + o.id + "'");
    if (!std::isfinite(o.reward) || !(o.reward > 0)) throw InputError(where + ".reward: must be a finite number > 0");
    for (std::size_t j = 0; j < o.viewpoints.size(); ++j) {
      const Viewpoint& v = o.viewpoints[j];
      const std::string vw = where + ".viewpoints[" + std::to_string(j) + "]";
      requireFinite(v.pose.x, vw + ".x");
      requireFinite(v.pose.y, vw + ".y");
      requireFinite(v.pose.yaw, vw + ".yaw");
      if (!std::isfinite(v.observe_time) || v.observe_time < 0)
        throw InputError(vw + ".observe_time: must be a finite number >= 0");
      if (!std::isfinite(v.p_success) || !(v.p_success > 0) || v.p_success > 1)
        throw InputError(vw + ".p_success: must be in (0, 1]");
    }
  }
}

void validateProblem(const SearchProblem& p) {
  requireFinite(p.start.x, "start.x");
  requireFinite(p.start.y, "start.y");
  requireFinite(p.start.yaw, "start.yaw");
  if (p.budget && (!std::isfinite(*p.budget) || *p.budget < 0))
    throw InputError("budget: must be a finite number >= 0");
  validateObjects(p.objects);
  const std::size_t n = p.numNodes();
  if (p.travelMatrix().size() != n * n) {
    std::ostringstream os;
    os << "travel_time: expected a " << n << "x" << n << " matrix (start + " << n - 1 << " viewpoints)";
    throw InputError(os.str());
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const double t = p.travelMatrix()[a * n + b];
      if (!std::isfinite(t) || t < 0)
        throw InputError("travel_time[" + std::to_string(a) + "][" + std::to_string(b) +
                         "]: must be a finite number >= 0");
    }
}

PlanEvaluation evaluatePlan(const SearchProblem& p, const Plan& plan) {
  PlanEvaluation ev;
  std::vector<char> seen(p.numObjects(), 0);
  int here = 0;
  double t = 0.0;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const PlanStep& s = plan.steps[k];
    if (s.object < 0 || s.object >= static_cast<int>(p.numObjects()) || s.viewpoint < 0 ||
        s.viewpoint >= static_cast<int>(p.objects[s.object].viewpoints.size())) {
      ev.valid = false;
      ev.error = "step " + std::to_string(k) + ": no such object/viewpoint";
      return ev;
    }
    if (seen[s.object]) {
      ev.valid = false;
      ev.error = "step " + std::to_string(k) + ": object '" + p.objects[s.object].id + "' visited twice";
      return ev;
    }
    seen[s.object] = 1;
    const int node = p.node(s.object, s.viewpoint);
    t += p.travel(here, node);
    ev.arrival.push_back(t);
    t += p.observeTime(node);
    ev.departure.push_back(t);
    ev.reward += p.nodeReward(node);
    here = node;
  }
  t += p.travel(here, 0);
  ev.mission_time = plan.steps.empty() ? 0.0 : t;
  return ev;
}

SearchProblem withoutViewpoints(const SearchProblem& p, const std::function<bool(int, const Viewpoint&)>& drop) {
  SearchProblem q;
  q.name = p.name;
  q.start = p.start;
  q.budget = p.budget;
  std::vector<int> keep{0};
  for (std::size_t i = 0; i < p.numObjects(); ++i) {
    SearchObject o{p.objects[i].id, p.objects[i].reward, {}};
    for (std::size_t v = 0; v < p.objects[i].viewpoints.size(); ++v)
      if (!drop(static_cast<int>(i), p.objects[i].viewpoints[v])) {
        o.viewpoints.push_back(p.objects[i].viewpoints[v]);
        keep.push_back(p.node(static_cast<int>(i), static_cast<int>(v)));
      }
    if (!o.viewpoints.empty()) q.objects.push_back(std::move(o));
  }
  const std::size_t n = keep.size();
  q.travelMatrix().resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) q.travelMatrix()[a * n + b] = p.travel(keep[a], keep[b]);
  q.finalize();
  return q;
}

Plan planFromNodes(const SearchProblem& p, const std::vector<int>& nodes) {
  Plan plan;
  for (int n : nodes) plan.steps.push_back({p.objectOf(n), p.viewpointIndexOf(n)});
  return plan;
}

std::vector<int> nodesOfPlan(const SearchProblem& p, const Plan& plan) {
  std::vector<int> nodes;
  for (const auto& s : plan.steps) nodes.push_back(p.node(s.object, s.viewpoint));
  return nodes;
}

bool lexBetter(double ra, double ta, double rb, double tb) {
  const double rt = toleranceFor(std::max(std::abs(ra), std::abs(rb)));
  if (ra > rb + rt) return true;
  if (ra < rb - rt) return false;
  return ta < tb - toleranceFor(std::max(std::abs(ta), std::abs(tb)));
}

}  // namespace osp
