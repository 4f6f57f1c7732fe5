#pragma once

// What tentacles_planner accepts on its topics (C++17, like the message headers). Every message is checked
// here before the node uses any of it: pure functions, message in, the value or the reason out, so that the
// node, the tests (ros/test/test_inputs.cpp) and the fuzz target (ros/fuzz/ros_messages.cpp) run the same
// checks. A refusal says which field, its value and the rule, as the library words it: "twist.twist.angular.z
// = 10000: must be in [-1.85, 1.85] rad/s (~max_yaw_rate)".

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <boost/shared_ptr.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "tentacles/geometry.hpp"
#include "tentacles/grid.hpp"
#include "tentacles/range_scan.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/state.hpp"

namespace tentacles_ros {

/// Positions beyond this distance from the frame's origin are refused as absurd, whatever the source [m].
constexpr double kMaxCoordinate = 1e6;
/// A quaternion is a rotation when | |q|^2 - 1 | <= this: tf2's own tolerance, so that what tf2 accepts the
/// node accepts too.
constexpr double kQuaternionTolerance = 0.01;
/// A stamp may lead the node's clock by this much (clocks of two machines, /clock's granularity) [s].
constexpr double kMaxStampLead = 0.1;
/// The map resolutions the node plans on [m/cell]: the collision lattice's samples grow as 1/resolution.
constexpr double kMinResolution = 0.005, kMaxResolution = 5.0;

/// The ranges the node's parameters set (ros/README.md; defaults from the robot and the planner's settings).
struct InputLimits {
  double max_speed = 0.5;         // |twist.linear.x| of the odometry [m/s]
  double max_yaw_rate = 1.85;     // |twist.angular.z| of the odometry [rad/s]
  double max_pose_jump = 0.5;     // a pose may move this much more than max_speed allows between stamps [m]
  double max_heading_jump = 0.5;  // and turn this much more than max_yaw_rate allows [rad]
  double odom_timeout = 0.5;      // odometry older than this on arrival is refused as stale [s]
  std::size_t max_map_cells = 25'000'000;
};

/// The value, or why the message was refused.
template <class T>
struct Checked {
  std::optional<T> value;
  std::string reason;  // set exactly when value is empty

  static Checked accept(T v) { return {std::move(v), {}}; }
  static Checked refuse(std::string why) { return {std::nullopt, std::move(why)}; }
  explicit operator bool() const { return value.has_value(); }
};

/// A pose at a time.
struct StampedPose {
  tentacles::Pose pose;
  double stamp = 0.0;  // [s] (ROS time: the simulated clock when use_sim_time)
};

struct OdometryInput {
  StampedPose pose;       // in the odometry frame
  double speed = 0.0;     // twist.linear.x [m/s]
  double yaw_rate = 0.0;  // twist.angular.z [rad/s]
};

/// Everything finite (pose, orientation and twist), the orientation a unit quaternion, |x|, |y| <=
/// kMaxCoordinate, the speed and yaw rate within the limits, header.frame_id empty or `odom_frame`, the stamp
/// set, with nsec < 1e9, no more than kMaxStampLead after `now` and no more than limits.odom_timeout before
/// it. (Order and jumps between messages are PoseTracker's.) `now` in seconds.
Checked<OdometryInput> check_odometry(const nav_msgs::Odometry& message, const InputLimits& limits,
                                      const std::string& odom_frame, double now);

struct GoalInput {
  tentacles::Vec2 point;  // in `frame`
  std::string frame;      // header.frame_id; empty: the map frame
  double yaw = 0.0;       // the heading, in `frame` [rad] (~goal_heading: the goal heading to turn to)
};

/// A finite position within kMaxCoordinate and a unit quaternion (the heading is not used, but a broken one
/// is a broken message). Whether tf can bring it into the map frame, and whether the planner can reach it,
/// the node checks next.
Checked<GoalInput> check_goal(const geometry_msgs::PoseStamped& message);

/// Issue 14 point 4: a laser scan as it came, checked; range_scan() puts it at the laser's pose in the map
/// frame.
struct ScanInput {
  std::string frame;                              // header.frame_id: the laser's
  double stamp = 0.0;                             // header.stamp [s]
  double angle_min = 0.0, angle_increment = 0.0;  // [rad]
  double range_min = 0.0, range_max = 0.0;        // [m]
  std::vector<float> ranges;  // [m], as they came (NaN and infinities mean what they mean)
};

/// A frame, a stamp (set, at most `max_age` old (~scan_timeout), not from the future), finite angles with a
/// non-zero increment, ranges whose count is what angle_min, angle_max and angle_increment give (within one
/// beam: drivers differ on whether angle_max is the last beam or one past it), at most one turn of them, and
/// 0 <= range_min < range_max, both finite. The ranges themselves may be anything: NaN, infinities and values
/// outside [range_min, range_max] mean what sensor_msgs/LaserScan says (RangeScan).
Checked<ScanInput> check_scan(const sensor_msgs::LaserScan& message, double now, double max_age);

/// The scan at the laser's pose in the map frame, checked by the library (validate(RangeScan)): throws
/// tentacles::InvalidArgument naming the field.
tentacles::RangeScan range_scan(const ScanInput& scan, const tentacles::Pose& sensor);

struct MapInput {
  tentacles::OccupancyGrid grid;
  double stamp = 0.0;  // [s]; 0: none
};

/// A map as it came off the wire, not yet deserialised. roscpp sizes a vector to the length the message
/// claims before it reads the elements: an OccupancyGrid of 100 bytes that claims 4e9 cells would make it
/// zero 4 GB. So the node subscribes the map as this and deserialises it with deserialize_grid, which checks
/// the claim first.
template <class Message>
struct Serialized {
  std::vector<std::uint8_t> bytes;
  typedef boost::shared_ptr<const Serialized> ConstPtr;
};
using SerializedGrid = Serialized<nav_msgs::OccupancyGrid>;

/// The message in `bytes`, once every length it claims fits in the bytes that are there (and they end where
/// its last field ends); else why not.
Checked<nav_msgs::OccupancyGrid> deserialize_grid(const std::uint8_t* bytes, std::size_t size);

/// A laser scan as it came off the wire (issue 14 point 4), for the reason SerializedGrid is: a LaserScan of
/// 100 bytes whose ranges claim 1e9 floats would make roscpp allocate 4 GB before it found the message short
/// (the fuzz target ros_messages found it). The node subscribes scans as this and deserialises them with
/// deserialize_scan.
using SerializedScan = Serialized<sensor_msgs::LaserScan>;

/// The sensor_msgs/LaserScan in `bytes`, once every length it claims (header.frame_id, ranges, intensities)
/// fits in the bytes that are there and they end where intensities ends; else why not.
Checked<sensor_msgs::LaserScan> deserialize_scan(const std::uint8_t* bytes, std::size_t size);

/// header.frame_id empty or `map_frame`; width, height >= 1 with width * height == data.size() <=
/// limits.max_map_cells; a finite resolution in [kMinResolution, kMaxResolution]; a finite origin within
/// kMaxCoordinate, rotated about z only; every cell -1 or 0..100; a stamp (when set, and `previous_stamp` is)
/// not before the map in use. The node then prepares it (prepare_map).
Checked<MapInput> check_map(const nav_msgs::OccupancyGrid& message, const InputLimits& limits,
                            const std::string& map_frame, double previous_stamp);

/// A transform from tf: finite, a unit quaternion, within kMaxCoordinate, the stamp not older than `timeout`
/// (0: any age) nor more than kMaxStampLead ahead of `now`. The stamp must be set unless `static_ok` (a
/// static transform, stamp 0, as when a goal's frame is brought into the map frame); the robot's pose always
/// has one.
Checked<StampedPose> check_transform(const geometry_msgs::TransformStamped& transform, double now,
                                     double timeout, bool static_ok);

/// "" when `to` can follow `from`: a later stamp, and a move of at most max_speed * dt + max_pose_jump and a
/// turn of at most max_yaw_rate * dt + max_heading_jump. Else why not.
std::string check_continuity(const StampedPose& from, const StampedPose& to, const InputLimits& limits);

/// Follows one source of poses and refuses what cannot follow the last accepted one: a stamp that is not
/// later (a repeated or reordered message), or a jump (check_continuity). A jump is refused once; when the
/// next pose follows on from the jumped one rather than from the last accepted one, the jump is real
/// (odometry reset, relocalisation): it is accepted as `jumped`, the new baseline, and the node drops
/// whatever it planned for the old pose.
class PoseTracker {
 public:
  enum class Verdict { accepted, refused, jumped };
  struct Update {
    Verdict verdict = Verdict::accepted;
    std::string reason;  // refused, jumped: why
    double jump = 0.0;   // jumped: how far the baseline moved [m]
  };

  explicit PoseTracker(const InputLimits& limits) : limits_(limits) {}
  Update update(const StampedPose& next);
  /// The last accepted pose.
  const std::optional<StampedPose>& baseline() const { return baseline_; }
  void reset();

 private:
  InputLimits limits_;
  std::optional<StampedPose> baseline_, candidate_;
};

/// What the node may publish on cmd_vel.
struct CommandLimits {
  double max_speed = 0.0;     // the speed set's v_k: nothing commands faster [m/s]
  double max_yaw_rate = 0.0;  // ~max_yaw_rate [rad/s]
  // The recovery's reverse speed (~reverse_speed, when the node reverses): linear.x may go down to minus
  // this [m/s]; 0: never backwards, as the tentacles only go forward.
  double max_reverse_speed = 0.0;
};

/// "" when the command is finite and within the limits, else why not (the node then publishes zero).
std::string check_command(const tentacles::VelocityCommand& command, const CommandLimits& limits);

}  // namespace tentacles_ros

// Serialized<M> is M to the master and the publishers; its "deserialisation" keeps the bytes.
namespace ros {
namespace message_traits {
template <class M>
struct MD5Sum<tentacles_ros::Serialized<M>> : MD5Sum<M> {};
template <class M>
struct DataType<tentacles_ros::Serialized<M>> : DataType<M> {};
template <class M>
struct Definition<tentacles_ros::Serialized<M>> : Definition<M> {};
}  // namespace message_traits
namespace serialization {
template <class M>
struct Serializer<tentacles_ros::Serialized<M>> {
  template <typename Stream>
  inline static void read(Stream& stream, tentacles_ros::Serialized<M>& message) {
    const std::uint32_t size = stream.getLength();
    const std::uint8_t* start = stream.advance(size);
    message.bytes.assign(start, start + size);
  }
  template <typename Stream>
  inline static void write(Stream& stream, const tentacles_ros::Serialized<M>& message) {
    if (!message.bytes.empty())
      std::copy(message.bytes.begin(), message.bytes.end(), stream.advance(message.bytes.size()));
  }
  inline static std::uint32_t serializedLength(const tentacles_ros::Serialized<M>& message) {
    return static_cast<std::uint32_t>(message.bytes.size());
  }
};
}  // namespace serialization
}  // namespace ros
