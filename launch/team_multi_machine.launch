<launch>
  <!-- A team (issue 24) over several machines: the planner and the fusion node on a server,
       each robot's executor, detector and identifier on that robot (only candidates, results,
       plans and service calls cross the network; images stay on the robot). The addresses
       default to localhost, where roslaunch starts everything itself (no ssh): the same launch,
       one machine, separate namespaces. For real machines every host must reach the master
       (ROS_MASTER_URI) and every other host by name (ROS_HOSTNAME or ROS_IP), be reachable by ssh
       without a password (key in ~/.ssh/known_hosts), and have this package built at the same
       path or an env_loader that sources its workspace (catkin's devel/env.sh is one).
       roslaunch object_search_planner team_multi_machine.launch robots:=2 \
         server:=planner-pc robot_0:=tb3-0 robot_1:=tb3-1 env_loader:=/home/robot/ws/devel/env.sh
       With sim:=true (default) the simulator stands in for the robots' drivers, on the server. -->
  <arg name="robots" default="2" doc="2 to 5: robot_0 .. robot_{robots-1}"/>
  <arg name="server" default="localhost" doc="address of the planner's machine"/>
  <arg name="robot_0" default="localhost"/>
  <arg name="robot_1" default="localhost"/>
  <arg name="robot_2" default="localhost"/>
  <arg name="robot_3" default="localhost"/>
  <arg name="robot_4" default="localhost"/>
  <arg name="env_loader" default="$(optenv OSP_ENV_LOADER)" doc="script sourcing the workspace on the remote hosts"/>
  <arg name="user" default="" doc="ssh user on the remote hosts ('': ssh's default)"/>
  <arg name="sim" default="true" doc="simulate the robots (on the server); false: their drivers run"/>
  <arg name="world" default="$(find object_search_planner)/config/worlds/office.yaml"/>
  <arg name="budget" default="150"/>
  <arg name="output_dir" default=""/>
  <arg name="time_factor" default="4.0"/>
  <arg name="camera_rate" default="2.0" doc="[Hz] per robot, simulated time (sim:=true)"/>
  <arg name="solver" default="auto"/>
  <arg name="output" default="log"/>
  <arg name="executors" default="true" doc="false: perception only (tests)"/>
  <arg name="config" default="$(find object_search_planner)/config/demo.yaml"/>
  <arg if="$(eval not 2 &lt;= int(arg('robots')) &lt;= 5)" name="robots_must_be_2_to_5" value="$(arg robots_must_be_2_to_5)"/>
  <arg name="team" value="$(eval '[' + ', '.join(['robot_0', 'robot_1', 'robot_2', 'robot_3', 'robot_4'][:int(arg('robots'))]) + ']')"/>
  <param name="/use_sim_time" value="$(arg sim)"/>

  <machine name="server" address="$(arg server)" env-loader="$(arg env_loader)" user="$(arg user)"/>
  <machine name="robot_0" address="$(arg robot_0)" env-loader="$(arg env_loader)" user="$(arg user)"/>
  <machine name="robot_1" address="$(arg robot_1)" env-loader="$(arg env_loader)" user="$(arg user)"/>
  <machine name="robot_2" address="$(arg robot_2)" env-loader="$(arg env_loader)" user="$(arg user)"/>
  <machine name="robot_3" address="$(arg robot_3)" env-loader="$(arg env_loader)" user="$(arg user)"/>
  <machine name="robot_4" address="$(arg robot_4)" env-loader="$(arg env_loader)" user="$(arg user)"/>

  <node if="$(arg sim)" pkg="object_search_planner" type="object_search_sim_node" name="object_search_sim"
        machine="server" output="$(arg output)" required="true">
    <param name="world_file" value="$(arg world)"/>
    <rosparam param="robots" subst_value="true">$(arg team)</rosparam>
  </node>

  <include file="$(find object_search_planner)/launch/team_planner.launch">
    <arg name="team_robots" value="$(arg team)"/>
    <arg name="solver" value="$(arg solver)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="machine" value="server"/>
    <arg name="config" value="$(arg config)"/>
  </include>

  <include file="$(find object_search_planner)/launch/team_robot.launch">
    <arg name="id" value="robot_0"/>
    <arg name="lead" value="true"/>
    <arg name="machine" value="robot_0"/>
    <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
    <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
    <arg name="config" value="$(arg config)"/> <arg name="output" value="$(arg output)"/>
    <arg name="executor" value="$(arg executors)"/>
  </include>
  <include file="$(find object_search_planner)/launch/team_robot.launch">
    <arg name="id" value="robot_1"/>
    <arg name="machine" value="robot_1"/>
    <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
    <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
    <arg name="config" value="$(arg config)"/> <arg name="output" value="$(arg output)"/>
    <arg name="executor" value="$(arg executors)"/>
  </include>
  <include if="$(eval int(arg('robots')) >= 3)" file="$(find object_search_planner)/launch/team_robot.launch">
    <arg name="id" value="robot_2"/>
    <arg name="machine" value="robot_2"/>
    <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
    <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
    <arg name="config" value="$(arg config)"/> <arg name="output" value="$(arg output)"/>
    <arg name="executor" value="$(arg executors)"/>
  </include>
  <include if="$(eval int(arg('robots')) >= 4)" file="$(find object_search_planner)/launch/team_robot.launch">
    <arg name="id" value="robot_3"/>
    <arg name="machine" value="robot_3"/>
    <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
    <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
    <arg name="config" value="$(arg config)"/> <arg name="output" value="$(arg output)"/>
    <arg name="executor" value="$(arg executors)"/>
  </include>
  <include if="$(eval int(arg('robots')) >= 5)" file="$(find object_search_planner)/launch/team_robot.launch">
    <arg name="id" value="robot_4"/>
    <arg name="machine" value="robot_4"/>
    <arg name="team_robots" value="$(arg team)"/> <arg name="budget" value="$(arg budget)"/>
    <arg name="output_dir" value="$(arg output_dir)"/> <arg name="world" value="$(arg world)"/>
    <arg name="config" value="$(arg config)"/> <arg name="output" value="$(arg output)"/>
    <arg name="executor" value="$(arg executors)"/>
  </include>

  <!-- After team_planner's config load: the team's per-robot camera rate and the time factor. -->
  <param if="$(arg sim)" name="object_search_sim/time_factor" value="$(arg time_factor)"/>
  <param if="$(arg sim)" name="object_search_sim/camera_rate" value="$(arg camera_rate)"/>
</launch>
