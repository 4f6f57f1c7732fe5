<?xml version="1.0"?>
<!-- The corridor of scenarios/corridor.yaml, simulated: tentacles_sim plays Norma on the map_server map
     ros/maps/corridor.yaml and tentacles_planner drives it. roslaunch starts a master when none runs.

       source build/ros/devel/setup.sh
       roslaunch tentacles_ros corridor.launch                      # mode:=thesis to plan once and follow
       rostopic pub -1 /move_base_simple/goal geometry_msgs/PoseStamped \
         '{header: {frame_id: map}, pose: {position: {x: 9.0, y: 7.0}, orientation: {w: 1.0}}}'

     Rviz (not installed here): rviz -d $(rospack find tentacles_ros)/rviz/tentacles.rviz -->
<launch>
  <arg name="mode" default="receding_horizon"/>          <!-- receding_horizon | thesis -->
  <arg name="map_file" default="$(find tentacles_ros)/maps/corridor.yaml"/>
  <arg name="config" default="$(find tentacles_ros)/config/norma_corridor.yaml"/>
  <arg name="robot_model" default="thesis"/>             <!-- thesis | realistic -->
  <arg name="command_latency" default="0.0"/>                    <!-- realistic only [s] -->
  <arg name="motor_time_constant" default="0.0"/>                  <!-- realistic only [s] -->
  <arg name="wheel_acceleration_limit" default="0.0"/>                <!-- realistic only [m/s^2], 0: none -->
  <arg name="wheel_speed_noise" default="0.0"/>                <!-- realistic only [m/s] -->
  <arg name="noise_seed" default="1"/>
  <arg name="start_x" default="1.0"/>
  <arg name="start_y" default="2.0"/>
  <arg name="start_theta" default="0.0"/>
  <arg name="odom_timeout" default="0.5"/>
  <arg name="output" default="screen"/>
  <!-- The frame of the odometry; "map" takes the planner's pose from the odometry instead of tf. -->
  <arg name="odom_frame" default="odom"/>
  <!-- Where the planner listens, when something (a filter, the tests' fault injector) sits in between. -->
  <arg name="planner_odom" default="odom"/>
  <arg name="planner_map" default="map"/>
  <arg name="planner_scan" default="scan"/>
  <!-- > 0: tentacles_sim is the clock (/clock, /use_sim_time) and simulated time runs this many times faster. -->
  <arg name="time_scale" default="0"/>
  <!-- A further parameter file for the planner, loaded last (its values win); empty: none. -->
  <arg name="extra_config" default=""/>
  <!-- Issue 14 point 4: record:=true records every topic of the run with rosbag into `bag` (a relative path is
       in ROS_HOME, ~/.ros by default); the bag is closed when roslaunch ends (Ctrl-C). -->
  <arg name="record" default="false"/>
  <arg name="bag" default="tentacles.bag"/>
  <!-- Issue 14 point 5: a simulated laser (scan_rate > 0 [Hz]: sensor_msgs/LaserScan on scan, frame laser at
       the axle midpoint) and what the map does not hold: unmapped_boxes [[x0, y0, x1, y1], ...] [m], and a
       seeded crowd (people, unmapped, crowd_seed) about crowd_route [[x, y], ...]; the planner sees them only
       through the scan. -->
  <arg name="scan_rate" default="0"/>
  <arg name="unmapped_boxes" default="[]"/>
  <arg name="people" default="0"/>
  <arg name="unmapped" default="0"/>
  <arg name="crowd_seed" default="1"/>
  <arg name="crowd_route" default="[[1.0, 2.0], [9.0, 7.0]]"/>

  <param name="/use_sim_time" value="true" if="$(eval float(arg('time_scale')) > 0)"/>

  <node pkg="tentacles_ros" type="tentacles_sim" name="tentacles_sim" output="$(arg output)" required="true">
    <param name="map_file" value="$(arg map_file)"/>
    <param name="robot" value="norma"/>
    <param name="robot_model" value="$(arg robot_model)"/>
    <param name="rotational_acceleration" value="0.2"/>
    <param name="command_latency" value="$(arg command_latency)"/>
    <param name="motor_time_constant" value="$(arg motor_time_constant)"/>
    <param name="wheel_acceleration_limit" value="$(arg wheel_acceleration_limit)"/>
    <param name="wheel_speed_noise" value="$(arg wheel_speed_noise)"/>
    <param name="noise_seed" value="$(arg noise_seed)"/>
    <param name="start_x" value="$(arg start_x)"/>
    <param name="start_y" value="$(arg start_y)"/>
    <param name="start_theta" value="$(arg start_theta)"/>
    <param name="rate" value="50.0"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="time_scale" value="$(arg time_scale)"/>
    <param name="scan_rate" value="$(arg scan_rate)"/>
    <rosparam param="unmapped_boxes" subst_value="true">$(arg unmapped_boxes)</rosparam>
    <param name="people" value="$(arg people)"/>
    <param name="unmapped" value="$(arg unmapped)"/>
    <param name="crowd_seed" value="$(arg crowd_seed)"/>
    <rosparam param="crowd_route" subst_value="true">$(arg crowd_route)</rosparam>
  </node>

  <node pkg="tentacles_ros" type="tentacles_planner" name="tentacles_planner" output="$(arg output)"
        required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="control_rate" value="30.0"/>
    <param name="replan_rate" value="10.0"/>
    <param name="odom_timeout" value="$(arg odom_timeout)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <rosparam command="load" file="$(arg extra_config)" if="$(eval arg('extra_config') != '')"/>
    <remap from="odom" to="$(arg planner_odom)"/>
    <remap from="map" to="$(arg planner_map)"/>
    <remap from="scan" to="$(arg planner_scan)"/>
  </node>

  <node pkg="rosbag" type="record" name="record" args="--all --output-name=$(arg bag)" if="$(arg record)"/>
</launch>
