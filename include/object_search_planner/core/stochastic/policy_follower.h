// Serving an adaptive policy during a mission: after each observation the next decision comes
// from the policy itself (no re-solve) when the outcome is one the policy foresaw and the robot is
// not so late that the rest of the policy could overrun the budget. ROS-free; the planner node
// holds one per policy it published.
#pragma once

#include <memory>
#include <string>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/stochastic/policy.h"

namespace osp {

class PolicyFollower {
 public:
  /// `problem` is the one the policy was solved on; times are seconds since that solve's start.
  PolicyFollower(std::shared_ptr<const SearchProblem> problem, std::shared_ptr<const Policy> policy, double budget);

  struct Decision {
    bool followed = false;        ///< false: the policy cannot answer; re-solve
    std::string reason;           ///< why not (or what was followed), for the log and the answer
    Plan remaining;               ///< followed: the next decisions on the all-success branch (empty = go home)
    double planned_return = 0.0;  ///< followed: the latest return home of the rest of the policy (s)
    double planned_now = 0.0;     ///< followed: the policy's time of this decision (the planned departure)
  };

  /// An observation of `object_id` ended: identified (or rejected: the object leaves either way)
  /// or missed, `elapsed_s` after the solve's start. Advances the policy when it foresaw this.
  Decision observe(const std::string& object_id, bool object_left, double elapsed_s);

  /// The object the policy is looking for next ("" = going home).
  std::string expectedObject() const;
  const SearchProblem& problem() const { return *problem_; }
  const Policy& policy() const { return *policy_; }
  /// The decision in progress (-1 = going home).
  int current() const { return current_; }

 private:
  std::shared_ptr<const SearchProblem> problem_;
  std::shared_ptr<const Policy> policy_;
  double budget_;
  int current_;
};

}  // namespace osp
