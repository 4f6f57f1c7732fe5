#include "tentacles_ros/convert.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tentacles/angles.hpp"
#include "tentacles/error.hpp"
#include "tentacles_ros/core.hpp"

namespace tentacles_ros {

namespace t = tentacles;

namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

geometry_msgs::Point point(double x, double y, double z = 0.0) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

std_msgs::ColorRGBA colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

visualization_msgs::Marker deletion(int id, const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = TentacleMarkers::kNamespace;
  m.id = id;
  m.action = visualization_msgs::Marker::DELETE;
  m.pose.orientation.w = 1.0;
  return m;
}

}  // namespace

double yaw_of(const geometry_msgs::Quaternion& q) {
  const double n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!std::isfinite(n) || n < 1e-12)
    throw t::InvalidArgument("quaternion (" + number(q.x) + ", " + number(q.y) + ", " + number(q.z) + ", " +
                             number(q.w) + ") is not a rotation");
  return t::wrap_angle(
      std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z));
}

geometry_msgs::Quaternion quaternion_of(double yaw) {
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(yaw / 2.0);
  q.w = std::cos(yaw / 2.0);
  return q;
}

t::Pose pose_of(const geometry_msgs::Pose& pose) {
  return {pose.position.x, pose.position.y, yaw_of(pose.orientation)};
}

geometry_msgs::Pose pose_msg(const t::Pose& pose) {
  geometry_msgs::Pose p;
  p.position = point(pose.x, pose.y);
  p.orientation = quaternion_of(pose.theta);
  return p;
}

t::OccupancyGrid grid_of(const nav_msgs::OccupancyGrid& message) {
  const int width = static_cast<int>(message.info.width), height = static_cast<int>(message.info.height);
  if (width <= 0 || height <= 0)
    throw t::InvalidArgument("map is " + std::to_string(width) + " x " + std::to_string(height) +
                             " cells: must have at least one");
  const double cells = static_cast<double>(width) * height;
  if (static_cast<double>(message.data.size()) != cells)
    throw t::InvalidArgument("map data has " + std::to_string(message.data.size()) +
                             " cells, width x height = " + std::to_string(width) + " x " +
                             std::to_string(height));
  t::GridInfo info;
  info.width = width;
  info.height = height;
  info.resolution = message.info.resolution;
  try {
    info.origin = pose_of(message.info.origin);
  } catch (const t::InvalidArgument& e) {
    throw t::InvalidArgument(std::string("map origin: ") + e.what());
  }
  t::OccupancyGrid grid(info);
  std::copy(message.data.begin(), message.data.end(), grid.data().begin());
  return grid;
}

nav_msgs::OccupancyGrid grid_msg(const t::OccupancyGrid& grid, const std::string& frame,
                                 const ros::Time& stamp) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.info.map_load_time = stamp;
  m.info.resolution = static_cast<float>(grid.resolution());
  m.info.width = static_cast<std::uint32_t>(grid.width());
  m.info.height = static_cast<std::uint32_t>(grid.height());
  m.info.origin = pose_msg(grid.info().origin);
  m.data = grid.data();
  return m;
}

geometry_msgs::Twist twist_of(const t::VelocityCommand& command) {
  geometry_msgs::Twist t;
  t.linear.x = command.speed;
  t.angular.z = command.yaw_rate;
  return t;
}

t::VelocityCommand command_of(const geometry_msgs::Twist& twist) {
  return {twist.linear.x, twist.angular.z};
}

nav_msgs::Odometry odometry_msg(const t::RobotState& state, const std::string& odom_frame,
                                const std::string& base_frame, const ros::Time& stamp) {
  nav_msgs::Odometry o;
  o.header.frame_id = odom_frame;
  o.header.stamp = stamp;
  o.child_frame_id = base_frame;
  o.pose.pose = pose_msg(state.pose);
  o.twist.twist.linear.x = state.speed;
  o.twist.twist.angular.z = state.yaw_rate;
  return o;
}

nav_msgs::Path path_msg(const std::vector<t::Pose>& poses, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.header.stamp = stamp;
  path.poses.reserve(poses.size());
  for (const t::Pose& p : poses) {
    geometry_msgs::PoseStamped pose;
    pose.header = path.header;
    pose.pose = pose_msg(p);
    path.poses.push_back(pose);
  }
  return path;
}

nav_msgs::Path path_msg(const std::vector<t::TentacleSample>& samples, const std::string& frame,
                        const ros::Time& stamp) {
  std::vector<t::Pose> poses;
  poses.reserve(samples.size());
  for (const t::TentacleSample& s : samples) poses.push_back(s.state.pose);
  return path_msg(poses, frame, stamp);
}

geometry_msgs::PolygonStamped polygon_msg(const std::vector<t::Vec2>& points, const std::string& frame,
                                          const ros::Time& stamp) {
  geometry_msgs::PolygonStamped polygon;
  polygon.header.frame_id = frame;
  polygon.header.stamp = stamp;
  for (const t::Vec2& v : points) {
    geometry_msgs::Point32 p;
    p.x = static_cast<float>(v.x);
    p.y = static_cast<float>(v.y);
    p.z = 0.0f;
    polygon.polygon.points.push_back(p);
  }
  return polygon;
}

visualization_msgs::MarkerArray TentacleMarkers::update(const t::StepResult& step, int points,
                                                        const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray array;
  std::set<int> now;
  for (std::size_t i = 0; i < step.tentacles.size(); ++i) {
    const t::Tentacle& tentacle = step.tentacles[i];
    const t::CandidateVerdict& verdict = step.verdicts[i];
    const bool chosen = step.chosen && *step.chosen == static_cast<int>(i);
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = kNamespace;
    m.id = tentacle.index();
    m.type = visualization_msgs::Marker::LINE_STRIP;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = chosen ? chosen_line_width : line_width;
    if (chosen)
      m.color = colour(0.58f, 0.0f, 0.83f, 1.0f);  // purple
    else if (verdict.checked && !verdict.feasible)
      m.color = colour(0.9f, 0.1f, 0.1f, 0.6f);  // red
    else
      m.color = colour(0.1f, 0.75f, 0.2f, 0.8f);  // green
    const double z = chosen ? 0.02 : 0.01;        // the chosen one on top
    const double spacing = std::max(verdict.checked_length / (std::max(points, 2) - 1), 1e-9);
    for (const t::TentacleSample& s :
         tentacle.sample(spacing, verdict.checked_length, t::SampleSpacing::even))
      m.points.push_back(point(s.state.pose.x, s.state.pose.y, z));
    now.insert(m.id);
    array.markers.push_back(std::move(m));
  }
  for (int id : published_)
    if (!now.count(id)) array.markers.push_back(deletion(id, frame, stamp));
  published_ = std::move(now);
  return array;
}

visualization_msgs::MarkerArray TentacleMarkers::clear(const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray array;
  for (int id : published_) array.markers.push_back(deletion(id, frame, stamp));
  published_.clear();
  return array;
}

sensor_msgs::LaserScan laser_scan_msg(const t::RangeScan& scan, const std::string& frame,
                                      const ros::Time& stamp, double scan_time) {
  sensor_msgs::LaserScan m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.angle_min = static_cast<float>(scan.angle_min);
  m.angle_increment = static_cast<float>(scan.angle_increment);
  const double beams = static_cast<double>(scan.ranges.empty() ? 0 : scan.ranges.size() - 1);
  m.angle_max = static_cast<float>(scan.angle_min + beams * scan.angle_increment);
  m.time_increment = 0.0f;  // every beam at once, as simulate_scan casts them
  m.scan_time = static_cast<float>(scan_time);
  m.range_min = static_cast<float>(scan.range_min);
  m.range_max = static_cast<float>(scan.range_max);
  m.ranges = scan.ranges;
  return m;
}

visualization_msgs::MarkerArray crowd_markers(const std::vector<t::Shape>& people,
                                              const std::vector<t::Shape>& unmapped, const std::string& frame,
                                              const ros::Time& stamp) {
  visualization_msgs::MarkerArray array;
  const auto add = [&](const t::Shape& shape, const char* ns, int id, double height, std_msgs::ColorRGBA c) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = ns;
    m.id = id;
    m.action = visualization_msgs::Marker::ADD;
    m.color = c;
    m.scale.z = height;
    if (const auto* circle = std::get_if<t::Circle>(&shape)) {
      m.type = visualization_msgs::Marker::CYLINDER;
      m.pose.position = point(circle->centre.x, circle->centre.y, 0.5 * height);
      m.pose.orientation.w = 1.0;
      m.scale.x = m.scale.y = 2.0 * circle->radius;
    } else {
      const auto& box = std::get<t::Rectangle>(shape);
      m.type = visualization_msgs::Marker::CUBE;
      m.pose.position = point(box.centre.x, box.centre.y, 0.5 * height);
      m.pose.orientation = quaternion_of(box.yaw);
      m.scale.x = box.length;
      m.scale.y = box.width;
    }
    array.markers.push_back(m);
  };
  for (std::size_t i = 0; i < people.size(); ++i)
    add(people[i], "pedestrians", static_cast<int>(i), 1.7, colour(1.0f, 0.55f, 0.0f, 0.9f));  // orange
  for (std::size_t i = 0; i < unmapped.size(); ++i)
    add(unmapped[i], "unmapped", static_cast<int>(i), 0.8, colour(0.2f, 0.4f, 1.0f, 0.6f));  // blue
  return array;
}

}  // namespace tentacles_ros
