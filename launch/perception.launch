<launch>
  <!-- Colour-histogram detector (camera -> /candidates in map_frame) and SIFT identifier
       (-> /observation_results) next to the planner. Remap the camera topics to your driver's. -->
  <arg name="image" default="/camera/rgb/image_raw"/>
  <arg name="depth" default="/camera/depth/image_raw"/>
  <arg name="camera_info" default="/camera/rgb/camera_info"/>
  <arg name="map_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <node pkg="object_search_planner" type="object_search_detector_node" name="object_search_detector" output="screen">
    <rosparam param="object_files" subst_value="true">[$(find object_search_planner)/config/objects/red_cup.yaml, $(find object_search_planner)/config/objects/box.yaml]</rosparam>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="fusion_radius" value="0.3"/>
    <param name="min_hits" value="3"/>
    <remap from="image" to="$(arg image)"/>
    <remap from="depth" to="$(arg depth)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
  </node>
  <node pkg="object_search_planner" type="object_search_identifier_node" name="object_search_identifier" output="screen">
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="arrival_tolerance" value="0.3"/>
    <remap from="image" to="$(arg image)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <remap from="plan" to="/object_search_planner/plan"/>
  </node>
</launch>
