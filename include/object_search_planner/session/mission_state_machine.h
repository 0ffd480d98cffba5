// The executor's mission decisions, ROS-free: what to do after a plan arrives, after an
// observation, after a failed drive, when the budget is spent and when to go home. Inputs are
// events (with the budget left at that moment, measured by the caller on its mission clock),
// outputs are commands the caller carries out (plan request, drive, observe, drive home, finish).
// Events that do not fit the current state (a plan nobody asked for, an observation of another
// object) change nothing and return a `None` command. Not thread-safe: one caller at a time.
// Team mode (setTeam, before start): plans come from the team planner (the lead's first request
// calls plan_team, every other request waits for the planner's replan after this robot's last
// result), a failed drive is reported as UNREACHED, two in a row end the mission (the planner
// counts the robot lost), a robot going home leaves the team, and there is no second round.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace osp {

enum class ObservationOutcome { Identified, Rejected, Failed };

/// "identified" | "rejected" | "failed": the words of the mission report.
const char* toString(ObservationOutcome outcome);

/// What the state machine needs of a plan: its viewpoints' objects and times, and its mission time.
struct MissionPlan {
  struct Viewpoint {
    std::string object_id;
    double arrival_time = 0;    ///< s from the plan's start
    double departure_time = 0;  ///< s from the plan's start
    std::string viewpoint_id;   ///< the planner's Viewpoint.viewpoint_id ("" = none)
  };
  std::vector<Viewpoint> viewpoints;
  double mission_time = 0;  ///< s, home included
};

struct MissionCommand {
  /// RequestPlan: where the plan comes from.
  enum class Source {
    PlanSearch,  ///< one robot: call plan_search
    TeamCall,    ///< team lead, first request: call plan_team for the whole team
    TeamWait     ///< team: wait for the planner's plan for this robot made after its last result
  };
  enum class Type {
    None,              ///< the event changed nothing: carry on with what you were doing
    RequestPlan,       ///< ask for a plan within budget_left, excluding `exclude`
    DriveToViewpoint,  ///< drive to the first viewpoint of plan `plan_index` (object_id's)
    Observe,           ///< identify object_id from here
    DriveHome,         ///< end of a round: reason says why; planned_home_drive if known
    Finish             ///< the mission is over: write the report
  };
  Type type = Type::None;
  std::string object_id;  ///< DriveToViewpoint, Observe
  int plan_index =
      -1;  ///< DriveToViewpoint: the plan followed; DriveHome: the plan the planned home drive comes from (-1 none)
  double budget_left = 0;            ///< RequestPlan
  std::vector<std::string> exclude;  ///< RequestPlan: objects finished (sorted)
  std::string reason;                ///< DriveHome, Finish: "plan empty" | "budget spent" | the caller's no-plan reason
  std::optional<double> planned_home_drive;  ///< DriveHome: s, when the plan says
  Source source = Source::PlanSearch;        ///< RequestPlan
  bool stale =
      false;  ///< RequestPlan (TeamWait): the plan just given predates this robot's last result; wait for a newer one
  /// Team mode, RequestPlan or DriveHome after a failed drive: first publish an UNREACHED
  /// result for this viewpoint (and its object).
  std::string unreached_object, unreached_viewpoint;
  bool leave_team = false;  ///< Team mode, DriveHome: tell the planner this robot is out (robot_lost, `reason`)
};

class MissionStateMachine {
 public:
  enum class State { Idle, Planning, Driving, Observing, GoingHome, Done };

  /// An object is left out of later plans once identified or rejected, after a failed drive to
  /// it, or after max_failures_per_object failed observations.
  explicit MissionStateMachine(int max_failures_per_object = 2);

  /// Team mode (call before start): `lead` calls plan_team for the team at its first request.
  void setTeam(bool lead);
  bool team() const { return team_; }
  /// Drives that failed in a row before a team robot gives up (the planner's lost rule).
  static constexpr int kUnreachedInARowLost = 2;

  /// The mission clock starts: first round, first plan request (or home when budget_left <= 0).
  MissionCommand start(double budget_left);
  /// A plan came back (an unsuccessful plan call counts as an empty plan). In team mode, a plan
  /// that starts at a viewpoint this robot has used (looked from or failed to reach) or at an
  /// object it identified or rejected predates its last result: RequestPlan (TeamWait, stale).
  MissionCommand onPlan(const MissionPlan& plan, double budget_left);
  /// No plan will come (planner unavailable, shut down): home, with this reason.
  MissionCommand onNoPlan(const std::string& reason);
  /// The plan just taken (onPlan) no longer fits the budget left (it arrived late): plan again
  /// from here (replanInstead), or give it up and go home (abandonPlan). Only before its drive.
  MissionCommand replanInstead(double budget_left);
  MissionCommand abandonPlan(const std::string& reason);
  /// At the viewpoint.
  MissionCommand onArrived();
  /// The drive to the viewpoint failed (navigation aborted or timed out): the object is left out.
  MissionCommand onDriveFailed(double budget_left);
  /// The identifier's answer for object_id.
  MissionCommand onObservation(const std::string& object_id, ObservationOutcome outcome, double budget_left);
  /// The drive home ended (reached or not). Candidates first seen after the last plan request
  /// start another round when the last plan was empty and budget is left; otherwise Finish.
  MissionCommand onHomeDriveDone(bool reached, double budget_left);
  /// The candidates known now (any state; their ids are what "new candidates" compares).
  void setCandidates(std::vector<std::string> ids);

  State state() const { return state_; }
  int round() const { return round_; }
  bool returnedHome() const { return returned_home_; }
  const std::string& endReason() const { return end_reason_; }
  const std::set<std::string>& finished() const { return finished_; }
  /// Known candidates not finished.
  int openCandidates() const;

 private:
  MissionCommand beginRound(double budget_left);
  MissionCommand requestPlan(double budget_left);
  MissionCommand goHome(const std::string& reason);
  bool newCandidates() const;
  bool stalePlan(const MissionPlan& plan) const;

  int max_failures_;
  State state_ = State::Idle;
  int round_ = 0;
  int plans_received_ = 0;  ///< over the whole mission: the index of the next plan
  bool first_plan_of_round_ = true;
  std::optional<double> planned_home_drive_;
  int home_plan_ = -1;
  MissionPlan::Viewpoint current_;
  int current_plan_ = -1;
  double current_plan_mission_time_ = 0;
  std::size_t current_plan_size_ = 0;
  std::string end_reason_;
  bool returned_home_ = false;
  std::vector<std::string> candidates_;
  std::set<std::string> finished_, known_at_last_plan_;
  std::map<std::string, int> failures_;
  bool team_ = false, lead_ = false;
  bool team_planned_ = false;  ///< a team plan has arrived (the lead's plan_team call is done)
  int unreached_in_a_row_ = 0;
  std::set<std::string> used_viewpoints_, decided_;  ///< team mode: for stalePlan
};

}  // namespace osp
