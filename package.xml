<?xml version="1.0"?>
<package format="2">
  <name>object_search_planner</name>
  <version>0.1.0</version>
  <description>
    Plans where a mobile robot should look, and in which order, to identify as many candidate
    objects as possible within a mission-time budget: the constrained deterministic MDP of
    Boussard and Miura (MILP.7, iterative MILP), exact DP, compact branch-and-cut and heuristics.
  </description>
  <maintainer email="maintainers@object-search-planner.org">object_search_planner maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_depend>pkg-config</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>message_filters</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>std_srvs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>octomap</depend>
  <depend>libopencv-dev</depend>
  <depend>coinor-libcbc-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
