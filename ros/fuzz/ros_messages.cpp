// Fuzz target ros_messages: what tentacles_planner does with the bytes of a message, up to the library's
// inputs. The first byte picks the message; the rest is its ROS serialisation (what arrives on the wire):
//   0  nav_msgs/Odometry        check_odometry, a PoseTracker, then a Planner::step from the accepted state
//   1  nav_msgs/OccupancyGrid   deserialize_grid (the node's own deserialisation), check_map, prepare_map and
//                               a Planner on it, a destination check and a step
//   2  geometry_msgs/PoseStamped  check_goal, then Planner::check_destination
//   3  a run of nav_msgs/Odometry, back to back, through one PoseTracker
//   4  geometry_msgs/TransformStamped  check_transform (the robot's pose, and a goal's static frame)
//   5  sensor_msgs/LaserScan    check_scan, range_scan, a LiveObstacleLayer on the room that integrates it,
//   and
//                               a Planner::step on the merged map (issue 14 point 4)
// A refusal is fine; an exception, a crash, a sanitizer report, a hang or a leak is a finding. The library
// may not refuse what the checks accepted: its InvalidArgument escapes here, as it would reach the node's
// callback boundary (where it stops the chair). The seed corpus is fuzz/corpus/ros_messages/, written by
// ros/fuzz/make_corpus.py.

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "../test/corridor_settings.hpp"
#include "tentacles/error.hpp"
#include "tentacles/live_layer.hpp"
#include "tentacles/speed_set.hpp"
#include "tentacles_ros/core.hpp"
#include "tentacles_ros/inputs.hpp"

namespace {

using namespace tentacles_ros;

constexpr double kNow = 1000.0;  // [s]: the corpus is stamped about then

/// The node's defaults for ros/config/norma_corridor.yaml: twice what it commands.
InputLimits corridor_limits() {
  InputLimits limits;
  const tentacles::PlannerConfig settings = corridor_settings();
  limits.max_speed = 2.0 * tentacles::SpeedSet(settings.pattern, settings.speed_set).speed();
  limits.max_yaw_rate = 2.0 * max_step_yaw_rate(settings);
  limits.max_map_cells = 1 << 20;
  return limits;
}

/// A 6 m x 4 m room at 0.05 m/cell with a pillar, and Norma's planner on it.
struct Room {
  tentacles::Robot robot = padded(tentacles::norma(), 0.05);
  std::shared_ptr<const tentacles::CollisionMap> map = make_map();
  tentacles::Planner planner{map, robot, corridor_settings()};

  static std::shared_ptr<const tentacles::CollisionMap> make_map() {
    tentacles::OccupancyGrid grid(tentacles::GridInfo{120, 80, 0.05, {}});
    for (int j = 30; j < 50; ++j)
      for (int i = 70; i < 80; ++i) grid.set(i, j, tentacles::OccupancyGrid::kOccupied);
    return prepare_map(std::move(grid), false);
  }
};

const Room& room() {
  static const Room instance;
  return instance;
}

const InputLimits& limits() {
  static const InputLimits instance = corridor_limits();
  return instance;
}

template <class Message>
bool deserialize(ros::serialization::IStream& stream, Message& message) {
  try {
    ros::serialization::deserialize(stream, message);
    return true;
  } catch (const ros::serialization::StreamOverrunException&) {
    return false;  // truncated: roscpp drops such a message too
  }
}

void step_from(const tentacles::Planner& planner, const tentacles::MotionState& state, tentacles::Vec2 goal) {
  const tentacles::StepResult step = planner.step(state, goal, 1.0, 0.0);
  (void)step;
}

/// The state the node would plan from, when the message is accepted (now: the target's, or just after the
/// message's own stamp, so that the stamp checks pass as often as they fail).
std::optional<tentacles::MotionState> odometry(const nav_msgs::Odometry& m, PoseTracker& tracker) {
  const double stamp = static_cast<double>(m.header.stamp.sec) + 1e-9 * m.header.stamp.nsec;
  std::optional<tentacles::MotionState> state;
  for (const double now : {kNow, stamp + 0.01}) {
    const Checked<OdometryInput> checked = check_odometry(m, limits(), "odom", now);
    if (!checked) continue;
    if (tracker.update(checked.value->pose).verdict == PoseTracker::Verdict::refused) continue;
    state = tentacles::MotionState{checked.value->pose.pose, checked.value->yaw_rate};
  }
  return state;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // IStream wants a mutable buffer, and roscpp always hands it one that exists, even for an empty message
  // (new uint8_t[0]): never a null pointer, which IStream would step past (UBSan's first finding here).
  const std::size_t length = size - 1;
  std::vector<std::uint8_t> buffer(std::max<std::size_t>(length, 1));
  std::copy(data + 1, data + size, buffer.begin());
  ros::serialization::IStream stream(buffer.data(), static_cast<std::uint32_t>(length));
  switch (data[0] % 6) {
    case 0: {
      nav_msgs::Odometry m;
      PoseTracker tracker(limits());
      if (!deserialize(stream, m)) break;
      if (const auto state = odometry(m, tracker)) step_from(room().planner, *state, {5.0, 2.0});
      break;
    }
    case 1: {
      const Checked<nav_msgs::OccupancyGrid> message = deserialize_grid(buffer.data(), length);
      if (!message) break;
      const Checked<MapInput> map = check_map(*message.value, limits(), "map", 0.0);
      if (!map) break;
      const tentacles::OccupancyGrid& g = map.value->grid;
      const tentacles::Pose origin = g.info().origin;
      const tentacles::Planner planner(
          prepare_map(g, g.data().size() % 2 == 1),  // unknown_is_free, either way
          room().robot, corridor_settings());
      const tentacles::Vec2 centre{origin.x + 0.5 * g.width() * g.resolution(),
                                   origin.y + 0.5 * g.height() * g.resolution()};
      (void)planner.check_destination(centre);
      step_from(planner, {{origin.x + g.resolution(), centre.y, 0.0}, 0.0}, centre);
      break;
    }
    case 2: {
      geometry_msgs::PoseStamped m;
      if (!deserialize(stream, m)) break;
      const Checked<GoalInput> goal = check_goal(m);
      if (goal) (void)room().planner.check_destination(goal.value->point);
      break;
    }
    case 3: {
      PoseTracker tracker(limits());
      nav_msgs::Odometry m;
      std::optional<tentacles::MotionState> last;
      for (int n = 0; n < 64 && stream.getLength() > 0 && deserialize(stream, m); ++n)
        if (const auto state = odometry(m, tracker)) last = state;
      if (last) step_from(room().planner, *last, {5.0, 2.0});
      break;
    }
    case 4: {
      geometry_msgs::TransformStamped m;
      if (!deserialize(stream, m)) break;
      for (const bool static_ok : {false, true}) {
        const Checked<StampedPose> pose = check_transform(m, kNow, 1.0, static_ok);
        if (pose) step_from(room().planner, {pose.value->pose, 0.0}, {5.0, 2.0});
      }
      break;
    }
    case 5: {
      // As the node takes a scan: its lengths checked before roscpp sizes the arrays (deserialize_scan).
      const Checked<sensor_msgs::LaserScan> scan = deserialize_scan(buffer.data(), length);
      if (!scan) break;
      const sensor_msgs::LaserScan& m = *scan.value;
      const double stamp = static_cast<double>(m.header.stamp.sec) + 1e-9 * m.header.stamp.nsec;
      for (const double now : {kNow, stamp + 0.01}) {
        const Checked<ScanInput> in = check_scan(m, now, 0.5);
        if (!in) continue;
        const tentacles::Pose sensor{2.0, 2.0, 0.3};
        // What the node catches: the library's own refusal of a scan (validate(RangeScan), too many cells).
        try {
          tentacles::LiveObstacleLayer layer(room().map);
          layer.integrate(range_scan(*in.value, sensor));
          step_from(room().planner.with_map(layer.merged()), {sensor, 0.0}, {5.0, 2.0});
        } catch (const tentacles::InvalidArgument&) {
        }
      }
      break;
    }
  }
  return 0;
}
