// The team mission report (issue 24): each robot's log back from its published JSON, the team's
// figures (distinct identified, makespan), the text, mission.json and the picture; and the
// one-robot report unchanged by the team fields.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/sim/mission_report.h"

using namespace osp;

namespace {

const std::string kPackage = std::string(OSP_CONFIG_DIR) + "/..";
const std::string kOffice = std::string(OSP_CONFIG_DIR) + "/worlds/office.yaml";

MissionLog::Leg leg(const std::string& object, double planned_drive, double planned_observe, double drive,
                    double observe, bool reached = true) {
  MissionLog::Leg l;
  l.object_id = object, l.planned_drive = planned_drive, l.planned_observe = planned_observe;
  l.drive = drive, l.observe = observe, l.reached = reached;
  return l;
}

// Two robots: r0 starts at t = 100 s and works 30 s; r1 starts 2 s later and works 40 s (ends last).
// Both saw the cup; r0 failed on it, r1 identified it later; r0 rejected the decoy.
TeamMission twoRobots(const SimWorld& w) {
  const SimObject& cup = *w.find("cup_desk");
  const SimObject& decoy = *w.find("decoy_red_1");
  MissionLog a;
  a.world = w.name, a.robot_id = "r0", a.start_time = 100, a.start = w.start, a.budget = 60, a.time_used = 30;
  a.distance = 4, a.returned_home = true, a.end_reason = "plan empty";
  a.candidates = {{"red_cup_0", "red_cup", {cup.position.x, cup.position.y, 0.2}},
                  {"red_cup_1", "red_cup", {decoy.position.x, decoy.position.y, 0.2}}};
  a.observations = {{"red_cup_0", "failed", 10, {1, 1, 0}}, {"red_cup_1", "rejected", 20, {1, 2, 0}}};
  a.trajectory = {w.start, {1, 1, 0}, {1, 2, 0}, w.start};
  a.legs = {leg("red_cup_0", 8, 1, 9, 1), leg("red_cup_1", 7, 1, 8, 1), leg("", 5, 0, 6, 0)};
  MissionLog b = a;
  b.robot_id = "r1", b.start_time = 102, b.time_used = 40, b.distance = 6, b.returned_home = false;
  b.end_reason = "lost: 2 viewpoints unreached in a row";
  b.candidates = {{"red_cup_0", "red_cup", {cup.position.x, cup.position.y, 0.2}}};
  // r1's t = 12 s is t = 14 s of the team: after r0's failed look at 10 s.
  b.observations = {{"red_cup_0", "identified", 12, {2, 1, 0}}};
  b.trajectory = {{2, 2, 0}, {2, 1, 0}};
  b.legs = {leg("red_cup_0", 8, 1, 10, 1), leg("green_tin_0", 6, 1, 20, 0, false)};
  TeamMission t;
  t.robots = {a, b};
  t.missing = {"r2"};
  return t;
}

}  // namespace

TEST(TeamReport, LogSurvivesItsJson) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  const MissionLog a = twoRobots(w).robots[0];
  const MissionLog back = missionFromJson(missionToJson(a, &w));
  EXPECT_EQ(back.robot_id, "r0");
  EXPECT_DOUBLE_EQ(back.start_time, 100);
  EXPECT_DOUBLE_EQ(back.time_used, 30);
  EXPECT_EQ(back.end_reason, "plan empty");
  ASSERT_EQ(back.candidates.size(), 2u);
  EXPECT_EQ(back.candidates[1].id, "red_cup_1");
  ASSERT_EQ(back.observations.size(), 2u);
  EXPECT_EQ(back.observations[1].result, "rejected");
  EXPECT_DOUBLE_EQ(back.observations[0].where.y, 1);
  ASSERT_EQ(back.legs.size(), 3u);
  EXPECT_DOUBLE_EQ(back.legs[0].planned_drive, 8);
  EXPECT_EQ(back.trajectory.size(), a.trajectory.size());
  // Same text, so the team report quotes the robot's own numbers.
  EXPECT_EQ(formatMissionReport(back, &w), formatMissionReport(a, &w));
}

TEST(TeamReport, AnUnknownPlannedTimeStaysUnknownThroughJson) {
  MissionLog a;
  MissionLog::Leg home = leg("", std::nan(""), 0, 4, 0);
  a.legs = {home};
  const MissionLog back = missionFromJson(nlohmann::json::parse(missionToJson(a, nullptr).dump()));
  ASSERT_EQ(back.legs.size(), 1u);
  EXPECT_TRUE(std::isnan(back.legs[0].planned_drive));
  EXPECT_EQ(missionTiming(back).legs_unknown, 1);
}

TEST(TeamReport, BadJsonNamesTheField) {
  try {
    missionFromJson(nlohmann::json{{"time_used", "long"}});
    FAIL() << "a string time_used was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time_used"), std::string::npos) << e.what();
  }
  EXPECT_THROW(missionFromJson(nlohmann::json{{"trajectory", {{1}}}}), InputError);
  EXPECT_THROW(missionFromJson(nlohmann::json::array()), InputError);
}

TEST(TeamReport, OneRobotJsonHasNoTeamFields) {
  MissionLog a;
  a.world = "room";
  const auto j = missionToJson(a, nullptr);
  EXPECT_FALSE(j.contains("robot_id"));
  EXPECT_FALSE(j.contains("start_time"));
}

TEST(TeamReport, SummaryCountsDistinctCandidatesByTheLastLookAndTheMakespan) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  const TeamMission team = twoRobots(w);
  const TeamSummary s = teamSummary(team);
  EXPECT_EQ(s.robots, 2);
  EXPECT_EQ(s.candidates, 2) << "red_cup_0 seen by both counts once";
  EXPECT_EQ(s.identified, 1) << "r1 identified the cup after r0's failed look";
  EXPECT_EQ(s.rejected, 1);
  EXPECT_EQ(s.failed, 0);
  EXPECT_EQ(s.unreached, 1);
  EXPECT_DOUBLE_EQ(s.makespan, 42) << "from r0's start (100 s) to r1's end (102 + 40 s)";
  EXPECT_EQ(s.makespan_robot, "r1");
  EXPECT_DOUBLE_EQ(s.distance, 10);
  EXPECT_FALSE(s.all_home);
  // Without start times: the longest mission.
  TeamMission untimed = team;
  for (auto& r : untimed.robots) r.start_time = 0;
  EXPECT_DOUBLE_EQ(teamSummary(untimed).makespan, 40);
}

TEST(TeamReport, MergedLogOrdersLooksOnTheTeamClock) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  TeamMission team = twoRobots(w);
  team.robots[1].observations = {{"red_cup_0", "identified", 7, {}}};  // 9 s of the team: before r0's 10 s
  const MissionLog m = mergeTeamLog(team);
  ASSERT_EQ(m.observations.size(), 3u);
  EXPECT_EQ(m.observations[0].result, "identified");
  EXPECT_DOUBLE_EQ(m.observations[0].time, 9);
  EXPECT_EQ(teamSummary(team).identified, 0) << "the last look at the cup failed";
  EXPECT_EQ(teamSummary(team).failed, 1);
}

TEST(TeamReport, TextJsonAndPicture) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  const TeamMission team = twoRobots(w);
  const std::string text = formatTeamReport(team, &w);
  EXPECT_NE(text.find("3 robots"), std::string::npos) << text;
  EXPECT_NE(text.find("identified     1 of 2 candidates"), std::string::npos) << text;
  EXPECT_NE(text.find("makespan       42.0 s (to the end of r1)"), std::string::npos) << text;
  EXPECT_NE(text.find("missing        r2: no report"), std::string::npos) << text;
  EXPECT_NE(text.find("--- r0 ---"), std::string::npos) << text;
  EXPECT_NE(text.find("--- r1 ---"), std::string::npos) << text;
  EXPECT_NE(text.find("not reached"), std::string::npos) << text;
  EXPECT_NE(text.find("targets identified 1/5"), std::string::npos) << text;
  EXPECT_NE(text.find("decoys not identified 3/3"), std::string::npos) << text;
  const auto j = teamToJson(team, &w);
  EXPECT_EQ(j["team"]["identified"], 1);
  EXPECT_DOUBLE_EQ(j["team"]["makespan"].get<double>(), 42);
  EXPECT_EQ(j["robots"].size(), 2u);
  EXPECT_EQ(j["robots"][1]["robot_id"], "r1");
  EXPECT_EQ(j["missing"], nlohmann::json::array({"r2"}));
  EXPECT_EQ(j["truth"].size(), w.objects.size());

  // Each path in its robot's colour: r1's segment (2,2)-(2,1) is drawn in robotColour(1) only.
  const cv::Mat img = drawTeamMission(w.grid, team, &w);
  ASSERT_GT(img.cols, 500);
  auto count = [&](const cv::Mat& m, const cv::Scalar& c) {
    int n = 0;
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x) {
        const cv::Vec3b p = m.at<cv::Vec3b>(y, x);
        n += p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
      }
    return n;
  };
  EXPECT_NE(robotColour(0), robotColour(1));
  EXPECT_GT(count(img, robotColour(0)), 50);
  EXPECT_GT(count(img, robotColour(1)), 50);
  TeamMission alone = team;
  alone.robots.pop_back();
  const int without_r1 = count(drawTeamMission(w.grid, alone, &w), robotColour(1));
  EXPECT_LT(without_r1, count(img, robotColour(1)) / 2) << "r1's colour is its path";
}

TEST(TeamReport, OneRobotPictureIsTheTeamPictureOfThatRobotsPathColour) {
  const SimWorld w = readSimWorld(kOffice, kPackage);
  const MissionLog a = twoRobots(w).robots[0];
  const cv::Mat one = drawMission(w.grid, a, &w);
  EXPECT_EQ(cv::norm(one, drawMission(w.grid, missionFromJson(missionToJson(a, &w)), &w), cv::NORM_INF), 0)
      << "the JSON keeps what the picture needs";
}
