<?xml version="1.0"?>
<!-- tentacles_planner on a real robot: the planner only. Your base driver provides odometry and takes cmd_vel, a
     map server or SLAM provides the map, and localisation (amcl, ...) the tf map -> odom; ros/README.md says what
     to set first. Remap the topics to your robot's names, e.g.

       roslaunch tentacles_ros robot.launch cmd_vel:=/base/cmd_vel odom:=/base/odom config:=/path/to/chair.yaml -->
<launch>
  <arg name="mode" default="receding_horizon"/>          <!-- receding_horizon | thesis -->
  <arg name="config" default="$(find tentacles_ros)/config/norma_corridor.yaml"/>
  <arg name="cmd_vel" default="cmd_vel"/>                <!-- geometry_msgs/Twist out -->
  <arg name="odom" default="odom"/>                      <!-- nav_msgs/Odometry in (the yaw rate, and staleness) -->
  <arg name="map" default="map"/>                        <!-- nav_msgs/OccupancyGrid in, latched -->
  <arg name="goal" default="/move_base_simple/goal"/>    <!-- geometry_msgs/PoseStamped in (Rviz's 2D Nav Goal) -->
  <arg name="map_frame" default="map"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="odom_timeout" default="0.5"/>               <!-- [s]: older odometry stops the robot -->
  <arg name="transform_timeout" default="1.0"/>          <!-- [s]: an older pose from tf stops it; 0: any age -->
  <arg name="unknown_is_free" default="false"/>
  <!-- Issue 14 point 4: record:=true records every topic with rosbag into `bag` (relative: in ROS_HOME). -->
  <arg name="record" default="false"/>
  <arg name="bag" default="tentacles.bag"/>

  <node pkg="tentacles_ros" type="tentacles_planner" name="tentacles_planner" output="screen" required="true">
    <remap from="cmd_vel" to="$(arg cmd_vel)"/>
    <remap from="odom" to="$(arg odom)"/>
    <remap from="map" to="$(arg map)"/>
    <remap from="/move_base_simple/goal" to="$(arg goal)"/>
    <rosparam command="load" file="$(arg config)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="odom_timeout" value="$(arg odom_timeout)"/>
    <param name="transform_timeout" value="$(arg transform_timeout)"/>
    <param name="unknown_is_free" value="$(arg unknown_is_free)"/>
  </node>

  <node pkg="rosbag" type="record" name="record" args="--all --output-name=$(arg bag)" if="$(arg record)"/>
</launch>
