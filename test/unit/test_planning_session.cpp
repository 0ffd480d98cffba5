// PlanningSession (doc/DESIGN.md section 9) without ROS: team plans on the office map, results
// from one robot replanning the others, goals kept, lost robots giving their objects back, failed
// views matched by id, budgets per robot.
#include "object_search_planner/session/planning_session.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "object_search_planner/mapping/occupancy_grid.h"
#include "office_fixture.h"
#include "test_support.h"

namespace osp {
namespace {

struct Team {
  Office office;
  ProblemBuilder builder{office.grid, office.world, office.options};
  PlanningSession session;
  explicit Team(SessionOptions o = {}) : session(o) { session.setCandidates(office.candidates.candidates); }
  Pose2D start() const { return office.candidates.start; }
  /// The k-th viewpoint pose of a one-robot build, farthest from the start first: another
  /// traversable start, far enough that both robots get objects.
  Pose2D far(std::size_t k) const {
    ProblemBuildReport report;
    const SearchProblem p = builder.build(start(), office.candidates.candidates, std::nullopt, report);
    std::vector<Pose2D> poses;
    for (const SearchObject& o : p.objects) poses.push_back(o.viewpoints.front().pose);
    std::sort(poses.begin(), poses.end(), [&](const Pose2D& a, const Pose2D& b) {
      return std::hypot(a.x - start().x, a.y - start().y) > std::hypot(b.x - start().x, b.y - start().y);
    });
    return poses.at(k % poses.size());
  }
  TeamAnswer plan(double now) {
    TeamSolveOptions o;
    o.max_iterations = 30;  // the heuristic stops by iterations and stagnation, not by the clock
    o.base.stop_on_stagnation = true;
    return session.planTeam(builder, "heuristic", o, Deadline(600.0), now);
  }
};

TeamRobotRequest robotRequest(const std::string& id, double budget, const Pose2D& start) {
  TeamRobotRequest r;
  r.id = id;
  r.budget = budget;
  r.start = start;
  return r;
}

const RobotPlanOut& planOf(const TeamAnswer& a, const std::string& id) {
  for (const RobotPlanOut& p : a.plans)
    if (p.robot_id == id) return p;
  throw std::runtime_error("no plan for " + id);
}

// No object in two plans or twice in one; no finished object planned; times within each budget.
void expectSound(const TeamAnswer& a, const PlanningSession& s) {
  std::set<std::string> seen;
  for (const RobotPlanOut& p : a.plans) {
    for (const PlannedView& v : p.views) {
      EXPECT_TRUE(seen.insert(v.object_id).second) << v.object_id << " planned twice (" << p.robot_id << ")";
      EXPECT_FALSE(s.finished().count(v.object_id)) << v.object_id << " is finished";
      EXPECT_FALSE(v.view_id.empty()) << "a map viewpoint has a view id";
      EXPECT_LE(v.arrival, v.departure);
    }
    if (!p.views.empty()) {
      EXPECT_TRUE(fitsBudget(p.mission_time, p.budget_left)) << p.robot_id;
    }
  }
}

TEST(PlanningSession, TwoRobotsShareTheObjectsEachWithinItsOwnBudget) {
  Team t;
  Pose2D other = t.start();
  other.x += 0.3;
  t.session.startTeam({robotRequest("a", 40, t.start()), robotRequest("b", 400, other)}, {}, 0.0);
  const TeamAnswer a = t.plan(0.0);
  ASSERT_TRUE(a.success) << a.message;
  ASSERT_EQ(a.plans.size(), 2u);
  expectSound(a, t.session);
  EXPECT_TRUE(fitsBudget(planOf(a, "a").mission_time, 40.0));
  EXPECT_LE(planOf(a, "a").views.size(), planOf(a, "b").views.size()) << "the robot with 10x the budget";
  // A generous budget plans every candidate that has a viewpoint.
  EXPECT_EQ(a.objects, t.office.candidates.candidates.size() - a.report.skipped.size());
}

TEST(PlanningSession, AResultFromOneRobotReplansTheOtherWhichKeepsItsGoal) {
  Team t;
  t.session.startTeam({robotRequest("a", 300, t.start()), robotRequest("b", 300, t.far(0))}, {}, 0.0);
  const TeamAnswer first = t.plan(0.0);
  ASSERT_TRUE(first.success) << first.message;
  const RobotPlanOut& a0 = planOf(first, "a");
  const RobotPlanOut& b0 = planOf(first, "b");
  ASSERT_FALSE(a0.views.empty());
  ASSERT_FALSE(b0.views.empty());
  const PlannedView a_goal = a0.views.front(), b_goal = b0.views.front();
  // a looks from its first viewpoint and identifies its object at the time its plan said.
  ObservationEvent e;
  e.robot_id = "a";
  e.object_id = a_goal.object_id;
  e.view_id = a_goal.view_id;
  e.kind = ResultKind::Identified;
  e.time = a_goal.departure;
  e.where = a_goal.pose;
  EXPECT_EQ(t.session.onResult(e), "");
  const double now = a_goal.departure;
  const TeamAnswer again = t.plan(now);
  ASSERT_TRUE(again.success) << again.message;
  expectSound(again, t.session);
  const RobotPlanOut& b1 = planOf(again, "b");
  ASSERT_FALSE(b1.views.empty());
  if (b_goal.departure > now) {
    EXPECT_TRUE(b1.kept_goal);
    EXPECT_EQ(b1.views.front().view_id, b_goal.view_id) << "b keeps the goal it is driving to";
    EXPECT_NEAR(b1.views.front().departure, b_goal.departure - now, 1e-9);
  }
  EXPECT_NEAR(b1.budget_left, 300 - now, 1e-9);
  EXPECT_NEAR(planOf(again, "a").budget_left, 300 - now, 1e-9);
  for (const RobotPlanOut& p : again.plans)
    for (const PlannedView& v : p.views) EXPECT_NE(v.object_id, a_goal.object_id);
  EXPECT_EQ(again.replans, 1u);
  EXPECT_EQ(t.session.robot("a")->identified, std::vector<std::string>{a_goal.object_id});
}

TEST(PlanningSession, ARobotLostMidLegGivesItsObjectsBack) {
  Team t;
  const Pose2D b = t.far(0), c = t.far(1);
  t.session.startTeam({robotRequest("a", 400, t.start()), robotRequest("b", 400, b), robotRequest("c", 400, c)}, {},
                      0.0);
  const TeamAnswer first = t.plan(0.0);
  ASSERT_TRUE(first.success) << first.message;
  // Take the robot with the most objects, so that something is given back.
  std::string lost_id = first.plans[0].robot_id;
  for (const RobotPlanOut& p : first.plans)
    if (p.views.size() > planOf(first, lost_id).views.size()) lost_id = p.robot_id;
  std::set<std::string> had;
  for (const PlannedView& v : planOf(first, lost_id).views) had.insert(v.object_id);
  ASSERT_FALSE(had.empty());
  const std::vector<std::string> given = t.session.loseRobot(lost_id, "robot_lost called");
  EXPECT_EQ(std::set<std::string>(given.begin(), given.end()), had);
  EXPECT_TRUE(t.session.loseRobot(lost_id, "again").empty()) << "idempotent";
  const TeamAnswer again = t.plan(5.0);
  ASSERT_TRUE(again.success) << again.message;
  expectSound(again, t.session);
  EXPECT_TRUE(planOf(again, lost_id).views.empty());
  EXPECT_EQ(again.lost_robots, std::vector<std::string>{lost_id});
  EXPECT_NE(again.message.find(lost_id), std::string::npos) << again.message;
  EXPECT_NE(again.message.find("given back"), std::string::npos) << again.message;
  std::set<std::string> planned;
  for (const RobotPlanOut& p : again.plans)
    for (const PlannedView& v : p.views) planned.insert(v.object_id);
  for (const std::string& id : had)
    EXPECT_TRUE(planned.count(id)) << id << " went to another robot (budgets are ample)";
  // The news is said once.
  EXPECT_EQ(t.plan(6.0).message.find("given back"), std::string::npos);
}

TEST(PlanningSession, UnreachedTwiceInARowOrSilenceLosesARobot) {
  SessionOptions o;
  o.robot_timeout = 10.0;
  Team t(o);
  const Pose2D b = t.far(0);
  t.session.startTeam({robotRequest("a", 400, t.start()), robotRequest("b", 400, b)}, {}, 0.0);
  const TeamAnswer first = t.plan(0.0);
  ASSERT_TRUE(first.success) << first.message;
  auto unreached = [&](double time) {
    const RobotSession* a = t.session.robot("a");
    ASSERT_NE(a->goal(), nullptr);
    ObservationEvent e;
    e.robot_id = "a";
    e.object_id = a->goal()->object_id;
    e.kind = ResultKind::Unreached;
    e.time = time;
    EXPECT_EQ(t.session.onResult(e), "");
  };
  t.session.updatePose("b", b, 1.0);
  unreached(1.0);
  EXPECT_EQ(t.session.robot("a")->status, RobotStatus::Active) << "once is not lost";
  t.plan(1.0);
  if (t.session.robot("a")->goal()) {
    unreached(2.0);
    EXPECT_EQ(t.session.robot("a")->status, RobotStatus::Lost);
    EXPECT_NE(t.session.robot("a")->lost_reason.find("unreached"), std::string::npos);
  }
  // b sends no pose after t = 1: lost once robot_timeout has passed.
  t.session.updatePose("a", t.start(), 11.5);
  EXPECT_TRUE(t.session.loseSilentRobots(10.5).empty());
  EXPECT_EQ(t.session.loseSilentRobots(11.5), std::vector<std::string>{"b"});
  EXPECT_NE(t.session.robot("b")->lost_reason.find("no pose"), std::string::npos);
}

TEST(PlanningSession, AFailedLookIsMatchedByViewIdOrByPose) {
  Team t;
  t.session.startTeam({robotRequest("a", 400, t.start())}, {}, 0.0);
  const TeamAnswer first = t.plan(0.0);
  ASSERT_TRUE(first.success) << first.message;
  const PlannedView goal = planOf(first, "a").views.front();
  ObservationEvent e;
  e.robot_id = "a";
  e.object_id = goal.object_id;
  e.view_id = goal.view_id;
  e.kind = ResultKind::Failed;
  e.time = goal.departure;
  EXPECT_EQ(t.session.onResult(e), "");
  const TeamAnswer again = t.plan(goal.departure);
  for (const PlannedView& v : planOf(again, "a").views) EXPECT_NE(v.view_id, goal.view_id);
  // The object itself stays open (another of its views may work).
  EXPECT_FALSE(t.session.finished().count(goal.object_id));
  Viewpoint same;
  same.pose = goal.pose;
  same.sample = std::stoi(goal.view_id.substr(goal.view_id.find('#') + 1));
  EXPECT_TRUE(t.session.viewFailed(goal.object_id, same));
  same.sample += 1;
  same.pose.x += 1.0;
  EXPECT_FALSE(t.session.viewFailed(goal.object_id, same)) << "another sample, another view";
  // A one-robot result without an id is matched by the pose it was made from.
  PlanningSession one;
  one.setCandidates(t.office.candidates.candidates);
  ObservationEvent f;
  f.object_id = goal.object_id;
  f.kind = ResultKind::Failed;
  f.where = Pose2D{2.0, 3.0, 0.0};
  EXPECT_EQ(one.onResult(f), "");
  Viewpoint near, far;
  near.pose = {2.02, 3.0, 1.0};
  far.pose = {2.2, 3.0, 0.0};
  EXPECT_TRUE(one.viewFailed(goal.object_id, near));
  EXPECT_FALSE(one.viewFailed(goal.object_id, far));
  EXPECT_FALSE(one.viewFailed("another", near));
  f.object_id = "no_such_candidate";
  EXPECT_NE(one.onResult(f).find("unknown candidate"), std::string::npos);
}

// Random results from three robots, each at its plan's times: every answer stays sound, a robot
// keeps the goal it is heading to, and a failed view is never planned again.
TEST(PlanningSession, RandomMissionsOfThreeRobotsNeverAssignAnObjectTwice) {
  for (unsigned seed = 1; seed <= static_cast<unsigned>(test::trialsFor(6, 2)); ++seed) {
    Team t;
    std::mt19937 rng(seed);
    std::vector<TeamRobotRequest> robots;
    const double budgets[] = {60, 150, 300};
    for (int k = 0; k < 3; ++k) {
      const Pose2D p = k == 0 ? t.start() : t.far(static_cast<std::size_t>(k - 1));
      robots.push_back(robotRequest("r" + std::to_string(k), budgets[(seed + k) % 3], p));
    }
    t.session.startTeam(robots, {}, 0.0);
    double now = 0.0;
    TeamAnswer a = t.plan(now);
    ASSERT_TRUE(a.success) << a.message;
    std::set<std::string> failed;
    for (int step = 0; step < 12; ++step) {
      expectSound(a, t.session);
      for (const RobotPlanOut& p : a.plans)
        for (const PlannedView& v : p.views) EXPECT_FALSE(failed.count(v.view_id)) << v.view_id << " failed before";
      // The robot whose goal ends first reports it.
      const RobotSession* next = nullptr;
      for (const RobotSession& r : t.session.robots())
        if (r.status == RobotStatus::Active && r.goal() &&
            (!next || r.plan_origin + r.goal()->departure < next->plan_origin + next->goal()->departure))
          next = &r;
      if (!next) break;
      const PlannedView goal = *next->goal();
      const std::string who = next->id;
      now = std::max(now, next->plan_origin + goal.departure);
      std::map<std::string, std::string> goals_before;  // the others' goals, to be kept
      for (const RobotSession& r : t.session.robots())
        if (r.id != who && r.goal() && r.plan_origin + r.goal()->departure > now)
          goals_before[r.id] = r.goal()->view_id;
      ObservationEvent e;
      e.robot_id = who;
      e.object_id = goal.object_id;
      e.view_id = goal.view_id;
      e.time = now;
      const int roll = static_cast<int>(rng() % 10);
      e.kind = roll < 5 ? ResultKind::Identified : roll < 7 ? ResultKind::Rejected : ResultKind::Failed;
      if (e.kind == ResultKind::Failed) failed.insert(goal.view_id);
      ASSERT_EQ(t.session.onResult(e), "");
      if (rng() % 8 == 0 && t.session.robots().size() > 1) t.session.loseRobot(who, "random loss");
      a = t.plan(now);
      ASSERT_TRUE(a.success) << a.message;
      for (const auto& [id, view] : goals_before) {
        const RobotPlanOut& p = planOf(a, id);
        if (t.session.robot(id)->status != RobotStatus::Active) continue;
        ASSERT_FALSE(p.views.empty()) << id;
        EXPECT_EQ(p.views.front().view_id, view) << id << " keeps its goal (seed " << seed << ")";
      }
    }
  }
}

TEST(PlanningSession, WithNothingLeftAnEmptyPlanStillSaysTheDriveHome) {
  Team t;
  const Pose2D away = t.far(0);
  TeamRobotRequest r = robotRequest("a", 400, away);
  r.home = Point2{t.start().x, t.start().y};
  std::set<std::string> all;
  for (const Candidate& c : t.office.candidates.candidates) all.insert(c.id);
  t.session.startTeam({r}, all, 0.0);  // every candidate excluded
  const TeamAnswer a = t.plan(0.0);
  ASSERT_TRUE(a.success) << a.message;
  ASSERT_EQ(a.plans.size(), 1u);
  EXPECT_TRUE(a.plans[0].views.empty());
  const double straight = std::hypot(away.x - t.start().x, away.y - t.start().y) / t.office.options.speed;
  EXPECT_GE(a.plans[0].mission_time, straight) << "the drive home from where it is";
  // The same when the only open candidate has no viewpoint (outside the map: skipped).
  Candidate outside;
  outside.id = "outside";
  outside.x = outside.y = 1e3;
  std::vector<Candidate> with_outside = t.office.candidates.candidates;
  with_outside.push_back(outside);
  t.session.setCandidates(with_outside);
  const TeamAnswer b = t.plan(1.0);
  ASSERT_TRUE(b.success) << b.message;
  EXPECT_NE(b.message.find("outside"), std::string::npos) << b.message;
  EXPECT_GE(b.plans[0].mission_time, straight) << "the drive home from where it is";
  // And when an object is open but out of its budget's reach: an empty tour, still the drive home.
  PlanningSession tight;
  tight.setCandidates(t.office.candidates.candidates);
  TeamRobotRequest poor = robotRequest("a", 1.5 * straight, away);
  poor.home = Point2{t.start().x, t.start().y};
  tight.startTeam({poor}, {}, 0.0);
  TeamSolveOptions o;
  o.max_iterations = 30;
  o.base.stop_on_stagnation = true;
  const TeamAnswer c = tight.planTeam(t.builder, "heuristic", o, Deadline(600.0), 0.0);
  ASSERT_TRUE(c.success) << c.message;
  if (c.plans[0].views.empty()) {
    EXPECT_GE(c.plans[0].mission_time, straight) << "an empty tour drives home";
  }
}

TEST(PlanningSession, ARobotWhosePoseTheMapRefusesIsLeftOutNotTheTeam) {
  Team t;
  // b's pose is in a wall (a localisation jump, a map update): a is planned, b is named.
  const OccupancyGrid& g = t.builder.grid();
  Pose2D wall;
  bool found = false;
  for (int y = 0; y < g.height && !found; ++y)
    for (int x = 0; x < g.width && !found; ++x)
      if (g.at(x, y) >= kOccupiedValue) {
        g.cellCenter(x, y, wall.x, wall.y);
        found = true;
      }
  ASSERT_TRUE(found);
  // In the call, a start in a wall is bad input, named.
  t.session.startTeam({robotRequest("a", 300, t.start()), robotRequest("b", 300, wall)}, {}, 0.0);
  const TeamAnswer call = t.plan(0.0);
  EXPECT_FALSE(call.success);
  EXPECT_NE(call.message.find("robots[1]"), std::string::npos) << call.message;
  // In a replan, b (a budget too small for any look: no goal kept) is left out, a goes on.
  t.session.startTeam({robotRequest("a", 300, t.start()), robotRequest("b", 0.5, t.far(0))}, {}, 0.0);
  ASSERT_TRUE(t.plan(0.0).success);
  ASSERT_EQ(t.session.robot("b")->goal(), nullptr);
  t.session.updatePose("b", wall, 0.1);
  const TeamAnswer a = t.plan(0.1);
  ASSERT_TRUE(a.success) << a.message;
  EXPECT_NE(a.message.find("b not planned this time"), std::string::npos) << a.message;
  EXPECT_TRUE(planOf(a, "b").views.empty());
  EXPECT_FALSE(planOf(a, "a").views.empty());
  expectSound(a, t.session);
  // A result whose view is another object's is refused, not recorded.
  ObservationEvent e;
  e.robot_id = "a";
  e.object_id = t.office.candidates.candidates.front().id;
  e.view_id = "someone_else#3";
  EXPECT_NE(t.session.onResult(e).find("not a view of"), std::string::npos);
}

TEST(PlanningSession, BadTeamCallsAreNamed) {
  PlanningSession s;
  EXPECT_TRUE(test::throwsInputError([&] { s.startTeam({}, {}, 0); }, {"robots"}));
  EXPECT_TRUE(test::throwsInputError([&] { s.startTeam({robotRequest("", 10, {})}, {}, 0); }, {"robots[0].id"}));
  EXPECT_TRUE(test::throwsInputError(
      [&] {
        s.startTeam({robotRequest("a", 10, {}), robotRequest("a", 10, {})}, {}, 0);
      },
      {"robots[1].id", "twice"}));
  EXPECT_TRUE(
      test::throwsInputError([&] { s.startTeam({robotRequest("a", -1, {})}, {}, 0); }, {"robots[0].time_budget"}));
  EXPECT_TRUE(test::throwsInputError(
      [&] { s.startTeam({robotRequest("a", std::numeric_limits<double>::quiet_NaN(), {})}, {}, 0); },
      {"robots[0].time_budget"}));
  EXPECT_TRUE(test::throwsInputError(
      [&] {
        s.startTeam({robotRequest("a", 10, {std::numeric_limits<double>::infinity(), 0, 0})}, {}, 0);
      },
      {"robots[0]", "start"}));
  EXPECT_FALSE(s.teamActive());
  // No team: a team plan says so instead of planning.
  Office o;
  ProblemBuilder builder(o.grid, o.world, o.options);
  const TeamAnswer a = s.planTeam(builder, "heuristic", {}, Deadline(10.0), 0.0);
  EXPECT_FALSE(a.success);
  EXPECT_NE(a.message.find("no robot"), std::string::npos) << a.message;
}

}  // namespace
}  // namespace osp
