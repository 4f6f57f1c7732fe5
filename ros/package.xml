<?xml version="1.0"?>
<!-- Lets roslaunch and rospack find this directory as the package tentacles_ros (no catkin workspace needed):
     the build writes the nodes to build/ros/devel/lib/tentacles_ros/ and build/ros/devel/setup.sh points
     ROS_PACKAGE_PATH here and CMAKE_PREFIX_PATH there. -->
<package format="2">
  <name>tentacles_ros</name>
  <version>0.1.0</version>
  <description>ROS 1 nodes for the tentacles modified-tentacles planner: tentacles_planner and tentacles_sim</description>
  <maintainer email="maintainers@tentacles.invalid">tentacles maintainers</maintainer>
  <license>unspecified (the repository declares none)</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>sensor_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
