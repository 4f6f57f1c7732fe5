#include "tentacles_ros/inputs.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "tentacles/angles.hpp"
#include "tentacles/error.hpp"
#include "tentacles_ros/convert.hpp"
#include "tentacles_ros/params.hpp"

namespace tentacles_ros {

namespace {

std::string must(const std::string& field, double value, const std::string& rule) {
  return field + " = " + number(value) + ": must be " + rule;
}

/// "" when every value is finite, else the first that is not, named.
template <std::size_t N>
std::string first_non_finite(const std::string& prefix, const char* const (&names)[N],
                             const double (&values)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    if (!std::isfinite(values[i])) return must(prefix + names[i], values[i], "finite");
  return "";
}

std::string check_position(const std::string& field, const geometry_msgs::Point& p) {
  if (auto why = first_non_finite(field + ".", {"x", "y", "z"}, {p.x, p.y, p.z}); !why.empty()) return why;
  const std::string range = "within " + number(kMaxCoordinate) + " m of the origin";
  if (std::abs(p.x) > kMaxCoordinate) return must(field + ".x", p.x, range);
  if (std::abs(p.y) > kMaxCoordinate) return must(field + ".y", p.y, range);
  return "";
}

std::string check_quaternion(const std::string& field, const geometry_msgs::Quaternion& q) {
  if (auto why = first_non_finite(field + ".", {"x", "y", "z", "w"}, {q.x, q.y, q.z, q.w}); !why.empty())
    return why;
  const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!(std::abs(norm2 - 1.0) <= kQuaternionTolerance))
    return field + " = (" + number(q.x) + ", " + number(q.y) + ", " + number(q.z) + ", " + number(q.w) +
           "): must be a unit quaternion (|q|^2 = " + number(norm2) + ", tolerance " +
           number(kQuaternionTolerance) + ")";
  return "";
}

double seconds(const ros::Time& t) {
  return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nsec);
}

/// The stamp of a measurement: set, nsec < 1e9, at most kMaxStampLead ahead of now and, when `max_age` > 0,
/// at most that old. "" or why not.
std::string check_stamp(const std::string& field, const ros::Time& stamp, double now, double max_age,
                        const std::string& age_rule) {
  if (stamp.sec == 0 && stamp.nsec == 0) return field + " = 0: must be the time of the measurement";
  if (stamp.nsec >= 1000000000u) return must(field + ".nsec", stamp.nsec, "< 1e9");
  const double t = seconds(stamp);
  if (t > now + kMaxStampLead)
    return must(
        field, t,
        "at most " + number(kMaxStampLead) + " s after now (" + number(now) + " s): the clocks disagree");
  if (max_age > 0.0 && t < now - max_age)
    return must(
        field, t,
        "at most " + number(max_age) + " s " + age_rule + " before now (" + number(now) + " s): stale");
  return "";
}

/// header.frame_id empty or the frame a parameter names. "" or why not.
std::string check_frame(const std::string& frame, const char* parameter, const std::string& expected) {
  if (frame.empty() || frame == expected) return "";
  return "header.frame_id = \"" + frame + "\": must be " + parameter + ", \"" + expected + "\"";
}

}  // namespace

Checked<ScanInput> check_scan(const sensor_msgs::LaserScan& m, double now, double max_age) {
  using Result = Checked<ScanInput>;
  if (m.header.frame_id.empty()) return Result::refuse("header.frame_id = \"\": must name the laser's frame");
  if (auto why = check_stamp("header.stamp", m.header.stamp, now, max_age, "(~scan_timeout)"); !why.empty())
    return Result::refuse(why);
  if (auto why = first_non_finite("", {"angle_min", "angle_max", "angle_increment", "range_min", "range_max"},
                                  {m.angle_min, m.angle_max, m.angle_increment, m.range_min, m.range_max});
      !why.empty())
    return Result::refuse(why);
  if (m.angle_increment == 0.0f) return Result::refuse("angle_increment = 0: must not be 0");
  if (m.ranges.empty()) return Result::refuse("ranges: empty: must hold a range per beam");
  const double span = static_cast<double>(m.angle_max) - m.angle_min;
  const double beams = span / m.angle_increment + 1.0;  // angle_max the last beam
  const double count = static_cast<double>(m.ranges.size());
  if (!(beams > 0.0 && count >= beams - 1.01 && count <= beams + 1.01))
    return Result::refuse("ranges: " + std::to_string(m.ranges.size()) + " beams: must be the " +
                          number(std::round(beams)) + " that angle_min = " + number(m.angle_min) +
                          ", angle_max = " + number(m.angle_max) +
                          " and angle_increment = " + number(m.angle_increment) + " give");
  if (!(std::abs((count - 1.0) * m.angle_increment) <= 2.0 * M_PI + 1e-3))
    return Result::refuse(
        must("angle_increment", m.angle_increment,
             "such that the " + std::to_string(m.ranges.size()) + " beams span at most one turn"));
  if (!(m.range_min >= 0.0f)) return Result::refuse(must("range_min", m.range_min, ">= 0 m"));
  if (!(m.range_max > m.range_min))
    return Result::refuse(must("range_max", m.range_max, "above range_min = " + number(m.range_min) + " m"));
  ScanInput in;
  in.frame = m.header.frame_id;
  in.stamp = seconds(m.header.stamp);
  in.angle_min = m.angle_min;
  in.angle_increment = m.angle_increment;
  in.range_min = m.range_min;
  in.range_max = m.range_max;
  in.ranges = m.ranges;
  return Result::accept(std::move(in));
}

tentacles::RangeScan range_scan(const ScanInput& in, const tentacles::Pose& sensor) {
  tentacles::RangeScan scan;
  scan.sensor = sensor;
  scan.time = in.stamp;
  scan.angle_min = in.angle_min;
  scan.angle_increment = in.angle_increment;
  scan.range_min = in.range_min;
  scan.range_max = in.range_max;
  scan.ranges = in.ranges;
  tentacles::validate(scan);
  return scan;
}

Checked<OdometryInput> check_odometry(const nav_msgs::Odometry& m, const InputLimits& limits,
                                      const std::string& odom_frame, double now) {
  using Result = Checked<OdometryInput>;
  if (auto why = check_frame(m.header.frame_id, "~odom_frame", odom_frame); !why.empty())
    return Result::refuse(why);
  if (auto why = check_position("pose.pose.position", m.pose.pose.position); !why.empty())
    return Result::refuse(why);
  if (auto why = check_quaternion("pose.pose.orientation", m.pose.pose.orientation); !why.empty())
    return Result::refuse(why);
  const geometry_msgs::Vector3 &v = m.twist.twist.linear, &w = m.twist.twist.angular;
  if (auto why = first_non_finite("twist.twist.linear.", {"x", "y", "z"}, {v.x, v.y, v.z}); !why.empty())
    return Result::refuse(why);
  if (auto why = first_non_finite("twist.twist.angular.", {"x", "y", "z"}, {w.x, w.y, w.z}); !why.empty())
    return Result::refuse(why);
  if (!(std::abs(v.x) <= limits.max_speed))
    return Result::refuse(
        must("twist.twist.linear.x", v.x,
             "in [-" + number(limits.max_speed) + ", " + number(limits.max_speed) + "] m/s (~max_speed)"));
  if (!(std::abs(w.z) <= limits.max_yaw_rate))
    return Result::refuse(must("twist.twist.angular.z", w.z,
                               "in [-" + number(limits.max_yaw_rate) + ", " + number(limits.max_yaw_rate) +
                                   "] rad/s (~max_yaw_rate)"));
  if (auto why = check_stamp("header.stamp", m.header.stamp, now, limits.odom_timeout, "(~odom_timeout)");
      !why.empty())
    return Result::refuse(why);
  OdometryInput out;
  out.pose.pose = pose_of(m.pose.pose);
  out.pose.stamp = seconds(m.header.stamp);
  out.speed = v.x;
  out.yaw_rate = w.z;
  return Result::accept(out);
}

Checked<GoalInput> check_goal(const geometry_msgs::PoseStamped& m) {
  using Result = Checked<GoalInput>;
  if (auto why = check_position("pose.position", m.pose.position); !why.empty()) return Result::refuse(why);
  if (auto why = check_quaternion("pose.orientation", m.pose.orientation); !why.empty())
    return Result::refuse(why);
  return Result::accept(
      {{m.pose.position.x, m.pose.position.y}, m.header.frame_id, yaw_of(m.pose.orientation)});
}

namespace {
// The little-endian uint32 length that a serialised message stores at `offset`, when its 4 bytes are there.
bool length_in(const std::uint8_t* bytes, std::size_t size, std::size_t offset, std::uint32_t& length) {
  if (offset + 4 > size) return false;
  length = static_cast<std::uint32_t>(bytes[offset]) | static_cast<std::uint32_t>(bytes[offset + 1]) << 8 |
           static_cast<std::uint32_t>(bytes[offset + 2]) << 16 | static_cast<std::uint32_t>(bytes[offset + 3]) << 24;
  return true;
}
}  // namespace

Checked<nav_msgs::OccupancyGrid> deserialize_grid(const std::uint8_t* bytes, std::size_t size) {
  using Result = Checked<nav_msgs::OccupancyGrid>;
  // The layout of nav_msgs/OccupancyGrid: header (seq, stamp, frame_id), info (map_load_time, resolution,
  // width, height, origin), then data, an int8 array. Only frame_id and data carry a length.
  std::size_t at = 0;
  const auto length_at = [&](std::size_t offset, std::uint32_t& length) {
    return length_in(bytes, size, offset, length);
  };
  if (size > std::numeric_limits<std::uint32_t>::max())
    return Result::refuse("the message has " + std::to_string(size) +
                          " bytes: ROS messages have at most 2^32 - 1");
  std::uint32_t frame_length = 0, data_length = 0;
  const std::size_t frame_at = 4 + 8;  // seq, stamp
  if (!length_at(frame_at, frame_length))
    return Result::refuse("the message is truncated in header.frame_id");
  at = frame_at + 4 + std::size_t{frame_length};
  const std::size_t info_size = 8 + 4 + 4 + 4 + 7 * 8;  // map_load_time, resolution, width, height, origin
  if (at > size)
    return Result::refuse("header.frame_id claims " + std::to_string(frame_length) +
                          " bytes: the message has " + std::to_string(size - frame_at - 4));
  at += info_size;
  if (!length_at(at, data_length)) return Result::refuse("the message is truncated before data");
  at += 4;
  if (std::size_t{data_length} != size - at)
    return Result::refuse("data claims " + std::to_string(data_length) + " cells: the message has " +
                          std::to_string(size - at) + " bytes for them");
  nav_msgs::OccupancyGrid message;
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(bytes), static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, message);
  } catch (const ros::serialization::StreamOverrunException& e) {
    return Result::refuse(std::string("the message is truncated: ") + e.what());
  }
  return Result::accept(std::move(message));
}

Checked<sensor_msgs::LaserScan> deserialize_scan(const std::uint8_t* bytes, std::size_t size) {
  using Result = Checked<sensor_msgs::LaserScan>;
  // The layout of sensor_msgs/LaserScan: header (seq, stamp, frame_id), seven float32 (angle_min, angle_max,
  // angle_increment, time_increment, scan_time, range_min, range_max), then ranges and intensities, float32
  // arrays. frame_id, ranges and intensities carry a length.
  const auto length_at = [&](std::size_t offset, std::uint32_t& length) {
    return length_in(bytes, size, offset, length);
  };
  if (size > std::numeric_limits<std::uint32_t>::max())
    return Result::refuse("the message has " + std::to_string(size) +
                          " bytes: ROS messages have at most 2^32 - 1");
  std::uint32_t frame_length = 0, ranges_length = 0, intensities_length = 0;
  const std::size_t frame_at = 4 + 8;  // seq, stamp
  if (!length_at(frame_at, frame_length))
    return Result::refuse("the message is truncated in header.frame_id");
  std::size_t at = frame_at + 4 + std::size_t{frame_length};
  if (at > size)
    return Result::refuse("header.frame_id claims " + std::to_string(frame_length) +
                          " bytes: the message has " + std::to_string(size - frame_at - 4));
  at += 7 * 4;
  if (!length_at(at, ranges_length)) return Result::refuse("the message is truncated before ranges");
  at += 4;
  if (std::size_t{ranges_length} * 4 > size - at)
    return Result::refuse("ranges claims " + std::to_string(ranges_length) + " floats: the message has " +
                          std::to_string(size - at) + " bytes for them");
  at += std::size_t{ranges_length} * 4;
  if (!length_at(at, intensities_length))
    return Result::refuse("the message is truncated before intensities");
  at += 4;
  if (std::size_t{intensities_length} * 4 != size - at)
    return Result::refuse("intensities claims " + std::to_string(intensities_length) +
                          " floats: the message has " + std::to_string(size - at) + " bytes for them");
  sensor_msgs::LaserScan message;
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(bytes), static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, message);
  } catch (const ros::serialization::StreamOverrunException& e) {
    return Result::refuse(std::string("the message is truncated: ") + e.what());
  }
  return Result::accept(std::move(message));
}

Checked<MapInput> check_map(const nav_msgs::OccupancyGrid& m, const InputLimits& limits,
                            const std::string& map_frame, double previous_stamp) {
  using Result = Checked<MapInput>;
  if (auto why = check_frame(m.header.frame_id, "~map_frame", map_frame); !why.empty())
    return Result::refuse(why);
  if (m.header.stamp.nsec >= 1000000000u)
    return Result::refuse(must("header.stamp.nsec", m.header.stamp.nsec, "< 1e9"));
  const double stamp = seconds(m.header.stamp);
  if (stamp != 0.0 && previous_stamp != 0.0 && stamp < previous_stamp)
    return Result::refuse(must("header.stamp", stamp,
                               "not before the map in use (" + number(previous_stamp) + " s): out of order"));
  const nav_msgs::MapMetaData& info = m.info;
  if (info.width < 1) return Result::refuse("info.width = 0: must be >= 1 cell");
  if (info.height < 1) return Result::refuse("info.height = 0: must be >= 1 cell");
  const std::uint64_t cells = std::uint64_t{info.width} * info.height;  // both < 2^32: no wrap
  if (cells > limits.max_map_cells)
    return Result::refuse("info.width x info.height = " + std::to_string(info.width) + " x " +
                          std::to_string(info.height) + " = " + std::to_string(cells) +
                          " cells: must be at most " + std::to_string(limits.max_map_cells) +
                          " (~max_map_cells)");
  if (m.data.size() != cells)
    return Result::refuse("data has " + std::to_string(m.data.size()) + " cells: must be info.width x " +
                          "info.height = " + std::to_string(cells));
  // On the wire a float: 0.005 there is 0.00499999989, and must count as 0.005.
  const float resolution = info.resolution;
  if (!(resolution >= static_cast<float>(kMinResolution) && resolution <= static_cast<float>(kMaxResolution)))
    return Result::refuse(must("info.resolution", resolution,
                               "in [" + number(kMinResolution) + ", " + number(kMaxResolution) + "] m/cell"));
  if (auto why = check_position("info.origin.position", info.origin.position); !why.empty())
    return Result::refuse(why);
  const geometry_msgs::Quaternion& q = info.origin.orientation;
  if (auto why = check_quaternion("info.origin.orientation", q); !why.empty()) return Result::refuse(why);
  if (std::abs(q.x) > 1e-3 || std::abs(q.y) > 1e-3)
    return Result::refuse("info.origin.orientation = (" + number(q.x) + ", " + number(q.y) + ", " +
                          number(q.z) + ", " + number(q.w) + "): must be a rotation about z (x = y = 0)");
  for (std::size_t i = 0; i < m.data.size(); ++i) {
    const int value = m.data[i];
    if (value < -1 || value > 100)
      return Result::refuse("data[" + std::to_string(i) + "] (cell " + std::to_string(i % info.width) + ", " +
                            std::to_string(i / info.width) + ") = " + std::to_string(value) +
                            ": must be -1 (unknown) or 0..100");
  }
  MapInput out;
  try {
    out.grid = grid_of(m);  // what the library's grid refuses beyond the checks above
  } catch (const tentacles::InvalidArgument& e) {
    return Result::refuse(e.what());
  }
  out.stamp = stamp;
  return Result::accept(std::move(out));
}

Checked<StampedPose> check_transform(const geometry_msgs::TransformStamped& t, double now, double timeout,
                                     bool static_ok) {
  using Result = Checked<StampedPose>;
  const geometry_msgs::Vector3& p = t.transform.translation;
  if (auto why = first_non_finite("transform.translation.", {"x", "y", "z"}, {p.x, p.y, p.z}); !why.empty())
    return Result::refuse(why);
  const std::string range = "within " + number(kMaxCoordinate) + " m of the origin";
  if (std::abs(p.x) > kMaxCoordinate) return Result::refuse(must("transform.translation.x", p.x, range));
  if (std::abs(p.y) > kMaxCoordinate) return Result::refuse(must("transform.translation.y", p.y, range));
  if (auto why = check_quaternion("transform.rotation", t.transform.rotation); !why.empty())
    return Result::refuse(why);
  const bool unstamped = t.header.stamp.sec == 0 && t.header.stamp.nsec == 0;
  if (!(static_ok && unstamped))
    if (auto why = check_stamp("header.stamp", t.header.stamp, now, timeout, "(~transform_timeout)");
        !why.empty())
      return Result::refuse(why);
  return Result::accept({{p.x, p.y, yaw_of(t.transform.rotation)}, seconds(t.header.stamp)});
}

std::string check_continuity(const StampedPose& from, const StampedPose& to, const InputLimits& limits) {
  const double dt = to.stamp - from.stamp;
  if (!(dt > 0.0))
    return must("header.stamp", to.stamp,
                "later than the last accepted (" + number(from.stamp) + " s): repeated or out of order");
  const double moved = std::hypot(to.pose.x - from.pose.x, to.pose.y - from.pose.y);
  const double reach = limits.max_speed * dt + limits.max_pose_jump;
  if (!(moved <= reach))
    return "the position jumped " + number(moved) + " m in " + number(dt) + " s: must be at most " +
           number(reach) + " m (~max_speed * dt + ~max_pose_jump)";
  const double turned = std::abs(tentacles::wrap_angle(to.pose.theta - from.pose.theta));
  const double turn_reach = limits.max_yaw_rate * dt + limits.max_heading_jump;
  if (!(turned <= turn_reach))
    return "the heading jumped " + number(turned) + " rad in " + number(dt) + " s: must be at most " +
           number(turn_reach) + " rad (~max_yaw_rate * dt + ~max_heading_jump)";
  return "";
}

PoseTracker::Update PoseTracker::update(const StampedPose& next) {
  Update out;
  if (!baseline_) {
    baseline_ = next;
    return out;
  }
  const std::string from_baseline = check_continuity(*baseline_, next, limits_);
  if (from_baseline.empty()) {
    baseline_ = next;
    candidate_.reset();
    return out;
  }
  out.reason = from_baseline;
  // Not later than the baseline: a repeated or reordered message, never a jump.
  if (!(next.stamp > baseline_->stamp)) {
    out.verdict = Verdict::refused;
    return out;
  }
  if (candidate_ && check_continuity(*candidate_, next, limits_).empty()) {
    out.verdict = Verdict::jumped;
    out.jump = std::hypot(next.pose.x - baseline_->pose.x, next.pose.y - baseline_->pose.y);
    baseline_ = next;
    candidate_.reset();
    return out;
  }
  candidate_ = next;
  out.verdict = Verdict::refused;
  return out;
}

void PoseTracker::reset() {
  baseline_.reset();
  candidate_.reset();
}

std::string check_command(const tentacles::VelocityCommand& c, const CommandLimits& limits) {
  if (!std::isfinite(c.speed)) return must("linear.x", c.speed, "finite");
  if (!std::isfinite(c.yaw_rate)) return must("angular.z", c.yaw_rate, "finite");
  // A relative margin: v_k and the bounds are computed the same way but not by the same expressions.
  const double speed_bound = limits.max_speed * (1.0 + 1e-9), yaw_bound = limits.max_yaw_rate * (1.0 + 1e-9);
  const double reverse_bound = limits.max_reverse_speed * (1.0 + 1e-9);
  if (!(c.speed <= speed_bound && c.speed >= -reverse_bound))
    return must("linear.x", c.speed,
                "in [" + (limits.max_reverse_speed > 0.0 ? "-" + number(limits.max_reverse_speed) : "0") +
                    ", " + number(limits.max_speed) + "] m/s");
  if (!(std::abs(c.yaw_rate) <= yaw_bound))
    return must("angular.z", c.yaw_rate,
                "in [-" + number(limits.max_yaw_rate) + ", " + number(limits.max_yaw_rate) + "] rad/s");
  return "";
}

}  // namespace tentacles_ros
