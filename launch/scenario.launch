<launch>
  <!-- A saved map and a candidates file published as a SLAM stack and a detector would, with the
       robot's start as a static map -> base_link transform; plus the planner. -->
  <arg name="map_yaml" default="$(find object_search_planner)/data/maps/turtlebot3_office_real/map_office_raw.yaml"/>
  <arg name="candidates_file" default="$(find object_search_planner)/config/candidates/office.yaml"/>
  <arg name="dump_dir" default=""/>
  <arg name="planner" default="true"/>
  <node pkg="object_search_planner" type="object_search_scenario_publisher" name="scenario">
    <param name="map_yaml" value="$(arg map_yaml)"/>
    <param name="candidates_file" value="$(arg candidates_file)"/>
  </node>
  <include if="$(arg planner)" file="$(find object_search_planner)/launch/planner.launch">
    <arg name="dump_dir" value="$(arg dump_dir)"/>
  </include>
</launch>
