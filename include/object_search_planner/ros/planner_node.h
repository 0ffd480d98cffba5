// The planner node: map and candidates in, ~plan_search with a time budget, ordered plan out.
// A thin wrapper: everything from the map to the plan is the core library.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <object_search_planner/CandidateObjectArray.h>
#include <object_search_planner/ObservationResult.h>
#include <object_search_planner/PlanSearch.h>
#include <object_search_planner/ViewpointPlan.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/mapping/viewpoint_generator.h"

namespace osp {

namespace msgs = ::object_search_planner;

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~PlannerNode();

 private:
  // The world derived from one map message; replaced, never mutated, when a new map arrives.
  struct World {
    OccupancyGrid grid;
    std::vector<std::uint8_t> traversable;
    std::shared_ptr<GridPlanner> planner;
    std::shared_ptr<OctomapWorld> octomap;
    unsigned version = 0;
  };

  struct PlanRequest {
    double budget = 0.0;
    double min_reward = 0.0;
    std::string solver;
    double timeout = 0.0;
    std::optional<Point2> home;        ///< unset: back to the pose at the call
    std::set<std::string> exclude;     ///< finished by the caller
  };

  struct PlanOutcome {
    bool success = false;
    std::string message;
    msgs::ViewpointPlan plan;
    Point2 home;
  };

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onCandidates(const msgs::CandidateObjectArray::ConstPtr& msg);
  void onObservation(const msgs::ObservationResult::ConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  bool onPlanSearch(msgs::PlanSearch::Request& req, msgs::PlanSearch::Response& res);
  void replanLoop();

  /// Builds the problem from the current snapshot and solves it; publishes on success.
  PlanOutcome plan(const PlanRequest& request);
  bool startPose(const World& world, Pose2D& start, std::string& error);
  void publish(const World& world, const SearchProblem& problem, const SolveResult& result, const msgs::ViewpointPlan& plan,
               const Point2& home);
  void dump(const SearchProblem& problem, const SolveOptions& options, const SolveResult& result);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber map_sub_, cand_sub_, obs_sub_, cloud_sub_;
  ros::Publisher plan_pub_, path_pub_, marker_pub_;
  ros::ServiceServer plan_srv_;

  // Parameters.
  std::string map_frame_, base_frame_, solver_, dump_dir_;
  bool start_from_tf_ = true, replan_on_result_ = true;
  double planning_timeout_ = 10.0;
  Pose2D start_param_;
  bool have_start_param_ = false;
  ProblemBuildOptions build_;

  std::mutex data_mutex_;  // world_, candidates_, observations
  std::shared_ptr<const World> world_;
  std::vector<Candidate> candidates_;
  std::set<std::string> finished_objects_;        // IDENTIFIED or REJECTED
  std::vector<std::pair<std::string, Pose2D>> failed_views_;
  unsigned map_versions_ = 0;

  std::mutex plan_mutex_;  // serialises solves
  ros::Time last_call_;  // ROS time: simulated time in simulation
  PlanRequest last_request_;
  bool have_last_request_ = false;
  std::vector<msgs::Viewpoint> last_plan_;

  std::mutex replan_mutex_;
  std::condition_variable replan_cv_;
  bool replan_pending_ = false, stopping_ = false;
  std::thread replan_thread_;
};

}  // namespace osp
