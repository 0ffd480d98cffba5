// The executor's mission decisions (MissionStateMachine): every transition, including events
// that arrive at the wrong moment.
#include <gtest/gtest.h>

#include "object_search_planner/session/mission_state_machine.h"

using namespace osp;
using Type = MissionCommand::Type;
using State = MissionStateMachine::State;

namespace {

MissionPlan plan(std::vector<std::string> ids, double mission_time = 100) {
  MissionPlan p;
  double t = 0;
  for (auto& id : ids) {
    p.viewpoints.push_back({id, t + 10, t + 15, ""});
    t += 15;
  }
  p.mission_time = mission_time;
  return p;
}

// Drives a fresh machine to Observing `id` (first plan: `ids`).
MissionStateMachine observing(const std::vector<std::string>& ids, int max_failures = 2) {
  MissionStateMachine m(max_failures);
  m.start(100);
  m.onPlan(plan(ids), 90);
  m.onArrived();
  return m;
}

}  // namespace

TEST(MissionStateMachine, StartRequestsAPlanWithTheBudgetLeft) {
  MissionStateMachine m;
  EXPECT_EQ(m.state(), State::Idle);
  const MissionCommand c = m.start(120);
  EXPECT_EQ(c.type, Type::RequestPlan);
  EXPECT_DOUBLE_EQ(c.budget_left, 120);
  EXPECT_TRUE(c.exclude.empty());
  EXPECT_EQ(m.state(), State::Planning);
  EXPECT_EQ(m.round(), 1);
  EXPECT_EQ(m.start(120).type, Type::None) << "a second start changes nothing";
}

TEST(MissionStateMachine, StartWithoutBudgetGoesHome) {
  MissionStateMachine m;
  const MissionCommand c = m.start(0);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "budget spent");
  EXPECT_FALSE(c.planned_home_drive.has_value());
  EXPECT_EQ(m.state(), State::GoingHome);
}

TEST(MissionStateMachine, FirstPlanEmptyGoesHomeWithItsMissionTime) {
  MissionStateMachine m;
  m.start(100);
  const MissionCommand c = m.onPlan(plan({}, 3.5), 99);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "plan empty");
  ASSERT_TRUE(c.planned_home_drive.has_value());
  EXPECT_DOUBLE_EQ(*c.planned_home_drive, 3.5);
  EXPECT_EQ(c.plan_index, 0);
  const MissionCommand f = m.onHomeDriveDone(true, 90);
  EXPECT_EQ(f.type, Type::Finish);
  EXPECT_EQ(f.reason, "plan empty");
  EXPECT_TRUE(m.returnedHome());
  EXPECT_EQ(m.state(), State::Done);
}

TEST(MissionStateMachine, PlanDrivesToItsFirstViewpoint) {
  MissionStateMachine m;
  m.start(100);
  const MissionCommand c = m.onPlan(plan({"cup_1", "box_1"}), 95);
  EXPECT_EQ(c.type, Type::DriveToViewpoint);
  EXPECT_EQ(c.object_id, "cup_1");
  EXPECT_EQ(c.plan_index, 0);
  EXPECT_EQ(m.state(), State::Driving);
  const MissionCommand o = m.onArrived();
  EXPECT_EQ(o.type, Type::Observe);
  EXPECT_EQ(o.object_id, "cup_1");
  EXPECT_EQ(m.state(), State::Observing);
}

TEST(MissionStateMachine, PlanArrivingWhenTheBudgetIsSpentGoesHome) {
  MissionStateMachine m;
  m.start(100);
  const MissionCommand c = m.onPlan(plan({"cup_1"}), 0);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "budget spent");
}

// A plan that arrived too late for the budget left (issue 25: the demo ran over): planned
// again from here, or given up for home; neither once the drive has begun.
TEST(MissionStateMachine, ALatePlanIsReplannedOrGivenUpBeforeItsDrive) {
  MissionStateMachine m;
  m.start(20);
  ASSERT_EQ(m.onPlan(plan({"cup_1"}, 19.5), 19).type, Type::DriveToViewpoint);
  const MissionCommand again = m.replanInstead(18.5);
  EXPECT_EQ(again.type, Type::RequestPlan);
  EXPECT_DOUBLE_EQ(again.budget_left, 18.5);
  EXPECT_EQ(m.state(), State::Planning);
  EXPECT_EQ(m.abandonPlan("late").type, Type::None) << "not while planning";
  ASSERT_EQ(m.onPlan(plan({"cup_1"}, 18.9), 18).type, Type::DriveToViewpoint);
  const MissionCommand home = m.abandonPlan("no plan fits the budget left");
  EXPECT_EQ(home.type, Type::DriveHome);
  EXPECT_EQ(home.reason, "no plan fits the budget left");
  EXPECT_EQ(m.replanInstead(10).type, Type::None) << "not while going home";
  MissionStateMachine driving;
  driving.start(20);
  driving.onPlan(plan({"cup_1"}, 10), 19);
  driving.onArrived();
  EXPECT_EQ(driving.replanInstead(15).type, Type::None) << "not after the drive";
}

TEST(MissionStateMachine, IdentifiedAndRejectedAreExcludedFromTheNextPlan) {
  for (const ObservationOutcome o : {ObservationOutcome::Identified, ObservationOutcome::Rejected}) {
    MissionStateMachine m = observing({"cup_1", "box_1"});
    const MissionCommand c = m.onObservation("cup_1", o, 80);
    EXPECT_EQ(c.type, Type::RequestPlan) << toString(o);
    EXPECT_DOUBLE_EQ(c.budget_left, 80);
    EXPECT_EQ(c.exclude, std::vector<std::string>{"cup_1"}) << toString(o);
    EXPECT_EQ(m.state(), State::Planning);
  }
}

TEST(MissionStateMachine, FailedObservationIsRetriedUntilTheLimit) {
  MissionStateMachine m = observing({"cup_1"}, 2);
  MissionCommand c = m.onObservation("cup_1", ObservationOutcome::Failed, 80);
  EXPECT_EQ(c.type, Type::RequestPlan);
  EXPECT_TRUE(c.exclude.empty()) << "one failure of two allowed: still open";
  m.onPlan(plan({"cup_1"}), 70);
  m.onArrived();
  c = m.onObservation("cup_1", ObservationOutcome::Failed, 60);
  EXPECT_EQ(c.exclude, std::vector<std::string>{"cup_1"}) << "second failure: finished";
}

TEST(MissionStateMachine, ObservationOfAnotherObjectChangesNothing) {
  MissionStateMachine m = observing({"cup_1", "box_1"});
  EXPECT_EQ(m.onObservation("box_1", ObservationOutcome::Identified, 80).type, Type::None);
  EXPECT_EQ(m.onObservation("vase_7", ObservationOutcome::Identified, 80).type, Type::None);
  EXPECT_EQ(m.state(), State::Observing);
  EXPECT_TRUE(m.finished().empty());
  EXPECT_EQ(m.onObservation("cup_1", ObservationOutcome::Identified, 80).type, Type::RequestPlan);
}

TEST(MissionStateMachine, ObservationWhileDrivingChangesNothing) {
  MissionStateMachine m;
  m.start(100);
  m.onPlan(plan({"cup_1"}), 90);
  EXPECT_EQ(m.onObservation("cup_1", ObservationOutcome::Identified, 80).type, Type::None);
  EXPECT_EQ(m.state(), State::Driving);
  EXPECT_TRUE(m.finished().empty());
}

TEST(MissionStateMachine, PlanArrivingMidLegChangesNothing) {
  MissionStateMachine m;
  m.start(100);
  m.onPlan(plan({"cup_1", "box_1"}), 90);
  EXPECT_EQ(m.onPlan(plan({"box_1"}), 85).type, Type::None);
  EXPECT_EQ(m.state(), State::Driving);
  EXPECT_EQ(m.onArrived().object_id, "cup_1") << "the leg goes on to the first plan's viewpoint";
  EXPECT_EQ(m.onPlan(plan({"box_1"}), 85).type, Type::None);
  EXPECT_EQ(m.state(), State::Observing);
  // The ignored plans are not counted: the next one is plan 1.
  m.onObservation("cup_1", ObservationOutcome::Identified, 80);
  EXPECT_EQ(m.onPlan(plan({"box_1"}), 80).plan_index, 1);
}

TEST(MissionStateMachine, BudgetSpentMidLegFinishesTheLegThenGoesHome) {
  MissionStateMachine m;
  m.start(100);
  m.onPlan(plan({"cup_1", "box_1"}), 90);
  // The budget runs out while driving: the leg still ends with its observation.
  EXPECT_EQ(m.onArrived().type, Type::Observe);
  const MissionCommand c = m.onObservation("cup_1", ObservationOutcome::Identified, -2);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "budget spent");
  EXPECT_FALSE(c.planned_home_drive.has_value()) << "the plan had a second viewpoint: home time unknown";
  EXPECT_EQ(m.onHomeDriveDone(true, -5).type, Type::Finish);
  EXPECT_EQ(m.endReason(), "budget spent");
}

TEST(MissionStateMachine, LastViewpointOfAPlanGivesThePlannedHomeDrive) {
  MissionStateMachine m;
  m.start(100);
  MissionPlan p = plan({"cup_1"}, 40);  // arrival 10, departure 15
  m.onPlan(p, 90);
  m.onArrived();
  const MissionCommand r = m.onObservation("cup_1", ObservationOutcome::Identified, 60);
  ASSERT_EQ(r.type, Type::RequestPlan);
  // An empty plan after it: home, planned 40 - 15 from plan 0 (not the empty plan's own time).
  const MissionCommand c = m.onPlan(plan({}, 7), 55);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "plan empty");
  ASSERT_TRUE(c.planned_home_drive.has_value());
  EXPECT_DOUBLE_EQ(*c.planned_home_drive, 25);
  EXPECT_EQ(c.plan_index, 0);
}

TEST(MissionStateMachine, EmptyPlanAfterALongerPlanHasNoPlannedHomeDrive) {
  MissionStateMachine m = observing({"cup_1", "box_1"});
  m.onObservation("cup_1", ObservationOutcome::Identified, 60);
  const MissionCommand c = m.onPlan(plan({}, 7), 55);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_FALSE(c.planned_home_drive.has_value());
  EXPECT_EQ(c.plan_index, -1);
}

TEST(MissionStateMachine, FailedDriveLeavesTheObjectOut) {
  MissionStateMachine m;
  m.start(100);
  m.onPlan(plan({"cup_1", "box_1"}), 90);
  const MissionCommand c = m.onDriveFailed(70);
  EXPECT_EQ(c.type, Type::RequestPlan);
  EXPECT_EQ(c.exclude, std::vector<std::string>{"cup_1"});
  EXPECT_EQ(m.onDriveFailed(70).type, Type::None) << "not driving any more";
}

TEST(MissionStateMachine, FailedDriveWithTheBudgetSpentGoesHome) {
  MissionStateMachine m;
  m.start(100);
  m.onPlan(plan({"cup_1"}), 90);
  const MissionCommand c = m.onDriveFailed(0);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "budget spent");
}

TEST(MissionStateMachine, NoPlanGoesHomeWithTheCallersReason) {
  MissionStateMachine m;
  EXPECT_EQ(m.onNoPlan("planner unavailable").type, Type::None) << "not planning yet";
  m.start(100);
  const MissionCommand c = m.onNoPlan("planner unavailable");
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "planner unavailable");
  EXPECT_EQ(m.onHomeDriveDone(true, 50).type, Type::Finish) << "only an empty plan starts another round";
}

TEST(MissionStateMachine, NewCandidatesAfterAnEmptyPlanStartAnotherRound) {
  MissionStateMachine m;
  m.setCandidates({"cup_1"});
  m.start(100);
  m.onPlan(plan({"cup_1"}), 90);
  m.onArrived();
  m.onObservation("cup_1", ObservationOutcome::Identified, 80);
  m.onPlan(plan({}), 75);
  m.setCandidates({"cup_1", "tin_1"});  // seen on the way home
  const MissionCommand c = m.onHomeDriveDone(true, 60);
  EXPECT_EQ(c.type, Type::RequestPlan);
  EXPECT_EQ(c.exclude, std::vector<std::string>{"cup_1"});
  EXPECT_EQ(m.round(), 2);
  EXPECT_TRUE(m.endReason().empty());
  // Round 2: tin_1 is now known at the plan request; an empty plan ends the mission.
  const MissionCommand h = m.onPlan(plan({}, 4), 58);
  EXPECT_EQ(h.type, Type::DriveHome);
  ASSERT_TRUE(h.planned_home_drive.has_value()) << "the round's first plan was empty";
  EXPECT_EQ(h.plan_index, 2);
  EXPECT_EQ(m.onHomeDriveDone(true, 50).type, Type::Finish);
}

TEST(MissionStateMachine, NoNewRoundForFinishedOrKnownCandidatesOrWithoutBudget) {
  {  // the new candidate is already finished
    MissionStateMachine m;
    m.start(100);
    m.onPlan(plan({"cup_1"}), 90);
    m.onDriveFailed(80);
    m.onPlan(plan({}), 75);
    m.setCandidates({"cup_1"});
    EXPECT_EQ(m.onHomeDriveDone(true, 60).type, Type::Finish);
  }
  {  // known at the last plan request
    MissionStateMachine m;
    m.setCandidates({"cup_1"});
    m.start(100);
    m.onPlan(plan({}), 90);
    EXPECT_EQ(m.onHomeDriveDone(true, 60).type, Type::Finish);
  }
  {  // new, but no budget left
    MissionStateMachine m;
    m.start(100);
    m.onPlan(plan({}), 90);
    m.setCandidates({"tin_1"});
    EXPECT_EQ(m.onHomeDriveDone(true, 0).type, Type::Finish);
  }
  {  // new, but the round ended on the budget, not an empty plan
    MissionStateMachine m = observing({"cup_1"});
    m.onObservation("cup_1", ObservationOutcome::Identified, 0);
    m.setCandidates({"tin_1"});
    EXPECT_EQ(m.onHomeDriveDone(true, 10).type, Type::Finish);
  }
}

TEST(MissionStateMachine, FailureOnTheWayHome) {
  MissionStateMachine m;
  m.start(100);
  m.onPlan(plan({}), 90);
  const MissionCommand f = m.onHomeDriveDone(false, 80);
  EXPECT_EQ(f.type, Type::Finish);
  EXPECT_FALSE(m.returnedHome());
  EXPECT_EQ(m.onHomeDriveDone(true, 80).type, Type::None) << "done: nothing more";
  EXPECT_FALSE(m.returnedHome());
  // With new candidates a failed drive home still starts another round (the robot is somewhere).
  MissionStateMachine n;
  n.start(100);
  n.onPlan(plan({}), 90);
  n.setCandidates({"tin_1"});
  EXPECT_EQ(n.onHomeDriveDone(false, 80).type, Type::RequestPlan);
  EXPECT_FALSE(n.returnedHome());
}

TEST(MissionStateMachine, EventsOutOfOrderChangeNothing) {
  MissionStateMachine m;
  EXPECT_EQ(m.onPlan(plan({"cup_1"}), 90).type, Type::None);
  EXPECT_EQ(m.onArrived().type, Type::None);
  EXPECT_EQ(m.onHomeDriveDone(true, 90).type, Type::None);
  EXPECT_EQ(m.state(), State::Idle);
  m.start(100);
  EXPECT_EQ(m.onArrived().type, Type::None);
  EXPECT_EQ(m.onHomeDriveDone(true, 90).type, Type::None);
  EXPECT_EQ(m.state(), State::Planning);
}

TEST(MissionStateMachine, OpenCandidatesCountsTheUnfinished) {
  MissionStateMachine m;
  m.setCandidates({"cup_1", "box_1", "tin_1"});
  m.start(100);
  m.onPlan(plan({"cup_1"}), 90);
  m.onArrived();
  m.onObservation("cup_1", ObservationOutcome::Rejected, 80);
  EXPECT_EQ(m.openCandidates(), 2);
  EXPECT_STREQ(toString(ObservationOutcome::Failed), "failed");
}

// ---- team mode (issue 24): plans from the team planner, UNREACHED, lost, leaving the team

namespace {

MissionPlan teamPlan(std::vector<std::pair<std::string, std::string>> views, double mission_time = 100) {
  MissionPlan p;
  double t = 0;
  for (auto& [object, view] : views) {
    p.viewpoints.push_back({object, t + 10, t + 15, view});
    t += 15;
  }
  p.mission_time = mission_time;
  return p;
}

}  // namespace

TEST(MissionStateMachineTeam, OneRobotModeAsksPlanSearchAndLeavesNoTeam) {
  MissionStateMachine m;
  EXPECT_FALSE(m.team());
  const MissionCommand c = m.start(100);
  EXPECT_EQ(c.source, MissionCommand::Source::PlanSearch);
  m.onPlan(plan({"a"}), 90);
  const MissionCommand failed = m.onDriveFailed(80);
  EXPECT_EQ(failed.type, Type::RequestPlan);
  EXPECT_TRUE(failed.unreached_viewpoint.empty() && failed.unreached_object.empty())
      << "no UNREACHED in one-robot mode";
  const MissionCommand home = m.onPlan(plan({}), 70);
  EXPECT_EQ(home.type, Type::DriveHome);
  EXPECT_FALSE(home.leave_team);
}

TEST(MissionStateMachineTeam, LeadCallsPlanTeamOnceThenWaitsForReplans) {
  MissionStateMachine m;
  m.setTeam(/*lead=*/true);
  EXPECT_TRUE(m.team());
  const MissionCommand first = m.start(100);
  EXPECT_EQ(first.type, Type::RequestPlan);
  EXPECT_EQ(first.source, MissionCommand::Source::TeamCall);
  const MissionCommand drive = m.onPlan(teamPlan({{"a", "a#0"}, {"b", "b#2"}}), 95);
  EXPECT_EQ(drive.type, Type::DriveToViewpoint);
  EXPECT_EQ(drive.object_id, "a");
  m.onArrived();
  const MissionCommand next = m.onObservation("a", ObservationOutcome::Identified, 80);
  EXPECT_EQ(next.type, Type::RequestPlan);
  EXPECT_EQ(next.source, MissionCommand::Source::TeamWait) << "plan_team only once: the planner replans the team";
  EXPECT_FALSE(next.stale);
}

TEST(MissionStateMachineTeam, NonLeadWaitsForItsFirstPlan) {
  MissionStateMachine m;
  m.setTeam(/*lead=*/false);
  EXPECT_EQ(m.start(100).source, MissionCommand::Source::TeamWait);
}

TEST(MissionStateMachineTeam, SetTeamAfterStartChangesNothing) {
  MissionStateMachine m;
  m.start(100);
  m.setTeam(true);
  EXPECT_FALSE(m.team());
}

TEST(MissionStateMachineTeam, APlanStartingWhereThisRobotAlreadyLookedIsStale) {
  MissionStateMachine m;
  m.setTeam(false);
  m.start(100);
  m.onPlan(teamPlan({{"a", "a#0"}, {"b", "b#0"}}), 95);
  m.onArrived();
  m.onObservation("a", ObservationOutcome::Failed, 80);
  // A replan made for another robot's result before this robot's: it still starts at a#0.
  const MissionCommand stale = m.onPlan(teamPlan({{"a", "a#0"}, {"b", "b#0"}}), 79);
  EXPECT_EQ(stale.type, Type::RequestPlan);
  EXPECT_TRUE(stale.stale);
  EXPECT_EQ(stale.source, MissionCommand::Source::TeamWait);
  EXPECT_EQ(m.state(), State::Planning);
  // The failed look used up a#0 only: another viewpoint of a is a fresh plan.
  const MissionCommand again = m.onPlan(teamPlan({{"a", "a#3"}}), 78);
  EXPECT_EQ(again.type, Type::DriveToViewpoint);
  EXPECT_EQ(again.object_id, "a");
}

TEST(MissionStateMachineTeam, APlanStartingAtADecidedObjectIsStaleWhateverItsViewpoint) {
  MissionStateMachine m;
  m.setTeam(false);
  m.start(100);
  m.onPlan(teamPlan({{"a", "a#0"}}), 95);
  m.onArrived();
  m.onObservation("a", ObservationOutcome::Rejected, 80);
  EXPECT_TRUE(m.onPlan(teamPlan({{"a", "a#1"}}), 79).stale);
  const MissionCommand ok = m.onPlan(teamPlan({{"b", "b#1"}}), 78);
  EXPECT_EQ(ok.type, Type::DriveToViewpoint);
  EXPECT_EQ(ok.object_id, "b");
  EXPECT_FALSE(ok.stale);
}

TEST(MissionStateMachineTeam, AStalePlanWithTheBudgetSpentGoesHome) {
  MissionStateMachine m;
  m.setTeam(false);
  m.start(100);
  m.onPlan(teamPlan({{"a", "a#0"}}), 95);
  m.onArrived();
  m.onObservation("a", ObservationOutcome::Identified, 1);
  const MissionCommand c = m.onPlan(teamPlan({{"a", "a#0"}}), -1);
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_FALSE(c.stale);
  EXPECT_TRUE(c.leave_team);
}

TEST(MissionStateMachineTeam, FailedDriveReportsUnreachedAndTwoInARowEndTheMission) {
  MissionStateMachine m;
  m.setTeam(false);
  m.start(100);
  m.onPlan(teamPlan({{"a", "a#1"}, {"b", "b#0"}}), 95);
  const MissionCommand first = m.onDriveFailed(90);
  EXPECT_EQ(first.type, Type::RequestPlan);
  EXPECT_EQ(first.source, MissionCommand::Source::TeamWait);
  EXPECT_EQ(first.unreached_object, "a");
  EXPECT_EQ(first.unreached_viewpoint, "a#1");
  EXPECT_TRUE(m.onPlan(teamPlan({{"a", "a#1"}}), 89).stale) << "the unreached viewpoint is used up";
  m.onPlan(teamPlan({{"b", "b#0"}}), 88);
  const MissionCommand second = m.onDriveFailed(80);
  EXPECT_EQ(second.type, Type::DriveHome) << "the planner counts the robot lost: no plan will come";
  EXPECT_EQ(second.unreached_object, "b");
  EXPECT_EQ(second.unreached_viewpoint, "b#0");
  EXPECT_TRUE(second.leave_team);
  EXPECT_EQ(second.reason.rfind("lost", 0), 0u) << second.reason;
}

TEST(MissionStateMachineTeam, ALookBetweenFailedDrivesResetsTheLostCount) {
  MissionStateMachine m;
  m.setTeam(false);
  m.start(100);
  m.onPlan(teamPlan({{"a", "a#0"}}), 95);
  m.onDriveFailed(90);
  m.onPlan(teamPlan({{"b", "b#0"}}), 88);
  m.onArrived();
  m.onObservation("b", ObservationOutcome::Identified, 80);
  m.onPlan(teamPlan({{"c", "c#0"}}), 78);
  EXPECT_EQ(m.onDriveFailed(70).type, Type::RequestPlan) << "not two in a row";
}

TEST(MissionStateMachineTeam, GoingHomeLeavesTheTeamAndNoSecondRound) {
  MissionStateMachine m;
  m.setTeam(true);
  m.setCandidates({"a"});
  m.start(100);
  // An empty plan with budget left: wait for the team's next replan (a newer plan).
  const MissionCommand wait = m.onPlan(teamPlan({}, 4), 95);
  EXPECT_EQ(wait.type, Type::RequestPlan);
  EXPECT_TRUE(wait.stale) << "a plan newer than the empty one";
  EXPECT_EQ(wait.source, MissionCommand::Source::TeamWait);
  // Empty again with no more budget than the drive home: home, out of the team.
  const MissionCommand home = m.onPlan(teamPlan({}, 4), 4);
  EXPECT_EQ(home.type, Type::DriveHome);
  EXPECT_TRUE(home.leave_team);
  EXPECT_TRUE(home.planned_home_drive.has_value());
  m.setCandidates({"a", "new"});  // seen on the way home: a second round alone, not in a team
  const MissionCommand done = m.onHomeDriveDone(true, 80);
  EXPECT_EQ(done.type, Type::Finish);
  EXPECT_EQ(done.reason, "plan empty");
}

TEST(MissionStateMachineTeam, NoPlanGoesHomeAndLeavesTheTeam) {
  MissionStateMachine m;
  m.setTeam(false);
  m.start(100);
  const MissionCommand c = m.onNoPlan("no team plan");
  EXPECT_EQ(c.type, Type::DriveHome);
  EXPECT_EQ(c.reason, "no team plan");
  EXPECT_TRUE(c.leave_team);
  EXPECT_TRUE(c.unreached_object.empty());
}
