#include "object_search_planner/core/stochastic/policy_follower.h"

#include <sstream>

#include "object_search_planner/core/errors.h"

namespace osp {

PolicyFollower::PolicyFollower(std::shared_ptr<const SearchProblem> problem, std::shared_ptr<const Policy> policy,
                               double budget)
    : problem_(std::move(problem)),
      policy_(std::move(policy)),
      budget_(budget),
      current_(policy_ ? policy_->root : -1) {
  if (!problem_ || !policy_) throw InputError("policy: missing problem or policy");
}

std::string PolicyFollower::expectedObject() const {
  return current_ < 0 ? std::string() : problem_->objects[policy_->nodes[current_].object].id;
}

PolicyFollower::Decision PolicyFollower::observe(const std::string& object_id, bool object_left, double elapsed_s) {
  Decision d;
  if (current_ < 0) {
    d.reason = "the policy had sent the robot home; a result for '" + object_id + "' is not in it";
    return d;
  }
  const PolicyNode& n = policy_->nodes[current_];
  const std::string& expected = problem_->objects[n.object].id;
  if (object_id != expected) {
    d.reason = "result for '" + object_id + "' while the policy was looking at '" + expected + "'";
    return d;
  }
  const int v = problem_->node(n.object, n.viewpoint);
  const int next = object_left ? n.on_success : n.on_failure;
  const double planned_departure = n.arrival + problem_->observeTime(v);
  const double late = elapsed_s - planned_departure;
  // The rest of the policy was timed from the planned departure; lateness shifts all of it.
  const double planned_return =
      next < 0 ? planned_departure + problem_->travel(v, 0) : latestReturnBelow(*problem_, *policy_, next);
  if (late > 0 && !fitsBudget(planned_return + late, budget_)) {
    std::ostringstream why;
    why << "running " << late << " s late: the rest of the policy could end at " << planned_return + late
        << " s, over the budget " << budget_ << " s";
    d.reason = why.str();
    return d;
  }
  current_ = next;
  d.followed = true;
  d.remaining = allSuccessBranch(subPolicy(*policy_, next));
  d.planned_return = planned_return;
  d.planned_now = planned_departure;
  d.reason = (object_left ? "'" + object_id + "' done (identified or rejected)" : "missed '" + object_id + "'") + ": " +
             (next < 0 ? "the policy goes home" : "next '" + expectedObject() + "' from the policy");
  return d;
}

}  // namespace osp
