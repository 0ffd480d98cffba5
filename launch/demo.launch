<launch>
  <!-- A whole object-search mission with no robot: simulator (map, tf, RGB-D camera, move_base)
       + detector + identifier + planner + executor, on simulated time. The executor prints the
       mission report and writes output_dir/mission.{json,png}; the launch ends with it.
       roslaunch object_search_planner demo.launch budget:=120 world:=/path/to/world.yaml -->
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
  <arg name="demo_config" default="$(find object_search_planner)/config/demo.yaml"/>
  <param name="/use_sim_time" value="true"/>
  <arg name="models" default="[$(find object_search_planner)/config/objects/red_cup.yaml, $(find object_search_planner)/config/objects/green_tin.yaml]"/>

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
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find object_search_planner)/rviz/planner.rviz"/>

  <!-- Last, so that these override the nodes' own parameter files. -->
  <rosparam command="load" file="$(arg demo_config)"/>
  <param name="object_search_sim/time_factor" value="$(arg time_factor)"/>
</launch>
