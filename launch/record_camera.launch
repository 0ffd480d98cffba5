<launch>
  <!-- scripts/record_test_bags: the simulator at 320x240 without noise while the executor turns
       the robot once on the spot at the world's start (~plan false); ends with the executor. -->
  <arg name="world" default="$(find object_search_planner)/config/worlds/office.yaml"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="object_search_planner" type="object_search_sim_node" name="object_search_sim" required="true">
    <param name="world_file" value="$(arg world)"/>
    <param name="time_factor" value="2.0"/>
    <param name="camera_rate" value="4.0"/>
    <param name="camera/width" value="320"/>
    <param name="camera/height" value="240"/>
    <param name="camera/noise" value="0.0"/>
    <param name="camera/depth_noise" value="0.0"/>
    <param name="angular_speed" value="0.8"/>
  </node>
  <node pkg="object_search_planner" type="object_search_executor_node" name="object_search_executor" required="true" output="screen">
    <param name="plan" value="false"/>
    <param name="look_around_steps" value="6"/>
    <param name="settle_time" value="1.0"/>
  </node>
</launch>
