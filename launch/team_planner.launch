<launch>
  <!-- The planner side of a team (issue 24), on one machine for every robot: the planner node
       (/object_search_planner: ~plan_team, per robot ~<id>/plan and ~<id>/plan_path; each robot's
       pose from tf map -> <id>/base_link) and the fusion node, which merges every robot's
       /<id>/candidates into the one /candidates the planner and the identifiers read.
       roslaunch object_search_planner team_planner.launch team_robots:="[robot_0, robot_1]" -->
  <arg name="team_robots" default="[robot_0, robot_1]" doc="every robot of the team"/>
  <!-- /<id>/candidates of every robot in team_robots (a list comprehension: only its first
       iterable sees the launch args) -->
  <arg name="candidate_inputs"
       default="$(eval '[' + ', '.join(['/' + r.strip() + '/candidates' for r in arg('team_robots').strip('[] ').split(',')]) + ']')"/>
  <arg name="solver" default="auto"/>
  <arg name="output" default="log"/>
  <arg name="planner_respawn" default="false"/>
  <arg name="machine" default="" doc="a machine declared by the including launch file ('' = this one)"/>
  <arg name="merge_radius" default="0.4" doc="[m] two robots' candidates of one label this close are one"/>
  <arg name="config" default="$(find object_search_planner)/config/demo.yaml" doc="loaded last (global sections)"/>

  <node pkg="object_search_planner" type="object_search_planner_node" name="object_search_planner" machine="$(arg machine)"
        output="$(arg output)" respawn="$(arg planner_respawn)" respawn_delay="1">
    <rosparam command="load" file="$(find object_search_planner)/config/planner.yaml"/>
    <param name="solver" value="$(arg solver)"/>
  </node>

  <node pkg="object_search_planner" type="object_search_fusion_node" name="object_search_fusion" machine="$(arg machine)"
        output="$(arg output)">
    <rosparam param="inputs" subst_value="true">$(arg candidate_inputs)</rosparam>
    <param name="merge_radius" value="$(arg merge_radius)"/>
  </node>

  <!-- Last, so that its object_search_planner section overrides planner.yaml (as in demo.launch). -->
  <rosparam command="load" file="$(arg config)"/>
</launch>
