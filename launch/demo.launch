<launch>
  <!-- A whole object-search mission with no robot: simulator (map, tf, RGB-D camera, move_base)
       + detector + identifier + planner + executor, on simulated time. The executor prints the
       mission report and writes output_dir/mission.{json,png}; the launch ends with it.
       roslaunch object_search_planner demo.launch budget:=120 world:=/path/to/world.yaml
       robots:=2..5 runs a team instead (issue 24): the simulator with robot_0 .. robot_{N-1},
       team_planner.launch (planner + candidate fusion) and one team_robot.launch per robot
       (executor, detector, identifier in the robot's namespace); robot_0 leads and writes the
       team report. robots:=1 (default) is the one-robot demo, unchanged. -->
  <arg name="world" default="$(find object_search_planner)/config/worlds/office.yaml"/>
  <arg name="budget" default="150"/>
  <arg name="output_dir" default=""/>
  <arg name="time_factor" default="4.0"/>
  <arg name="look_around" default="true"/>
  <arg name="solver" default="auto"/>
  <arg name="output" default="log"/>
  <arg name="planner_respawn" default="false"/>
  <arg name="executor_required" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="robots" default="1" doc="1: one robot; 2..5: a team"/>
  <arg name="team_camera_rate" default="2.0" doc="[Hz] per robot of a team, simulated time (one robot: config's 3 Hz)"/>
  <arg name="demo_config" default="$(find object_search_planner)/config/demo.yaml"/>
  <param name="/use_sim_time" value="true"/>
  <arg name="models" default="[$(find object_search_planner)/config/objects/red_cup.yaml, $(find object_search_planner)/config/objects/green_tin.yaml]"/>
  <arg if="$(eval not 1 &lt;= int(arg('robots')) &lt;= 5)" name="robots_must_be_1_to_5" value="$(arg robots_must_be_1_to_5)"/>
  <arg name="team" value="$(eval '[' + ', '.join(['robot_0', 'robot_1', 'robot_2', 'robot_3', 'robot_4'][:int(arg('robots'))]) + ']')"/>
  <arg name="single" value="$(eval int(arg('robots')) == 1)"/>

  <group if="$(arg single)">

    <node pkg="object_search_planner" type="object_search_sim_node" name="object_search_sim" output="$(arg output)" required="true">
      <param name="world_file" value="$(arg world)"/>
    </node>

    <node pkg="object_search_planner" type="object_search_detector_node" name="object_search_detector" output="$(arg output)">
      <rosparam param="object_files" subst_value="true">$(arg models)</rosparam>
      <remap from="image" to="/camera/rgb/image_raw"/>
      <remap from="depth" to="/camera/depth/image_raw"/>
      <remap from="camera_info" to="/camera/rgb/camera_info"/>
    </node>

    <node pkg="object_search_planner" type="object_search_identifier_node" name="object_search_identifier" output="$(arg output)">
      <rosparam param="object_files" subst_value="true">$(arg models)</rosparam>
      <remap from="image" to="/camera/rgb/image_raw"/>
      <remap from="camera_info" to="/camera/rgb/camera_info"/>
    </node>

    <node pkg="object_search_planner" type="object_search_planner_node" name="object_search_planner" output="$(arg output)"
          respawn="$(arg planner_respawn)" respawn_delay="1">
      <rosparam command="load" file="$(find object_search_planner)/config/planner.yaml"/>
      <param name="solver" value="$(arg solver)"/>
    </node>

    <node pkg="object_search_planner" type="object_search_executor_node" name="object_search_executor" output="screen"
          required="$(arg executor_required)">
      <param name="shutdown_when_done" value="$(arg executor_required)"/>
      <param name="budget" value="$(arg budget)"/>
      <param name="world_file" value="$(arg world)"/>
      <param name="output_dir" value="$(arg output_dir)"/>
      <param name="look_around" value="$(arg look_around)"/>
    </node>
  </group>

  <group unless="$(arg single)">
    <node pkg="object_search_planner" type="object_search_sim_node" name="object_search_sim" output="$(arg output)" required="true">
      <param name="world_file" value="$(arg world)"/>
      <rosparam param="robots" subst_value="true">$(arg team)</rosparam>
    </node>
    <include file="$(find object_search_planner)/launch/team_planner.launch">
      <arg name="team_robots" value="$(arg team)"/>
      <arg name="solver" value="$(arg solver)"/>
      <arg name="output" value="$(arg output)"/>
      <arg name="planner_respawn" value="$(arg planner_respawn)"/>
      <arg name="config" value="$(arg demo_config)"/>
    </include>
    <include file="$(find object_search_planner)/launch/team_robot.launch">
      <arg name="id" value="robot_0"/>
      <arg name="lead" value="true"/>
      <arg name="executor_required" value="$(arg executor_required)"/>
      <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
      <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
      <arg name="models" value="$(arg models)"/> <arg name="config" value="$(arg demo_config)"/>
      <arg name="look_around" value="$(arg look_around)"/> <arg name="output" value="$(arg output)"/>
    </include>
    <include file="$(find object_search_planner)/launch/team_robot.launch">
      <arg name="id" value="robot_1"/>
      <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
      <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
      <arg name="models" value="$(arg models)"/> <arg name="config" value="$(arg demo_config)"/>
      <arg name="look_around" value="$(arg look_around)"/> <arg name="output" value="$(arg output)"/>
    </include>
    <include if="$(eval int(arg('robots')) >= 3)" file="$(find object_search_planner)/launch/team_robot.launch">
      <arg name="id" value="robot_2"/>
      <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
      <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
      <arg name="models" value="$(arg models)"/> <arg name="config" value="$(arg demo_config)"/>
      <arg name="look_around" value="$(arg look_around)"/> <arg name="output" value="$(arg output)"/>
    </include>
    <include if="$(eval int(arg('robots')) >= 4)" file="$(find object_search_planner)/launch/team_robot.launch">
      <arg name="id" value="robot_3"/>
      <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
      <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
      <arg name="models" value="$(arg models)"/> <arg name="config" value="$(arg demo_config)"/>
      <arg name="look_around" value="$(arg look_around)"/> <arg name="output" value="$(arg output)"/>
    </include>
    <include if="$(eval int(arg('robots')) >= 5)" file="$(find object_search_planner)/launch/team_robot.launch">
      <arg name="id" value="robot_4"/>
      <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
      <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
      <arg name="models" value="$(arg models)"/> <arg name="config" value="$(arg demo_config)"/>
      <arg name="look_around" value="$(arg look_around)"/> <arg name="output" value="$(arg output)"/>
    </include>
  </group>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find object_search_planner)/rviz/planner.rviz"/>

  <!-- Last, so that these override the nodes' own parameter files. -->
  <rosparam command="load" file="$(arg demo_config)"/>
  <param name="object_search_sim/time_factor" value="$(arg time_factor)"/>
  <param unless="$(arg single)" name="object_search_sim/camera_rate" value="$(arg team_camera_rate)"/>
</launch>
