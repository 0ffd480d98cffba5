<launch>
  <!-- One robot of a team (issue 24), every node in the robot's namespace <id>: the executor (its
       part of the mission; the lead also writes the team report and, with shutdown_when_done,
       ends the launch), the colour-histogram detector on its camera (-> /<id>/candidates, merged
       by team_planner.launch's fusion node into /candidates) and the SIFT identifier (-> the
       global /observation_results). It expects camera topics /<id>/camera/{rgb/image_raw,
       depth/image_raw, rgb/camera_info}, tf map -> <id>/base_link and /<id>/move_base, as the
       simulator with ~robots (or the robot's own drivers) provide.
       roslaunch object_search_planner team_robot.launch id:=robot_1 team_robots:="[robot_0, robot_1]" -->
  <arg name="id" doc="robot id: its namespace and frame prefix"/>
  <arg name="budget" default="150" doc="[s] the mission budget"/>
  <arg name="lead" default="false" doc="true on the first robot only: it starts the team plan and writes the report"/>
  <arg name="team_robots" default="[$(arg id)]" doc="every robot of the team (the lead's list)"/>
  <arg name="output_dir" default=""/>
  <arg name="world" default="" doc="a simulator world: the report compares with its truth"/>
  <arg name="models" default="[$(find object_search_planner)/config/objects/red_cup.yaml, $(find object_search_planner)/config/objects/green_tin.yaml]"/>
  <arg name="machine" default="" doc="a machine declared by the including launch file ('' = this one)"/>
  <arg name="config" default="$(find object_search_planner)/config/demo.yaml" doc="parameters of the nodes, by node name"/>
  <arg name="look_around" default="true"/>
  <arg name="output" default="log"/>
  <arg name="executor" default="true" doc="false: perception only (tests)"/>
  <arg name="executor_required" default="$(arg lead)"/>
  <arg name="planner" default="/object_search_planner" doc="the planner node's name"/>

  <group ns="$(arg id)">
    <!-- The sections of the config file land in this namespace (/<id>/object_search_detector/...);
         the parameters below, declared after, override them. -->
    <rosparam command="load" file="$(arg config)"/>

    <node pkg="object_search_planner" type="object_search_detector_node" name="object_search_detector"
          machine="$(arg machine)" output="$(arg output)">
      <rosparam param="object_files" subst_value="true">$(arg models)</rosparam>
      <param name="map_frame" value="map"/>
      <remap from="image" to="/$(arg id)/camera/rgb/image_raw"/>
      <remap from="depth" to="/$(arg id)/camera/depth/image_raw"/>
      <remap from="camera_info" to="/$(arg id)/camera/rgb/camera_info"/>
      <!-- candidates: /<id>/candidates, this robot's ids; the fusion node renames them -->
    </node>

    <node pkg="object_search_planner" type="object_search_identifier_node" name="object_search_identifier"
          machine="$(arg machine)" output="$(arg output)">
      <rosparam param="object_files" subst_value="true">$(arg models)</rosparam>
      <param name="map_frame" value="map"/>
      <param name="base_frame" value="$(arg id)/base_link"/>
      <remap from="image" to="/$(arg id)/camera/rgb/image_raw"/>
      <remap from="camera_info" to="/$(arg id)/camera/rgb/camera_info"/>
      <!-- the fused set: Identify's object_id is a fused id -->
      <remap from="candidates" to="/candidates"/>
      <remap from="plan" to="$(arg planner)/$(arg id)/plan"/>
      <remap from="observation_results" to="/observation_results"/>
    </node>

    <node if="$(arg executor)" pkg="object_search_planner" type="object_search_executor_node"
          name="object_search_executor" machine="$(arg machine)" output="screen" required="$(arg executor_required)">
      <param name="robot_id" value="$(arg id)"/>
      <param name="team_lead" value="$(arg lead)"/>
      <rosparam param="team_robots" subst_value="true">$(arg team_robots)</rosparam>
      <param name="budget" value="$(arg budget)"/>
      <param name="base_frame" value="$(arg id)/base_link"/>
      <param name="identify_service" value="/$(arg id)/object_search_identifier/identify"/>
      <param name="world_file" value="$(arg world)"/>
      <param name="output_dir" value="$(arg output_dir)"/>
      <param name="look_around" value="$(arg look_around)"/>
      <param name="shutdown_when_done" value="$(eval arg('lead') and arg('executor_required'))"/>
      <!-- move_base: relative, so /<id>/move_base; the map and the fused candidates are the team's -->
      <remap from="map" to="/map"/>
      <remap from="candidates" to="/candidates"/>
    </node>
  </group>
</launch>
