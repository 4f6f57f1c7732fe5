#pragma once

// What the ROS adapter adds to the library: nothing that restates it. The nodes' translation units are C++17
// (ROS 1's generated message headers on Debian 12 do not compile as C++20: std::allocator<void>::rebind) and
// use the library's own types, tentacles::Pose, MotionState, PlannerConfig, Planner, PlanningSession, ...:
// its public headers compile as C++17 (tests/cxx17_headers_test.sh), and C++17 objects mix with the library's
// C++20 ones with this toolchain (tests/abi/; ros/README.md, "C++17 and C++20"). Every planning decision is
// the library's: PlanningSession (the receding horizon) and Planner::plan with PlanFollower (the thesis
// mode), the code the CLI runs. Bad input throws tentacles::InvalidArgument, one line naming the field and
// the value.

#include <memory>
#include <optional>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/grid.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/session.hpp"
#include "tentacles/state.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles_ros {

/// The largest |omega| a step can choose: the speed set's fastest steady yaw rate max_j |v_k / r_j| at the
/// smallest zoom, sigma (the tentacles tighten as the zoom shrinks) [rad/s]. The node commands nothing
/// faster. Throws InvalidArgument for a bad config.
double max_step_yaw_rate(const tentacles::PlannerConfig& config);

/// The yaw rate to command on the way to `target`, at most `max_step` from the last one commanded, or, after
/// a stop (`last` empty), from the measured one: the modified tentacles start their transient at the measured
/// yaw rate, and a robot still turning after a stop must not first be slowed to zero [rad/s].
double ramp_yaw_rate(double target, std::optional<double> last, double measured, double max_step);

/// The robot with its footprint grown by `padding` metres on every side (tentacles::padded_robot: each edge
/// moved out, the corners mitred); a point robot becomes a square of side 2 padding. 0 returns the robot as
/// it is. Throws InvalidArgument "footprint_padding = ...", or for a robot that validate(Robot) refuses.
tentacles::Robot padded(const tentacles::Robot& robot, double padding);

/// A grid prepared for collision checks, built once per map and shared. Unknown cells count as occupied
/// unless `unknown_is_free`.
std::shared_ptr<const tentacles::CollisionMap> prepare_map(tentacles::OccupancyGrid grid,
                                                           bool unknown_is_free);

/// One goal's receding-horizon loop: the library's PlanningSession, over the node's current map. The session
/// refers to its planner; this holds its own copy, which a new map replaces in place (`planner = ...`), so
/// that the session goes on (the same goal, d_total, distance travelled and progress window) over the new
/// map, and the commitment is driven on only where the new map leaves its rest free. Not thread-safe.
struct GoalSession {
  /// Throws InvalidArgument naming a bad setting or a start out of the library's range. A goal the planner
  /// refuses is session.status() destination_invalid.
  GoalSession(const tentacles::Planner& planner, tentacles::Vec2 goal, const tentacles::MotionState& start,
              const tentacles::SessionParams& params);
  GoalSession(const GoalSession&) = delete;
  GoalSession& operator=(const GoalSession&) = delete;

  tentacles::Planner planner;
  tentacles::PlanningSession session;
  // Issue 14 point 4: the live layer's merged snapshot that `planner` plans on now (Planner::with_map); null
  // while it plans on the static map.
  std::shared_ptr<const tentacles::CollisionMap> live_map;
};

}  // namespace tentacles_ros
