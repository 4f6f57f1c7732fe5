#pragma once

// The nodes' private (~) parameters, read into the library's own settings with its names, defaults and units
// (C++17). Every error is a ParamError with one line that names the parameter and the value, e.g.
// "~speed_set = 16: must be in 0..15".

#include <ros/node_handle.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tentacles/error.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles_ros {

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Typed access to one node's private parameters; integers are accepted where a real number is expected. It
/// remembers every name it was asked for, so that check_no_others() can reject a misspelt parameter instead
/// of letting it fall back to a default silently.
class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& private_handle);

  double real(const std::string& name, double fallback);
  int integer(const std::string& name, int fallback);
  bool boolean(const std::string& name, bool fallback);
  std::string text(const std::string& name, const std::string& fallback);
  /// The raw value, for lists; false when the parameter is not set.
  bool raw(const std::string& name, XmlRpc::XmlRpcValue& value);
  /// A list of rows of `columns` finite numbers each (issue 14: the simulator's unmapped boxes, the crowd's
  /// route), empty when the parameter is not set; else ParamError "~name[i] = ...: must be [a, b, ...]" with
  /// `row_shape` as the rule.
  std::vector<std::vector<double>> rows(const std::string& name, std::size_t columns,
                                        const std::string& row_shape);

  /// Throws ParamError when the parameter `old_name`, renamed `new_name`, is set.
  void renamed(const std::string& old_name, const std::string& new_name) const;

  /// Throws ParamError naming the first private parameter that nothing asked for.
  void check_no_others() const;

  [[noreturn]] void fail(const std::string& name, const std::string& what) const;

 private:
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue& value);

  ros::NodeHandle handle_;
  std::set<std::string> asked_;
};

/// PlannerConfig's settings as private parameters with the names that tentacles::visit_planner_fields gives
/// them (a scenario's `planner:` keys: ~method, ~speed_set, ~speed_scale, ..., ~dead_end_check),
/// defaulting to the library's PlannerConfig, and ~check (fast | reference). Not ~control_period: the node
/// sets it (thesis mode: 1 / ~control_rate). Every candidate is checked (CandidateChecks::all), for the
/// markers. Validated.
tentacles::PlannerConfig read_planner_config(ParamReader& params);

/// ~robot (norma | point, default norma as in a scenario file), then ~footprint ([[x, y], ...] about the
/// drive-axle midpoint, convex, counter-clockwise), ~track_width [m] and ~rotational_acceleration (α, the
/// robot's yaw-rate slew [rad/s^2], which the planner's tentacles and the simulated robot both take) override
/// its outline, track and α. Validated.
tentacles::Robot read_robot(ParamReader& params);

/// The simulated robot's dynamics, with the library's names (RobotModelParams'; the CLI's options are the
/// same with '-' for '_'): ~robot_model (thesis | realistic), ~command_latency [s], ~motor_time_constant [s],
/// ~wheel_acceleration_limit [m/s^2, 0: none], ~wheel_speed_noise [m/s] and ~noise_seed; the track width
/// and α are the robot's (read_robot). The old names (~latency, ~motor_lag, ~wheel_accel, ~wheel_noise) are
/// refused, naming the new one. Validated.
tentacles::RobotModelParams read_model_params(ParamReader& params);

/// A number as the error messages print it (shortest form, like %g).
std::string number(double value);

/// A footprint given as text, as roslaunch's <param> and the command line pass a list: "[[x, y], ...]".
/// Throws ParamError naming ~footprint.
std::vector<tentacles::Vec2> parse_footprint(const std::string& text);

/// Runs a validation, turning the library's InvalidArgument into a ParamError about "~<field>".
template <class F>
void validated(F&& check) {
  try {
    check();
  } catch (const tentacles::InvalidArgument& e) {
    throw ParamError(std::string("~") + e.what());
  }
}

}  // namespace tentacles_ros
