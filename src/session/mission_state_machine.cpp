#include "object_search_planner/session/mission_state_machine.h"

#include <utility>

namespace osp {

const char* toString(ObservationOutcome outcome) {
  switch (outcome) {
    case ObservationOutcome::Identified: return "identified";
    case ObservationOutcome::Rejected: return "rejected";
    case ObservationOutcome::Failed: break;
  }
  return "failed";
}

MissionStateMachine::MissionStateMachine(int max_failures_per_object) : max_failures_(max_failures_per_object) {}

void MissionStateMachine::setTeam(bool lead) {
  if (state_ != State::Idle) return;
  team_ = true;
  lead_ = lead;
}

MissionCommand MissionStateMachine::start(double budget_left) {
  if (state_ != State::Idle) return {};
  round_ = 1;
  return beginRound(budget_left);
}

MissionCommand MissionStateMachine::beginRound(double budget_left) {
  end_reason_.clear();
  planned_home_drive_.reset();
  home_plan_ = -1;
  first_plan_of_round_ = true;
  return requestPlan(budget_left);
}

MissionCommand MissionStateMachine::requestPlan(double budget_left) {
  if (budget_left <= 0) return goHome("budget spent");
  state_ = State::Planning;
  known_at_last_plan_ = std::set<std::string>(candidates_.begin(), candidates_.end());
  MissionCommand c;
  c.type = MissionCommand::Type::RequestPlan;
  c.budget_left = budget_left;
  c.exclude.assign(finished_.begin(), finished_.end());
  if (team_) c.source = lead_ && !team_planned_ ? MissionCommand::Source::TeamCall : MissionCommand::Source::TeamWait;
  return c;
}

bool MissionStateMachine::stalePlan(const MissionPlan& plan) const {
  if (plan.viewpoints.empty()) return false;
  const MissionPlan::Viewpoint& v = plan.viewpoints.front();
  return decided_.count(v.object_id) || (!v.viewpoint_id.empty() && used_viewpoints_.count(v.viewpoint_id));
}

MissionCommand MissionStateMachine::onPlan(const MissionPlan& plan, double budget_left) {
  if (state_ != State::Planning) return {};  // e.g. a late answer mid-leg: the leg goes on
  const int index = plans_received_++;
  if (team_) {
    team_planned_ = true;
    // The planner's replan for another robot's result, made before this robot's: not ours to follow.
    if (stalePlan(plan)) {
      MissionCommand c = requestPlan(budget_left);
      c.stale = c.type == MissionCommand::Type::RequestPlan;
      return c;
    }
  }
  if (team_ && plan.viewpoints.empty() && budget_left > plan.mission_time) {
    // Nothing for this robot now; the team's next replan (a result, a new candidate, a robot
    // lost) may give it objects: wait for a newer plan while budget is left (the executor's
    // wait is bounded by team_plan_wait, then it goes home).
    MissionCommand c = requestPlan(budget_left);
    c.stale = c.type == MissionCommand::Type::RequestPlan;
    c.reason = "plan empty";
    return c;
  }
  const bool first = first_plan_of_round_;
  first_plan_of_round_ = false;
  if (plan.viewpoints.empty()) {
    // The round's first plan empty: its mission time is the planned drive home (from here).
    if (first) planned_home_drive_ = plan.mission_time, home_plan_ = index;
    return goHome("plan empty");
  }
  // Home from the last viewpoint reached: the planned home drive known from there stays.
  if (budget_left <= 0) return goHome("budget spent");
  planned_home_drive_.reset();
  home_plan_ = -1;
  current_ = plan.viewpoints.front();
  current_plan_ = index;
  current_plan_mission_time_ = plan.mission_time;
  current_plan_size_ = plan.viewpoints.size();
  state_ = State::Driving;
  MissionCommand c;
  c.type = MissionCommand::Type::DriveToViewpoint;
  c.object_id = current_.object_id;
  c.plan_index = index;
  return c;
}

MissionCommand MissionStateMachine::onNoPlan(const std::string& reason) {
  if (state_ != State::Planning) return {};
  return goHome(reason);
}

MissionCommand MissionStateMachine::replanInstead(double budget_left) {
  if (state_ != State::Driving) return {};
  return requestPlan(budget_left);
}

MissionCommand MissionStateMachine::abandonPlan(const std::string& reason) {
  if (state_ != State::Driving) return {};
  return goHome(reason);
}

MissionCommand MissionStateMachine::onArrived() {
  if (state_ != State::Driving) return {};
  state_ = State::Observing;
  MissionCommand c;
  c.type = MissionCommand::Type::Observe;
  c.object_id = current_.object_id;
  return c;
}

MissionCommand MissionStateMachine::onDriveFailed(double budget_left) {
  if (state_ != State::Driving) return {};
  ++failures_[current_.object_id];
  finished_.insert(current_.object_id);  // unreachable from here: not worth another plan
  if (!team_) return requestPlan(budget_left);
  if (!current_.viewpoint_id.empty()) used_viewpoints_.insert(current_.viewpoint_id);
  // The planner counts kUnreachedInARowLost in a row as this robot lost: no plan will come.
  MissionCommand c = ++unreached_in_a_row_ >= kUnreachedInARowLost
                         ? goHome("lost: " + std::to_string(unreached_in_a_row_) + " viewpoints unreached in a row")
                         : requestPlan(budget_left);
  c.unreached_object = current_.object_id;
  c.unreached_viewpoint = current_.viewpoint_id;
  return c;
}

MissionCommand MissionStateMachine::onObservation(const std::string& object_id, ObservationOutcome outcome,
                                                  double budget_left) {
  if (state_ != State::Observing || object_id != current_.object_id) return {};
  if (outcome != ObservationOutcome::Failed || ++failures_[object_id] >= max_failures_) finished_.insert(object_id);
  if (team_) {
    unreached_in_a_row_ = 0;
    if (!current_.viewpoint_id.empty()) used_viewpoints_.insert(current_.viewpoint_id);
    if (outcome != ObservationOutcome::Failed) decided_.insert(object_id);
  }
  // The plan's last viewpoint: the rest of its mission time is the planned drive home.
  if (current_plan_size_ == 1)
    planned_home_drive_ = current_plan_mission_time_ - current_.departure_time, home_plan_ = current_plan_;
  return requestPlan(budget_left);
}

MissionCommand MissionStateMachine::goHome(const std::string& reason) {
  state_ = State::GoingHome;
  end_reason_ = reason;
  MissionCommand c;
  c.type = MissionCommand::Type::DriveHome;
  c.reason = reason;
  c.plan_index = home_plan_;
  c.planned_home_drive = planned_home_drive_;
  c.leave_team = team_;  // so that the planner's next replans give this robot nothing
  return c;
}

MissionCommand MissionStateMachine::onHomeDriveDone(bool reached, double budget_left) {
  if (state_ != State::GoingHome) return {};
  returned_home_ = reached;
  // Candidates first seen on the way (after the last plan) are worth another round, whether or
  // not the robot got home. Not in a team: it has left the team on its way home.
  if (!team_ && end_reason_ == "plan empty" && budget_left > 0 && newCandidates()) {
    ++round_;
    return beginRound(budget_left);
  }
  state_ = State::Done;
  MissionCommand c;
  c.type = MissionCommand::Type::Finish;
  c.reason = end_reason_;
  return c;
}

void MissionStateMachine::setCandidates(std::vector<std::string> ids) { candidates_ = std::move(ids); }

bool MissionStateMachine::newCandidates() const {
  for (const auto& id : candidates_)
    if (!finished_.count(id) && !known_at_last_plan_.count(id)) return true;
  return false;
}

int MissionStateMachine::openCandidates() const {
  int open = 0;
  for (const auto& id : candidates_) open += !finished_.count(id);
  return open;
}

}  // namespace osp
