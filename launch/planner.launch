<launch>
  <!-- The planner next to a SLAM stack: it subscribes to the map and candidates topics and reads
       map_frame -> base_frame from tf2. Call: rosservice call /object_search_planner/plan_search "{time_budget: 300}" -->
  <arg name="config" default="$(find object_search_planner)/config/planner.yaml"/>
  <arg name="map_topic" default="/map"/>
  <arg name="candidates_topic" default="/candidates"/>
  <arg name="observation_topic" default="/observation_results"/>
  <arg name="cloud_topic" default="/object_search_planner/cloud"/>
  <arg name="map_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="dump_dir" default=""/>
  <arg name="solver" default="auto"/>
  <!-- "" keeps the config file's value -->
  <arg name="start_from_tf" default="" doc="false: the start is ~start (or the map origin)"/>
  <arg name="planning_timeout" default="" doc="[s] wall-clock limit of a whole call (waiting, building, solving, publishing)"/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false"/>

  <node pkg="object_search_planner" type="object_search_planner_node" name="object_search_planner" output="$(arg output)"
        respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="dump_dir" value="$(arg dump_dir)"/>
    <param name="solver" value="$(arg solver)"/>
    <param if="$(eval arg('start_from_tf') != '')" name="start_from_tf" value="$(arg start_from_tf)"/>
    <param if="$(eval arg('planning_timeout') != '')" name="planning_timeout" value="$(arg planning_timeout)"/>
    <remap from="map" to="$(arg map_topic)"/>
    <remap from="candidates" to="$(arg candidates_topic)"/>
    <remap from="observation_results" to="$(arg observation_topic)"/>
    <remap from="cloud" to="$(arg cloud_topic)"/>
  </node>
</launch>
