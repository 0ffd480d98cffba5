// What a mission did, as the executor saw it, and how it compares with the simulator's truth:
// the report printed at the end, mission.json and mission.png. ROS-free.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "object_search_planner/mapping/grid_paths.h"
#include "object_search_planner/mapping/occupancy_grid.h"
#include "object_search_planner/sim/sim_world.h"

namespace osp {

struct MissionLog {
  struct SeenCandidate {
    std::string id, label;
    Point3 position;
  };
  struct Observation {
    std::string object_id;
    std::string result;  ///< identified | rejected | failed
    double time = 0;     ///< s after the mission clock started
    Pose2D where;
  };
  struct PlanRecord {
    double time = 0;         ///< s after the mission clock started
    double budget_left = 0;  ///< s
    int viewpoints = 0;
    int candidates_open = 0;
    double mission_time = 0;  ///< planned, s
    double expected_reward = 0;
    double call_seconds = 0;  ///< wall time of the plan_search call (build + solve)
    std::string status, solver, message;
  };
  /// One leg as the executor ran it: replan, drive to the first viewpoint of the current plan,
  /// observe it; or (object_id "") the drive home. Planned times come from the plan followed,
  /// executed times are measured on the mission clock (simulated time in the demo).
  struct Leg {
    std::string object_id;          ///< "" = the drive home
    int plan = -1;                  ///< index into `plans` of the plan followed; -1 = none
    double start = 0;               ///< s after the mission clock started, when the drive began
    double replan = 0;              ///< executed s in plan_search before the drive (planned: none)
    double planned_drive = 0;       ///< s: the viewpoint's arrival_time; NaN = unknown (home legs only)
    double planned_observe = 0;     ///< s: its departure_time - arrival_time (home: 0)
    double drive = 0, observe = 0;  ///< executed s; observe = settle + identify
    double distance = 0;            ///< m driven in this leg
    bool reached = true;            ///< false: move_base failed, nothing observed
  };

  std::string world;
  std::string robot_id;   ///< team mode: this robot's id ("" = one robot; mission.json as before)
  double start_time = 0;  ///< team mode: ROS time [s] the mission clock started (for the makespan)
  Pose2D start;
  double budget = 0;            ///< s, from the first plan on
  double look_around_time = 0;  ///< s before the first plan
  double time_used = 0;         ///< s from the first plan until back home
  double distance = 0;          ///< m driven
  bool returned_home = false;
  std::string end_reason;
  int planner_restarts_waited = 0;  ///< times the executor waited for plan_search to come back
  std::vector<Pose2D> trajectory;
  std::vector<SeenCandidate> candidates;
  std::vector<Observation> observations;
  std::vector<PlanRecord> plans;
  std::vector<Leg> legs;
};

/// Planned against executed time for the mission: planned = the legs' planned drive + observe
/// times (the drive home from the last plan followed, when it had one viewpoint left; otherwise
/// unknown and left out), executed = time_used, which also holds the replanning between legs.
struct MissionTiming {
  double planned = 0;           ///< s, sum over the legs with a known planned time
  double executed = 0;          ///< s, time_used
  double compared = 0;          ///< s, executed minus the legs without a planned time (= executed when all are known)
  double error = 0;             ///< s, compared - planned
  double error_percent = 0;     ///< 100 error / planned (0 when planned is 0)
  int legs_unknown = 0;         ///< legs without a planned time (left out of `planned`)
  double unknown_executed = 0;  ///< s, their executed drive + observe time
  double replan = 0;            ///< s, executed time in plan_search before every leg (planned: none)
  double other = 0;             ///< s, compared time outside every leg's replan/drive/observe
  double drive_planned = 0, drive_executed = 0, observe_planned = 0, observe_executed = 0;  ///< over the known legs
  bool within_budget = true;                                                                ///< time_used <= budget
};
MissionTiming missionTiming(const MissionLog& log);

/// Looks at an object that an earlier look had failed to identify, and what they found.
struct SecondLooks {
  int taken = 0;
  int identified = 0;
  int rejected = 0;
  int failed = 0;
};
SecondLooks secondLooks(const MissionLog& log);

/// Per true object: the candidate that found it (nearest within `match_radius` m, each candidate
/// used once) and what the identifier said of that candidate.
struct TruthRow {
  std::string object_id, label;
  bool decoy = false;
  std::string candidate;  ///< "" = never proposed
  double error = 0;       ///< m, candidate to true centre (horizontal)
  std::string result;     ///< identified | rejected | failed | not visited | not proposed
};
std::vector<TruthRow> matchTruth(const MissionLog& log, const SimWorld& world, double match_radius = 0.6);

nlohmann::json missionToJson(const MissionLog& log, const SimWorld* world);
/// The human-readable report (tables); `world` adds the comparison with the truth.
std::string formatMissionReport(const MissionLog& log, const SimWorld* world);
/// Map, true objects (targets squares, decoys diamonds), candidates, trajectory, results.
cv::Mat drawMission(const OccupancyGrid& grid, const MissionLog& log, const SimWorld* world);

/// The log back from missionToJson (what a team robot publishes); absent fields keep their
/// defaults, a field of the wrong type throws InputError naming it.
MissionLog missionFromJson(const nlohmann::json& j);

/// A team mission: one log per robot that reported, and the ids of those that did not.
struct TeamMission {
  std::vector<MissionLog> robots;
  std::vector<std::string> missing;  ///< robot ids without a report
};
/// The team's figures: distinct candidates identified by any robot, the makespan (first mission
/// clock start to the last robot's end; the longest time_used when start times are unknown).
struct TeamSummary {
  int robots = 0;
  int candidates = 0;  ///< distinct ids proposed to any robot
  int identified = 0;  ///< distinct candidates whose last look (by any robot) identified them
  int rejected = 0, failed = 0, unreached = 0;
  double makespan = 0;         ///< s
  std::string makespan_robot;  ///< the robot that ended last
  double distance = 0;         ///< m, over the team
  bool all_home = true;
};
TeamSummary teamSummary(const TeamMission& team);
/// One log of the whole team for the comparison with the truth: the candidates of every robot
/// (each id once) and every observation in time order (mission clocks aligned by start_time).
MissionLog mergeTeamLog(const TeamMission& team);
nlohmann::json teamToJson(const TeamMission& team, const SimWorld* world);
/// Per robot: candidates seen and identified, time used, planned vs executed per leg and for its
/// mission; the team: identified, makespan; with `world`, the comparison with the truth.
std::string formatTeamReport(const TeamMission& team, const SimWorld* world);
/// drawMission for the team: each robot's path and viewpoints in its own colour (robotColour).
cv::Mat drawTeamMission(const OccupancyGrid& grid, const TeamMission& team, const SimWorld* world);
/// BGR colour of the k-th robot of a team picture (distinct for k < 6, then repeating).
cv::Scalar robotColour(std::size_t k);

}  // namespace osp
