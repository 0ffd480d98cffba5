// object_search_sim_node: a kinematic robot with an RGB-D camera in a world file's map. Publishes
// /clock (simulated time, `time_factor` x faster than the wall clock), /map (latched), tf
// map -> odom -> base_link -> camera (optical frame), the camera's image, depth and camera_info
// rendered by ray casting, and serves move_base (move_base_msgs/MoveBaseAction): the robot follows
// the grid path at `speed` and turns to the goal's yaw, so the executor drives it exactly as it
// would drive move_base on a real robot. The simulator owns time: run every node with
// use_sim_time. Objects are seen, not felt: the robot may brush through them.
// With `~robots` [id, ...] it simulates a team in the one world: each robot's frames, camera
// topics and move_base server carry its id as a prefix (robot_1/base_link,
// robot_1/camera/rgb/image_raw, robot_1/move_base); robots neither see nor feel each other.
#include "object_search_planner/ros/sim_node.h"

#include <actionlib/server/simple_action_server.h>
#include <cv_bridge/cv_bridge.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/package.h>
#include <ros/names.h>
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
#include "object_search_planner/sim/sim_robots.h"

namespace osp {
namespace {

using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

double number(const XmlRpc::XmlRpcValue& v, const std::string& where) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  throw osp::InputError(where + ": expected a number");
}

}  // namespace

class SimNode::Impl {
 public:
  // One simulated robot: its frames, camera topics, move_base server and drive. With `~robots`
  // every name carries "<id>/"; without it (id "") the names are the single robot's of old.
  struct Robot {
    std::string id, odom_frame, base_frame, camera_frame;
    ros::Publisher image_pub, depth_pub, info_pub;
    std::unique_ptr<MoveBaseServer> server;
    std::mt19937 rng;
    double next_camera = 0;
    std::mutex mutex;  // drive
    osp::KinematicDrive drive;
    Robot(const Pose2D& start, double speed, double angular_speed) : drive(start, speed, angular_speed) {}
  };

  Impl(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
    std::string world_file;
    const std::string package = ros::package::getPath("object_search_planner");
    pnh.param<std::string>("world_file", world_file, package + "/config/worlds/office.yaml");
    world_ = osp::readSimWorld(world_file, package);
    std::string odom_frame, base_frame, camera_frame;
    pnh.param<std::string>("map_frame", map_frame_, "map");
    pnh.param<std::string>("odom_frame", odom_frame, "odom");
    pnh.param<std::string>("base_frame", base_frame, "base_link");
    pnh.param<std::string>("camera_frame", camera_frame, "camera");
    pnh.param("time_factor", time_factor_, 4.0);
    pnh.param("step", step_, 0.05);
    pnh.param("speed", speed_, 0.5);
    pnh.param("angular_speed", angular_speed_, 1.5);
    pnh.param("robot_radius", robot_radius_, 0.2);
    pnh.param("camera_rate", camera_rate_, 3.0);
    pnh.param("start_separation", start_separation_, 0.8);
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
    if (!(time_factor_ > 0) || !(step_ > 0) || !(speed_ > 0) || !(angular_speed_ > 0) || !(camera_rate_ > 0))
      throw osp::InputError("time_factor, step, speed, angular_speed and camera_rate must be > 0");
    if (!std::isfinite(start_separation_) || start_separation_ < 0)
      throw osp::InputError("~start_separation: must be finite and >= 0");
    camera_.validate();
    renderer_ = std::make_unique<osp::SceneRenderer>(world_);
    osp::TraversabilityOptions trav;
    trav.robot_radius = robot_radius_;
    traversable_ = osp::traversableMask(world_.grid, trav);
    planner_ = std::make_unique<osp::GridPlanner>(world_.grid, traversable_);
    std::vector<double> start;
    Pose2D start_pose = world_.start;
    if (pnh.getParam("start", start)) {
      osp::Cell cell;
      if (start.size() < 2 || start.size() > 3 ||
          !std::all_of(start.begin(), start.end(), [](double v) { return std::isfinite(v); }) ||
          !world_.grid.worldToCell(start[0], start[1], cell))
        throw osp::InputError("~start: expected finite [x, y] or [x, y, yaw] inside the map");
      start_pose = {start[0], start[1], start.size() > 2 ? start[2] : 0.0};
    }
    const std::vector<std::string> ids = readRobotIds(pnh);
    std::vector<Pose2D> starts{start_pose};
    if (!ids.empty()) starts = readStarts(pnh, ids.size(), start_pose);

    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    for (std::size_t i = 0; i < starts.size(); ++i) {
      auto r = std::make_unique<Robot>(starts[i], speed_, angular_speed_);
      r->id = ids.empty() ? "" : ids[i];
      const std::string prefix = r->id.empty() ? "" : r->id + "/";
      r->odom_frame = prefix + odom_frame;
      r->base_frame = prefix + base_frame;
      r->camera_frame = prefix + camera_frame;
      r->image_pub = nh_.advertise<sensor_msgs::Image>(prefix + "camera/rgb/image_raw", 2);
      r->depth_pub = nh_.advertise<sensor_msgs::Image>(prefix + "camera/depth/image_raw", 2);
      r->info_pub = nh_.advertise<sensor_msgs::CameraInfo>(prefix + "camera/rgb/camera_info", 2);
      r->rng.seed(static_cast<unsigned>(seed + static_cast<int>(i)));
      // Staggered, so that a team's renders spread over the camera period instead of one tick.
      r->next_camera = static_cast<double>(i) / (camera_rate_ * static_cast<double>(starts.size()));
      robots_.push_back(std::move(r));
    }
    now_ = ros::Time(1.0);
    ros::Time::setNow(now_);
    publishClock();
    nav_msgs::OccupancyGrid map = osp::toGridMsg(world_.grid, map_frame_);
    map.header.stamp = map.info.map_load_time = now_;
    map_pub_.publish(map);
    publishStaticTf();
    // One SimpleActionServer per robot: each runs its execute callback in its own thread, so
    // robots drive concurrently.
    for (auto& r : robots_) {
      Robot* robot = r.get();
      const std::string prefix = r->id.empty() ? "" : r->id + "/";
      r->server = std::make_unique<MoveBaseServer>(
          nh_, prefix + "move_base",
          [this, robot](const move_base_msgs::MoveBaseGoalConstPtr& g) { execute(*robot, g); }, false);
      r->server->start();
    }
    std::string names;
    for (const auto& r : robots_)
      names += (names.empty() ? "" : ", ") + (r->id.empty() ? std::string("robot") : r->id) + " at (" +
               std::to_string(r->drive.pose().x).substr(0, 5) + ", " + std::to_string(r->drive.pose().y).substr(0, 5) +
               ")";
    ROS_INFO("object_search_sim: world '%s' (%zu objects) on %s, camera %dx%d at %.1f Hz, %.1fx real time; %s",
             world_.name.c_str(), world_.objects.size(), world_.map_yaml.c_str(), camera_.width, camera_.height,
             camera_rate_, time_factor_, names.c_str());
  }

  // The clock: advances simulated time in steps, moves the robots, publishes tf and the cameras.
  void run() {
    ros::WallTime wall_next = ros::WallTime::now();
    double next_tf = 0, t = 0;
    while (ros::ok()) {
      t += step_;
      now_ += ros::Duration(step_);
      ros::Time::setNow(now_);
      publishClock();
      for (auto& r : robots_) {
        std::lock_guard<std::mutex> l(r->mutex);
        r->drive.advance(step_);
      }
      if (t >= next_tf) publishOdomTf(), next_tf = t + 0.05;
      for (auto& r : robots_)
        if (t >= r->next_camera) publishCamera(*r), r->next_camera = t + 1.0 / camera_rate_;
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
  // ~robots: a list of distinct ids, each a valid ROS name (they prefix frames and topics); an
  // absent parameter is the single robot with unprefixed names.
  static std::vector<std::string> readRobotIds(ros::NodeHandle& pnh) {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam("robots", v)) return {};
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() == 0)
      throw osp::InputError("~robots: expected a non-empty list of robot ids");
    std::vector<std::string> ids;
    for (int i = 0; i < v.size(); ++i) {
      const std::string where = "~robots[" + std::to_string(i) + "]";
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) throw osp::InputError(where + ": expected a string");
      const std::string id = static_cast<std::string>(v[i]);
      std::string error;
      if (id.empty() || id.find('/') != std::string::npos || !ros::names::validate(id, error))
        throw osp::InputError(where + ": '" + id + "' is no valid ROS name without '/'");
      if (std::find(ids.begin(), ids.end(), id) != ids.end()) throw osp::InputError(where + ": '" + id + "' repeats");
      ids.push_back(id);
    }
    return ids;
  }

  // ~starts: one [x, y] or [x, y, yaw] per robot, on a traversable cell; absent: spread around
  // the start (spreadStarts).
  std::vector<Pose2D> readStarts(ros::NodeHandle& pnh, std::size_t count, const Pose2D& centre) const {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam("starts", v))
      return osp::spreadStarts(world_.grid, traversable_, centre, static_cast<int>(count), start_separation_);
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || static_cast<std::size_t>(v.size()) != count)
      throw osp::InputError("~starts: expected one [x, y, yaw] per robot of ~robots (" + std::to_string(count) + ")");
    std::vector<Pose2D> out;
    for (int i = 0; i < v.size(); ++i) {
      const std::string where = "~starts[" + std::to_string(i) + "]";
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeArray || v[i].size() < 2 || v[i].size() > 3)
        throw osp::InputError(where + ": expected [x, y] or [x, y, yaw]");
      const double x = number(v[i][0], where), y = number(v[i][1], where),
                   yaw = v[i].size() > 2 ? number(v[i][2], where) : 0.0;
      osp::Cell c;
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw) || !world_.grid.worldToCell(x, y, c))
        throw osp::InputError(where + ": expected finite values inside the map");
      if (!traversable_[static_cast<std::size_t>(c.y) * world_.grid.width + c.x])
        throw osp::InputError(where + ": (" + std::to_string(x) + ", " + std::to_string(y) +
                              ") is not traversable (an obstacle, unknown, or within robot_radius of one)");
      out.push_back({x, y, yaw});
    }
    return out;
  }

  void publishClock() {
    rosgraph_msgs::Clock c;
    c.clock = now_;
    clock_pub_.publish(c);
  }

  void publishStaticTf() {
    std::vector<geometry_msgs::TransformStamped> all;
    for (const auto& r : robots_) {
      geometry_msgs::TransformStamped m2o, b2c;
      m2o.header.stamp = b2c.header.stamp = now_;
      m2o.header.frame_id = map_frame_;
      m2o.child_frame_id = r->odom_frame;
      m2o.transform.rotation.w = 1.0;
      b2c.header.frame_id = r->base_frame;
      b2c.child_frame_id = r->camera_frame;
      b2c.transform.translation.x = camera_.mount_x;
      b2c.transform.translation.z = camera_.mount_height;
      tf2::Quaternion q;
      q.setRPY(-M_PI / 2, 0, -M_PI / 2);  // optical frame: z forward, x right, y down
      b2c.transform.rotation.x = q.x(), b2c.transform.rotation.y = q.y(), b2c.transform.rotation.z = q.z(),
      b2c.transform.rotation.w = q.w();
      all.push_back(m2o);
      all.push_back(b2c);
    }
    static_tf_.sendTransform(all);
  }

  void publishOdomTf() {
    std::vector<geometry_msgs::TransformStamped> all;
    for (auto& r : robots_) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = now_;
      t.header.frame_id = r->odom_frame;
      t.child_frame_id = r->base_frame;
      osp::Pose2D p;
      {
        std::lock_guard<std::mutex> l(r->mutex);
        p = r->drive.pose();
      }
      t.transform.translation.x = p.x;
      t.transform.translation.y = p.y;
      t.transform.rotation = osp::toPoseMsg(p).orientation;
      all.push_back(t);
    }
    tf_.sendTransform(all);
  }

  void publishCamera(Robot& r) {
    osp::Pose2D p;
    {
      std::lock_guard<std::mutex> l(r.mutex);
      p = r.drive.pose();
    }
    if (r.image_pub.getNumSubscribers() == 0 && r.depth_pub.getNumSubscribers() == 0) return;
    const osp::RgbdFrame f = renderer_->render(p, camera_, &r.rng);
    std_msgs::Header h;
    h.stamp = now_;
    h.frame_id = r.camera_frame;
    r.image_pub.publish(cv_bridge::CvImage(h, "bgr8", f.bgr).toImageMsg());
    r.depth_pub.publish(cv_bridge::CvImage(h, "32FC1", f.depth).toImageMsg());
    sensor_msgs::CameraInfo info;
    info.header = h;
    info.width = camera_.width;
    info.height = camera_.height;
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    info.K = {camera_.fx(), 0, camera_.cx(), 0, camera_.fy(), camera_.cy(), 0, 0, 1};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.P = {camera_.fx(), 0, camera_.cx(), 0, 0, camera_.fy(), camera_.cy(), 0, 0, 0, 1, 0};
    r.info_pub.publish(info);
  }

  // Runs in robot r's own server thread: plans the grid path, hands it to r's drive and waits
  // (polling, wall clock) for the arrival or a preemption.
  void execute(Robot& r, const move_base_msgs::MoveBaseGoalConstPtr& goal) {
    MoveBaseServer& server = *r.server;
    const auto& gp = goal->target_pose;
    if (!gp.header.frame_id.empty() && gp.header.frame_id != map_frame_) {
      server.setAborted(move_base_msgs::MoveBaseResult(),
                        "goal frame '" + gp.header.frame_id + "' is not " + map_frame_);
      return;
    }
    const osp::Pose2D target = osp::fromPoseMsg(gp.pose);
    if (!std::isfinite(target.x) || !std::isfinite(target.y) || !std::isfinite(target.yaw)) {
      server.setAborted(move_base_msgs::MoveBaseResult(), "goal pose is not finite");
      return;
    }
    osp::Pose2D from;
    {
      std::lock_guard<std::mutex> l(r.mutex);
      from = r.drive.pose();
    }
    std::vector<osp::Point2> path;
    if (std::hypot(target.x - from.x, target.y - from.y) < 1e-3)
      path = {{target.x, target.y}};
    else
      path = planner_->path({from.x, from.y}, {target.x, target.y});
    if (path.empty()) {
      ROS_WARN("object_search_sim: %sno path to (%.2f, %.2f)", r.id.empty() ? "" : (r.id + ": ").c_str(), target.x,
               target.y);
      server.setAborted(move_base_msgs::MoveBaseResult(), "no path to the goal");
      return;
    }
    {
      std::lock_guard<std::mutex> l(r.mutex);
      r.drive.drive(path, target.yaw);
    }
    ros::WallRate poll(100);
    while (ros::ok()) {
      {
        std::lock_guard<std::mutex> l(r.mutex);
        if (r.drive.arrived()) break;
        if (server.isPreemptRequested()) {
          r.drive.stop();
          server.setPreempted();
          return;
        }
        move_base_msgs::MoveBaseFeedback fb;
        fb.base_position.header.frame_id = map_frame_;
        fb.base_position.header.stamp = now_;
        fb.base_position.pose = osp::toPoseMsg(r.drive.pose());
        server.publishFeedback(fb);
      }
      poll.sleep();
    }
    server.setSucceeded();
  }

  ros::NodeHandle nh_;
  osp::SimWorld world_;
  std::unique_ptr<osp::SceneRenderer> renderer_;
  std::vector<std::uint8_t> traversable_;
  std::unique_ptr<osp::GridPlanner> planner_;
  osp::CameraModel camera_;
  std::string map_frame_;
  double time_factor_ = 4, step_ = 0.05, speed_ = 0.5, angular_speed_ = 1.5, robot_radius_ = 0.2, camera_rate_ = 3,
         start_separation_ = 0.8;
  ros::Publisher clock_pub_, map_pub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::vector<std::unique_ptr<Robot>> robots_;
  ros::Time now_;
};

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : impl_(std::make_unique<Impl>(nh, pnh)) {}
SimNode::~SimNode() = default;
void SimNode::run() { impl_->run(); }

}  // namespace osp
