// object_search_sim_node: a kinematic robot with an RGB-D camera in a world file's map. Publishes
// /clock (simulated time, `time_factor` x faster than the wall clock), /map (latched), tf
// map -> odom -> base_link -> camera (optical frame), the camera's image, depth and camera_info
// rendered by ray casting, and serves move_base (move_base_msgs/MoveBaseAction): the robot follows
// the grid path at `speed` and turns to the goal's yaw, so the executor drives it exactly as it
// would drive move_base on a real robot. The simulator owns time: run every node with
// use_sim_time. Objects are seen, not felt: the robot may brush through them.
#include "object_search_planner/ros/sim_node.h"

#include <actionlib/server/simple_action_server.h>
#include <cv_bridge/cv_bridge.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/mapping/grid_paths.h"
#include "object_search_planner/ros/conversions.h"
#include "object_search_planner/sim/scene_renderer.h"

namespace osp {
namespace {

using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

}  // namespace

class SimNode::Impl {
 public:
  Impl(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
    std::string world_file;
    const std::string package = ros::package::getPath("object_search_planner");
    pnh.param<std::string>("world_file", world_file, package + "/config/worlds/office.yaml");
    world_ = osp::readSimWorld(world_file, package);
    pnh.param<std::string>("map_frame", map_frame_, "map");
    pnh.param<std::string>("odom_frame", odom_frame_, "odom");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param<std::string>("camera_frame", camera_frame_, "camera");
    pnh.param("time_factor", time_factor_, 4.0);
    pnh.param("step", step_, 0.05);
    pnh.param("speed", speed_, 0.5);
    pnh.param("angular_speed", angular_speed_, 1.5);
    pnh.param("robot_radius", robot_radius_, 0.2);
    pnh.param("camera_rate", camera_rate_, 3.0);
    pnh.param("camera/width", camera_.width, 480);
    pnh.param("camera/height", camera_.height, 360);
    pnh.param("camera/hfov", camera_.hfov_deg, 60.0);
    pnh.param("camera/mount_x", camera_.mount_x, 0.1);
    pnh.param("camera/mount_height", camera_.mount_height, 0.3);
    pnh.param("camera/max_range", camera_.max_range, 8.0);
    pnh.param("camera/noise", camera_.noise_sigma, 2.0);
    pnh.param("camera/depth_noise", camera_.depth_noise, 0.005);
    int seed = 1;
    pnh.param("seed", seed, 1);
    rng_.seed(static_cast<unsigned>(seed));
    if (!(time_factor_ > 0) || !(step_ > 0) || !(speed_ > 0) || !(angular_speed_ > 0) || !(camera_rate_ > 0))
      throw osp::InputError("time_factor, step, speed, angular_speed and camera_rate must be > 0");
    camera_.validate();
    renderer_ = std::make_unique<osp::SceneRenderer>(world_);
    osp::TraversabilityOptions trav;
    trav.robot_radius = robot_radius_;
    traversable_ = osp::traversableMask(world_.grid, trav);
    planner_ = std::make_unique<osp::GridPlanner>(world_.grid, traversable_);
    std::vector<double> start;
    pose_ = world_.start;
    if (pnh.getParam("start", start)) {
      osp::Cell cell;
      if (start.size() < 2 || start.size() > 3 ||
          !std::all_of(start.begin(), start.end(), [](double v) { return std::isfinite(v); }) ||
          !world_.grid.worldToCell(start[0], start[1], cell))
        throw osp::InputError("~start: expected finite [x, y] or [x, y, yaw] inside the map");
      pose_ = {start[0], start[1], start.size() > 2 ? start[2] : 0.0};
    }

    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    image_pub_ = nh_.advertise<sensor_msgs::Image>("camera/rgb/image_raw", 2);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("camera/depth/image_raw", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera/rgb/camera_info", 2);
    now_ = ros::Time(1.0);
    ros::Time::setNow(now_);
    publishClock();
    nav_msgs::OccupancyGrid map = osp::toGridMsg(world_.grid, map_frame_);
    map.header.stamp = map.info.map_load_time = now_;
    map_pub_.publish(map);
    publishStaticTf();
    server_ = std::make_unique<MoveBaseServer>(
        nh_, "move_base", [this](const move_base_msgs::MoveBaseGoalConstPtr& g) { execute(g); }, false);
    server_->start();
    ROS_INFO("object_search_sim: world '%s' (%zu objects) on %s, camera %dx%d at %.1f Hz, %.1fx real time",
             world_.name.c_str(), world_.objects.size(), world_.map_yaml.c_str(), camera_.width, camera_.height,
             camera_rate_, time_factor_);
  }

  // The clock: advances simulated time in steps, moves the robot, publishes tf and the camera.
  void run() {
    ros::WallTime wall_next = ros::WallTime::now();
    double next_camera = 0, next_tf = 0, t = 0;
    while (ros::ok()) {
      t += step_;
      now_ += ros::Duration(step_);
      ros::Time::setNow(now_);
      publishClock();
      {
        std::lock_guard<std::mutex> l(mutex_);
        advance(step_);
      }
      if (t >= next_tf) publishOdomTf(), next_tf = t + 0.05;
      if (t >= next_camera) publishCamera(), next_camera = t + 1.0 / camera_rate_;
      // Lockstep: if rendering is slow, simulated time waits for it rather than running ahead.
      wall_next += ros::WallDuration(step_ / time_factor_);
      const ros::WallTime w = ros::WallTime::now();
      if (wall_next > w)
        (wall_next - w).sleep();
      else
        wall_next = w;
    }
  }

 private:
  void publishClock() {
    rosgraph_msgs::Clock c;
    c.clock = now_;
    clock_pub_.publish(c);
  }

  void publishStaticTf() {
    geometry_msgs::TransformStamped m2o, b2c;
    m2o.header.stamp = b2c.header.stamp = now_;
    m2o.header.frame_id = map_frame_;
    m2o.child_frame_id = odom_frame_;
    m2o.transform.rotation.w = 1.0;
    b2c.header.frame_id = base_frame_;
    b2c.child_frame_id = camera_frame_;
    b2c.transform.translation.x = camera_.mount_x;
    b2c.transform.translation.z = camera_.mount_height;
    tf2::Quaternion q;
    q.setRPY(-M_PI / 2, 0, -M_PI / 2);  // optical frame: z forward, x right, y down
    b2c.transform.rotation.x = q.x(), b2c.transform.rotation.y = q.y(), b2c.transform.rotation.z = q.z(),
    b2c.transform.rotation.w = q.w();
    static_tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{m2o, b2c});
  }

  void publishOdomTf() {
    geometry_msgs::TransformStamped t;
    t.header.stamp = now_;
    t.header.frame_id = odom_frame_;
    t.child_frame_id = base_frame_;
    osp::Pose2D p;
    {
      std::lock_guard<std::mutex> l(mutex_);
      p = pose_;
    }
    t.transform.translation.x = p.x;
    t.transform.translation.y = p.y;
    t.transform.rotation = osp::toPoseMsg(p).orientation;
    tf_.sendTransform(t);
  }

  void publishCamera() {
    osp::Pose2D p;
    {
      std::lock_guard<std::mutex> l(mutex_);
      p = pose_;
    }
    if (image_pub_.getNumSubscribers() == 0 && depth_pub_.getNumSubscribers() == 0) return;
    const osp::RgbdFrame f = renderer_->render(p, camera_, &rng_);
    std_msgs::Header h;
    h.stamp = now_;
    h.frame_id = camera_frame_;
    image_pub_.publish(cv_bridge::CvImage(h, "bgr8", f.bgr).toImageMsg());
    depth_pub_.publish(cv_bridge::CvImage(h, "32FC1", f.depth).toImageMsg());
    sensor_msgs::CameraInfo info;
    info.header = h;
    info.width = camera_.width;
    info.height = camera_.height;
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    info.K = {camera_.fx(), 0, camera_.cx(), 0, camera_.fy(), camera_.cy(), 0, 0, 1};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.P = {camera_.fx(), 0, camera_.cx(), 0, 0, camera_.fy(), camera_.cy(), 0, 0, 0, 1, 0};
    info_pub_.publish(info);
  }

  // Follow the waypoints at speed (turning towards each first when it lies behind), then turn
  // to the goal's yaw. Called with mutex_ held.
  void advance(double dt) {
    if (!moving_) return;
    double budget = dt;
    while (budget > 1e-12 && next_ < waypoints_.size()) {
      const osp::Point2& w = waypoints_[next_];
      const double dx = w.x - pose_.x, dy = w.y - pose_.y, d = std::hypot(dx, dy);
      if (d < 1e-6) {
        ++next_;
        continue;
      }
      const double heading = std::atan2(dy, dx), turn = wrapAngle(heading - pose_.yaw);
      if (std::abs(turn) > M_PI / 3) {  // too far off: turn on the spot first
        const double step = std::min(std::abs(turn), angular_speed_ * budget);
        pose_.yaw = wrapAngle(pose_.yaw + std::copysign(step, turn));
        budget -= step / angular_speed_;
        continue;
      }
      pose_.yaw = heading;
      const double step = std::min(d, speed_ * budget);
      pose_.x += dx / d * step, pose_.y += dy / d * step;
      budget -= step / speed_;
      if (step >= d - 1e-9) ++next_;
    }
    if (next_ >= waypoints_.size() && budget > 1e-12) {
      const double turn = wrapAngle(goal_yaw_ - pose_.yaw);
      const double step = std::min(std::abs(turn), angular_speed_ * budget);
      pose_.yaw = wrapAngle(pose_.yaw + std::copysign(step, turn));
      if (std::abs(wrapAngle(goal_yaw_ - pose_.yaw)) < 1e-6) moving_ = false, arrived_ = true;
    }
  }

  void execute(const move_base_msgs::MoveBaseGoalConstPtr& goal) {
    const auto& gp = goal->target_pose;
    if (!gp.header.frame_id.empty() && gp.header.frame_id != map_frame_) {
      server_->setAborted(move_base_msgs::MoveBaseResult(),
                          "goal frame '" + gp.header.frame_id + "' is not " + map_frame_);
      return;
    }
    const osp::Pose2D target = osp::fromPoseMsg(gp.pose);
    if (!std::isfinite(target.x) || !std::isfinite(target.y) || !std::isfinite(target.yaw)) {
      server_->setAborted(move_base_msgs::MoveBaseResult(), "goal pose is not finite");
      return;
    }
    osp::Pose2D from;
    {
      std::lock_guard<std::mutex> l(mutex_);
      from = pose_;
    }
    std::vector<osp::Point2> path;
    if (std::hypot(target.x - from.x, target.y - from.y) < 1e-3)
      path = {{target.x, target.y}};
    else
      path = planner_->path({from.x, from.y}, {target.x, target.y});
    if (path.empty()) {
      ROS_WARN("object_search_sim: no path to (%.2f, %.2f)", target.x, target.y);
      server_->setAborted(move_base_msgs::MoveBaseResult(), "no path to the goal");
      return;
    }
    {
      std::lock_guard<std::mutex> l(mutex_);
      waypoints_ = path;
      next_ = 0;
      goal_yaw_ = target.yaw;
      arrived_ = false;
      moving_ = true;
    }
    ros::WallRate poll(100);
    while (ros::ok()) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        if (arrived_) break;
        if (server_->isPreemptRequested()) {
          moving_ = false;
          server_->setPreempted();
          return;
        }
        move_base_msgs::MoveBaseFeedback fb;
        fb.base_position.header.frame_id = map_frame_;
        fb.base_position.header.stamp = now_;
        fb.base_position.pose = osp::toPoseMsg(pose_);
        server_->publishFeedback(fb);
      }
      poll.sleep();
    }
    server_->setSucceeded();
  }

  ros::NodeHandle nh_;
  osp::SimWorld world_;
  std::unique_ptr<osp::SceneRenderer> renderer_;
  std::vector<std::uint8_t> traversable_;
  std::unique_ptr<osp::GridPlanner> planner_;
  osp::CameraModel camera_;
  std::mt19937 rng_;
  std::string map_frame_, odom_frame_, base_frame_, camera_frame_;
  double time_factor_ = 4, step_ = 0.05, speed_ = 0.5, angular_speed_ = 1.5, robot_radius_ = 0.2, camera_rate_ = 3;
  ros::Publisher clock_pub_, map_pub_, image_pub_, depth_pub_, info_pub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::unique_ptr<MoveBaseServer> server_;
  ros::Time now_;

  std::mutex mutex_;  // pose_ and the motion below
  osp::Pose2D pose_;
  std::vector<osp::Point2> waypoints_;
  std::size_t next_ = 0;
  double goal_yaw_ = 0;
  bool moving_ = false, arrived_ = false;
};

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : impl_(std::make_unique<Impl>(nh, pnh)) {}
SimNode::~SimNode() = default;
void SimNode::run() { impl_->run(); }

}  // namespace osp
