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
    double time = 0;           ///< s after the mission clock started
    double budget_left = 0;    ///< s
    int viewpoints = 0;
    int candidates_open = 0;
    double mission_time = 0;   ///< planned, s
    double expected_reward = 0;
    double call_seconds = 0;   ///< wall time of the plan_search call (build + solve)
    std::string status, solver, message;
  };

  std::string world;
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
};

/// Per true object: the candidate that found it (nearest within `match_radius` m, each candidate
/// used once) and what the identifier said of that candidate.
struct TruthRow {
  std::string object_id, label;
  bool decoy = false;
  std::string candidate;   ///< "" = never proposed
  double error = 0;        ///< m, candidate to true centre (horizontal)
  std::string result;      ///< identified | rejected | failed | not visited | not proposed
};
std::vector<TruthRow> matchTruth(const MissionLog& log, const SimWorld& world, double match_radius = 0.6);

nlohmann::json missionToJson(const MissionLog& log, const SimWorld* world);
/// The human-readable report (tables); `world` adds the comparison with the truth.
std::string formatMissionReport(const MissionLog& log, const SimWorld* world);
/// Map, true objects (targets squares, decoys diamonds), candidates, trajectory, results.
cv::Mat drawMission(const OccupancyGrid& grid, const MissionLog& log, const SimWorld* world);

}  // namespace osp
