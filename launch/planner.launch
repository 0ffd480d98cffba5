<launch>
  <!-- The planner next to a SLAM stack: it subscribes to the map and candidates topics and reads
       map_frame -> base_frame from tf2. Call: rosservice call /object_search_planner/plan_search "{time_budget: 300}" -->
  <arg name="config" default="$(find object_search_planner)/config/planner.yaml"/>
  <arg name="map_topic" default="/map"/>
  <arg name="candidates_topic" default="/candidates"/>
  <arg name="observation_topic" default="/observation_results"/>
  <arg name="cloud_topic" default="/object_search_planner/cloud"/>
  <!-- "" keeps the config file's value (its defaults: map, base_link, no dump, auto) -->
  <arg name="map_frame" default=""/>
  <arg name="base_frame" default=""/>
  <arg name="dump_dir" default="" doc="write problem YAML + plan JSON of every plan here"/>
  <arg name="solver" default=""/>
  <arg name="start_from_tf" default="" doc="false: the start is ~start (or the map origin)"/>
  <arg name="planning_timeout" default="" doc="[s] wall-clock limit of a whole call (waiting, building, solving, publishing)"/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false"/>

  <node pkg="object_search_planner" type="object_search_planner_node" name="object_search_planner" output="$(arg output)"
        respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param if="$(eval arg('map_frame') != '')" name="map_frame" value="$(arg map_frame)"/>
    <param if="$(eval arg('base_frame') != '')" name="base_frame" value="$(arg base_frame)"/>
    <param if="$(eval arg('dump_dir') != '')" name="dump_dir" value="$(arg dump_dir)"/>
    <param if="$(eval arg('solver') != '')" name="solver" value="$(arg solver)"/>
    <param if="$(eval arg('start_from_tf') != '')" name="start_from_tf" value="$(arg start_from_tf)"/>
    <param if="$(eval arg('planning_timeout') != '')" name="planning_timeout" value="$(arg planning_timeout)"/>
    <remap from="map" to="$(arg map_topic)"/>
    <remap from="candidates" to="$(arg candidates_topic)"/>
    <remap from="observation_results" to="$(arg observation_topic)"/>
    <remap from="cloud" to="$(arg cloud_topic)"/>
  </node>
</launch>
