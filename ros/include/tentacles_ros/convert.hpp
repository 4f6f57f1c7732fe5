#pragma once

// Messages <-> the library's types (C++17, like the message headers). Pure functions and one small marker
// book-keeper, tested without a ROS master in ros/test/test_convert.cpp.

#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>

#include <set>
#include <string>
#include <vector>

#include "tentacles/geometry.hpp"
#include "tentacles/grid.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/range_scan.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/state.hpp"

namespace tentacles_ros {

/// The yaw of a quaternion (its rotation about z), in (-pi, pi]; scale-invariant. Throws InvalidArgument for
/// a quaternion that is not finite or has zero length.
double yaw_of(const geometry_msgs::Quaternion& q);
geometry_msgs::Quaternion quaternion_of(double yaw);

tentacles::Pose pose_of(const geometry_msgs::Pose& pose);
geometry_msgs::Pose pose_msg(const tentacles::Pose& pose);

/// The grid's cells, resolution and origin (yaw included). Throws InvalidArgument for a grid without cells,
/// cells that are not width x height, a resolution or origin that tentacles::OccupancyGrid refuses, and an
/// origin whose orientation is no rotation.
tentacles::OccupancyGrid grid_of(const nav_msgs::OccupancyGrid& message);
nav_msgs::OccupancyGrid grid_msg(const tentacles::OccupancyGrid& grid, const std::string& frame,
                                 const ros::Time& stamp);

geometry_msgs::Twist twist_of(const tentacles::VelocityCommand& command);
tentacles::VelocityCommand command_of(const geometry_msgs::Twist& twist);

/// Odometry of the simulated robot: the pose in `odom_frame`, the twist in `base_frame` (v along x, the yaw
/// rate about z).
nav_msgs::Odometry odometry_msg(const tentacles::RobotState& state, const std::string& odom_frame,
                                const std::string& base_frame, const ros::Time& stamp);

nav_msgs::Path path_msg(const std::vector<tentacles::Pose>& poses, const std::string& frame,
                        const ros::Time& stamp);
/// The samples' poses (Tentacle::sample's).
nav_msgs::Path path_msg(const std::vector<tentacles::TentacleSample>& samples, const std::string& frame,
                        const ros::Time& stamp);

geometry_msgs::PolygonStamped polygon_msg(const std::vector<tentacles::Vec2>& points,
                                          const std::string& frame, const ros::Time& stamp);

/// Issue 14 point 4: a scan as sensor_msgs/LaserScan in the laser's frame: its angles and ranges as they are
/// (angle_max = angle_min + (n - 1) angle_increment), scan_time the period between scans [s].
sensor_msgs::LaserScan laser_scan_msg(const tentacles::RangeScan& scan, const std::string& frame,
                                      const ros::Time& stamp, double scan_time);

/// Issue 14 point 4: the simulator's truth for Rviz: each pedestrian a CYLINDER (namespace "pedestrians", its
/// index as id, 1.7 m tall) and each unmapped obstacle a CYLINDER or CUBE (namespace "unmapped").
visualization_msgs::MarkerArray crowd_markers(const std::vector<tentacles::Shape>& people,
                                              const std::vector<tentacles::Shape>& unmapped,
                                              const std::string& frame, const ros::Time& stamp);

/// The candidates of one planning step as LINE_STRIP markers in the namespace "tentacles", as the thesis's
/// Fig. 7.2 shows them: eliminated red, feasible green, the chosen one purple and wider, each the part that
/// counts (its checked length) over `points` vertices (at least 2), its id the tentacle's index. It remembers
/// the ids it published last, so that each update deletes the markers that did not come again.
class TentacleMarkers {
 public:
  static constexpr const char* kNamespace = "tentacles";
  double line_width = 0.01;         // [m]
  double chosen_line_width = 0.04;  // [m]

  visualization_msgs::MarkerArray update(const tentacles::StepResult& step, int points,
                                         const std::string& frame, const ros::Time& stamp);
  /// Deletes every marker published so far.
  visualization_msgs::MarkerArray clear(const std::string& frame, const ros::Time& stamp);

 private:
  std::set<int> published_;
};

}  // namespace tentacles_ros
