// tentacles_planner: the modified-tentacles planner as a ROS 1 node. Every planning decision is the library's
// (Planner::step in receding_horizon mode, Planner::plan in thesis mode, the code the CLI runs, through
// core.hpp); this file gathers the inputs, keeps the robot safe when they are missing, and publishes.

#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "tentacles_ros/convert.hpp"
#include "tentacles_ros/core.hpp"
#include "tentacles_ros/params.hpp"

namespace tentacles_ros {

namespace {

/// printf into a std::string; the attribute lets the compiler check each format against its arguments.
[[gnu::format(printf, 1, 2)]] std::string format(const char* pattern, ...) {
  va_list args, again;
  va_start(args, pattern);
  va_copy(again, args);
  const int size = std::vsnprintf(nullptr, 0, pattern, args);
  va_end(args);
  std::string text(static_cast<std::size_t>(std::max(size, 0)), '\0');
  std::vsnprintf(text.data(), text.size() + 1, pattern, again);
  va_end(again);
  return text;
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

enum class Mode { receding_horizon, thesis };

struct Settings {
  Mode mode = Mode::receding_horizon;
  core::PlannerSettings planner;
  core::Robot robot;           // as it is: the published footprint
  double padding = 0.0;        // the planner keeps this far from obstacles [m]
  core::Robot planning_robot;  // grown by the padding: what the tentacles are checked with
  core::FollowerGains gains;
  bool unknown_is_free = false;
  double control_rate = 30.0;      // [Hz]
  double replan_rate = 10.0;       // receding_horizon [Hz]
  double odom_timeout = 0.5;       // [s]
  double transform_timeout = 1.0;  // the pose from tf may be this old; 0: any age [s]. Above odom_timeout, so
                                   // that lost odometry (which also stops tf from a simulator) is reported as such
  double progress_timeout = 30.0;  // receding_horizon: give up after this long without progress [s]
  double path_spacing = 0.05;      // between the poses of the published path [m]
  int marker_points = 40;          // LINE_STRIP vertices per tentacle marker
  bool ramp_yaw_rate = true;       // cmd_vel's yaw rate moves toward omega_j at no more than alpha
  std::string map_frame = "map", odom_frame = "odom", base_frame = "base_link";
};

Settings read_settings(ParamReader& p) {
  Settings s;
  const std::string mode = p.text("mode", "receding_horizon");
  if (mode == "receding_horizon")
    s.mode = Mode::receding_horizon;
  else if (mode == "thesis")
    s.mode = Mode::thesis;
  else
    p.fail("mode", "= \"" + mode + "\": must be receding_horizon or thesis");
  s.control_rate = p.real("control_rate", s.control_rate);
  if (!(s.control_rate > 0.0 && s.control_rate <= 1000.0))
    p.fail("control_rate", format("= %g: must be in (0, 1000] Hz", s.control_rate));
  s.replan_rate = p.real("replan_rate", s.replan_rate);
  if (!(s.replan_rate > 0.0 && s.replan_rate <= s.control_rate))
    p.fail("replan_rate",
           format("= %g: must be in (0, ~control_rate = %g] Hz", s.replan_rate, s.control_rate));
  s.odom_timeout = p.real("odom_timeout", s.odom_timeout);
  if (!(s.odom_timeout > 0.0)) p.fail("odom_timeout", format("= %g: must be > 0 s", s.odom_timeout));
  s.transform_timeout = p.real("transform_timeout", s.transform_timeout);
  if (!(s.transform_timeout >= 0.0))
    p.fail("transform_timeout", format("= %g: must be >= 0 s (0: any age)", s.transform_timeout));
  s.progress_timeout = p.real("progress_timeout", s.progress_timeout);
  if (!(s.progress_timeout > 0.0))
    p.fail("progress_timeout", format("= %g: must be > 0 s", s.progress_timeout));
  s.path_spacing = p.real("path_spacing", s.path_spacing);
  if (!(s.path_spacing > 0.0)) p.fail("path_spacing", format("= %g: must be > 0 m", s.path_spacing));
  s.marker_points = p.integer("marker_points", s.marker_points);
  if (s.marker_points < 2) p.fail("marker_points", format("= %d: must be >= 2", s.marker_points));
  s.gains.lateral = p.real("lateral_gain", s.gains.lateral);
  if (!(s.gains.lateral >= 0.0)) p.fail("lateral_gain", format("= %g: must be >= 0", s.gains.lateral));
  s.gains.heading = p.real("heading_gain", s.gains.heading);
  if (!(s.gains.heading >= 0.0)) p.fail("heading_gain", format("= %g: must be >= 0", s.gains.heading));
  s.gains.max_path_error = p.real("max_path_error", s.gains.max_path_error);
  if (!(s.gains.max_path_error > 0.0))
    p.fail("max_path_error", format("= %g: must be > 0 m", s.gains.max_path_error));
  s.ramp_yaw_rate = p.boolean("ramp_yaw_rate", s.ramp_yaw_rate);
  s.unknown_is_free = p.boolean("unknown_is_free", s.unknown_is_free);
  s.map_frame = p.text("map_frame", s.map_frame);
  s.odom_frame = p.text("odom_frame", s.odom_frame);
  s.base_frame = p.text("base_frame", s.base_frame);
  if (s.map_frame.empty()) p.fail("map_frame", "= \"\": must name a frame");
  if (s.odom_frame.empty()) p.fail("odom_frame", "= \"\": must name a frame");
  if (s.base_frame.empty()) p.fail("base_frame", "= \"\": must name a frame");
  s.planner = read_planner_settings(p);
  // The thesis mode drives the chain on control ticks: tentacle lengths in whole control periods (spec §8).
  if (s.mode == Mode::thesis) s.planner.control_period = 1.0 / s.control_rate;
  s.robot = read_robot(p);
  s.padding = p.real("footprint_padding", s.padding);
  validated([&] { s.planning_robot = core::padded(s.robot, s.padding); });
  p.check_no_others();
  return s;
}

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, Settings settings)
      : s_(std::move(settings)), tf_listener_(tf_buffer_) {
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    path_pub_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("tentacles", 1, true);
    footprint_pub_ = nh.advertise<geometry_msgs::PolygonStamped>("footprint", 1);
    status_pub_ = pnh.advertise<std_msgs::String>("status", 1, true);
    map_sub_ = nh.subscribe("map", 1, &PlannerNode::on_map, this);
    odom_sub_ = nh.subscribe("odom", 10, &PlannerNode::on_odom, this);
    goal_sub_ = nh.subscribe("/move_base_simple/goal", 1, &PlannerNode::on_goal, this);
    cancel_sub_ = pnh.subscribe("cancel", 1, &PlannerNode::on_cancel, this);
    control_timer_ = nh.createTimer(ros::Duration(1.0 / s_.control_rate), &PlannerNode::on_control, this);
    if (s_.mode == Mode::receding_horizon)
      replan_timer_ = nh.createTimer(ros::Duration(1.0 / s_.replan_rate), &PlannerNode::on_replan, this);
    set_status("idle", "waiting for a map, odometry and a goal");
    const std::string replanning =
        s_.mode == Mode::receding_horizon ? format(", re-planning at %g Hz", s_.replan_rate) : "";
    ROS_INFO(
        "tentacles_planner: %s mode, %s tentacles, speed set %d (%.3f m/s), alpha %g rad/s^2, robot %s "
        "padded by %g m, control at %g Hz%s",
        s_.mode == Mode::thesis ? "thesis" : "receding_horizon", s_.planner.method.c_str(),
        s_.planner.speed_set, core::set_speed(s_.planner), s_.planner.rotational_acceleration,
        s_.robot.name.c_str(), s_.padding, s_.control_rate, replanning.c_str());
  }

 private:
  struct Goal {
    core::Point point;
    double total_distance = 0.0;  // from where it was accepted [m]
    double travelled = 0.0;       // driven since [m]
    core::Pose last_pose;
    double best_distance = INFINITY;
    ros::Time best_time, accepted;
    int steps = 0;                            // receding_horizon: Planner::step calls ...
    double step_ms = 0.0, max_step_ms = 0.0;  // ... their total and longest wall time
  };

  // --- inputs ---------------------------------------------------------------------------------------------

  void on_map(const nav_msgs::OccupancyGrid::ConstPtr& message) {
    if (!message->header.frame_id.empty() && message->header.frame_id != s_.map_frame) {
      ROS_ERROR("tentacles_planner: map ignored: it is in frame \"%s\", ~map_frame is \"%s\"",
                message->header.frame_id.c_str(), s_.map_frame.c_str());
      return;
    }
    try {
      const auto started = std::chrono::steady_clock::now();
      const core::Map map = core::Map::from_grid(grid_of(*message), s_.unknown_is_free);
      planner_ = std::make_unique<core::Planner>(map, s_.planning_robot, s_.planner);
      ROS_INFO("tentacles_planner: map of %u x %u cells at %g m/cell, prepared in %.1f ms",
               message->info.width, message->info.height, message->info.resolution,
               milliseconds_since(started));
    } catch (const core::Error& e) {
      ROS_ERROR("tentacles_planner: map ignored: %s", e.what());
      return;
    }
    if (!goal_) return;
    // A goal being driven: still valid on the new map? The receding horizon simply plans on it from the next
    // step; the thesis mode's chain was checked on the old map, so it is planned anew from where the robot
    // is.
    if (const auto reason = planner_->check_destination(goal_->point))
      return finish("failed", "the new map makes the goal invalid: " + *reason);
    if (s_.mode == Mode::thesis) accept_goal(goal_->point);
  }

  void on_odom(const nav_msgs::Odometry::ConstPtr& message) {
    odom_ = *message;
    odom_received_ = ros::Time::now();
  }

  void on_cancel(const std_msgs::Empty::ConstPtr&) {
    if (goal_) finish("cancelled", "the goal was cancelled on ~cancel");
  }

  void on_goal(const geometry_msgs::PoseStamped::ConstPtr& message) {
    const std::string frame = message->header.frame_id.empty() ? s_.map_frame : message->header.frame_id;
    core::Point point{message->pose.position.x, message->pose.position.y};
    if (!std::isfinite(point.x) || !std::isfinite(point.y)) return reject("the goal is not a finite point");
    if (frame != s_.map_frame) {
      try {
        const auto t = tf_buffer_.lookupTransform(s_.map_frame, frame, ros::Time(0));
        const tf2::Transform transform(
            tf2::Quaternion(t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
                            t.transform.rotation.w),
            tf2::Vector3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z));
        const tf2::Vector3 p = transform * tf2::Vector3(point.x, point.y, message->pose.position.z);
        point = {p.x(), p.y()};
      } catch (const tf2::TransformException& e) {
        return reject(format("the goal is in frame \"%s\", which tf cannot transform to \"%s\": %s",
                             frame.c_str(), s_.map_frame.c_str(), e.what()));
      }
    }
    accept_goal(point);
  }

  void accept_goal(core::Point point) {  // by value: it may be goal_->point, which this resets
    goal_.reset();
    run_.reset();
    command_.reset();
    committed_.reset();
    if (!planner_) return reject("no map yet on " + map_sub_.getTopic());
    if (const auto reason = planner_->check_destination(point)) return reject(*reason);
    std::string why;
    const auto state = measured_state(why);
    if (!state) return reject("cannot plan now: " + why);
    Goal goal;
    goal.point = point;
    goal.total_distance = std::hypot(point.x - state->pose.x, point.y - state->pose.y);
    goal.last_pose = state->pose;
    goal.best_distance = goal.total_distance;
    goal.accepted = goal.best_time = ros::Time::now();
    goal_ = goal;
    ROS_INFO("tentacles_planner: goal (%.3f, %.3f) accepted, %.2f m from the robot at (%.3f, %.3f, %.3f)",
             point.x, point.y, goal.total_distance, state->pose.x, state->pose.y, state->pose.theta);
    if (s_.mode == Mode::thesis)
      plan_once(*state);
    else
      replan();
  }

  void reject(const std::string& why) {
    ROS_WARN("tentacles_planner: goal rejected: %s", why.c_str());
    set_status("rejected", why);
  }

  /// The robot's pose in the map frame and its measured yaw rate, or why there is none now.
  std::optional<core::State> measured_state(std::string& why) {
    const ros::Time now = ros::Time::now();
    if (!planner_) {
      why = "no map on " + map_sub_.getTopic();
      return std::nullopt;
    }
    if (odom_received_.isZero()) {
      why = "no odometry on " + odom_sub_.getTopic() + " yet";
      return std::nullopt;
    }
    const double age = (now - odom_received_).toSec();
    if (age > s_.odom_timeout) {
      why = format("no odometry on %s for %.2f s (~odom_timeout = %.2f s)", odom_sub_.getTopic().c_str(), age,
                   s_.odom_timeout);
      return std::nullopt;
    }
    core::State state;
    state.yaw_rate = odom_.twist.twist.angular.z;
    ros::Time stamp = odom_.header.stamp;
    try {
      if (s_.map_frame == s_.odom_frame) {
        state.pose = pose_of(odom_.pose.pose);
      } else {
        const auto t = tf_buffer_.lookupTransform(s_.map_frame, s_.base_frame, ros::Time(0));
        const double tf_age = (now - t.header.stamp).toSec();
        if (s_.transform_timeout > 0.0 && tf_age > s_.transform_timeout) {
          why = format("the pose %s -> %s from tf is %.2f s old (~transform_timeout = %.2f s)",
                       s_.map_frame.c_str(), s_.base_frame.c_str(), tf_age, s_.transform_timeout);
          return std::nullopt;
        }
        state.pose = {t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation)};
        stamp = t.header.stamp;
      }
    } catch (const tf2::TransformException& e) {
      why = std::string("no pose from tf: ") + e.what();
      return std::nullopt;
    } catch (const core::Error& e) {
      why = std::string("no pose: ") + e.what();
      return std::nullopt;
    }
    // The pose is as old as its stamp: carry it to now at the measured speed and yaw rate, so that the
    // tentacles start where the robot is (a few centimetres at 50 Hz odometry and 0.25 m/s).
    const double dt = stamp.isZero() ? 0.0 : std::clamp((now - stamp).toSec(), 0.0, s_.odom_timeout);
    const double v = odom_.twist.twist.linear.x, heading = state.pose.theta + 0.5 * state.yaw_rate * dt;
    state.pose.x += v * dt * std::cos(heading);
    state.pose.y += v * dt * std::sin(heading);
    state.pose.theta += state.yaw_rate * dt;
    return state;
  }

  // --- planning -------------------------------------------------------------------------------------------

  void plan_once(const core::State& start) {
    const auto started = std::chrono::steady_clock::now();
    run_ = planner_->plan(start, goal_->point, s_.gains);
    const double ms = milliseconds_since(started);
    if (!run_->arrived()) {
      ROS_WARN("tentacles_planner: no plan (%s): %s", run_->status().c_str(), run_->message().c_str());
      goal_.reset();
      set_status(run_->status() == "destination_invalid" ? "rejected" : "failed",
                 run_->status() + ": " + run_->message());
      run_.reset();
      publish_zero();
      return;
    }
    if (run_->segment_count() == 0)  // already within the tolerance
      return arrive(std::hypot(goal_->point.x - start.pose.x, goal_->point.y - start.pose.y));
    shown_segment_ = -1;
    path_pub_.publish(path_msg(run_->path(s_.path_spacing), s_.map_frame, ros::Time::now()));
    ROS_INFO("tentacles_planner: planned in %.1f ms: %s", ms, run_->message().c_str());
    set_status("driving", run_->message());
  }

  void replan() {
    if (!goal_) return;
    std::string why;
    const auto state = measured_state(why);
    if (!state) {
      command_.reset();  // the control loop stops the robot and says why
      committed_.reset();
      return;
    }
    Goal& goal = *goal_;
    goal.travelled += std::hypot(state->pose.x - goal.last_pose.x, state->pose.y - goal.last_pose.y);
    goal.last_pose = state->pose;
    const double distance = std::hypot(goal.point.x - state->pose.x, goal.point.y - state->pose.y);
    if (distance <= s_.planner.arrival_tolerance) return arrive(distance);
    const ros::Time now = ros::Time::now();
    if (distance < goal.best_distance - s_.planner.min_progress) {
      goal.best_distance = distance;
      goal.best_time = now;
    } else if ((now - goal.best_time).toSec() > s_.progress_timeout) {
      return finish(
          "failed",
          format("no_progress: %.1f s without coming %.2f m nearer than %.2f m to the goal (the greedy "
                 "heuristic is stuck, e.g. behind a wall): stopping",
                 (now - goal.best_time).toSec(), s_.planner.min_progress, goal.best_distance));
    }
    const double zoom = planner_->zoom(distance, goal.total_distance);
    const bool show = marker_pub_.getNumSubscribers() > 0;
    const auto started = std::chrono::steady_clock::now();
    const core::Step step = planner_->step(*state, goal.point, zoom, goal.travelled,
                                           show ? s_.marker_points : 0, s_.path_spacing);
    const double ms = milliseconds_since(started);
    ++goal.steps;
    goal.step_ms += ms;
    goal.max_step_ms = std::max(goal.max_step_ms, ms);
    if (show) marker_pub_.publish(markers_.update(step.candidates, s_.map_frame, now));
    if (!step.chosen) {
      // Every tentacle from here is blocked. The last chosen one was checked along its whole length (and its
      // end has a way on): drive on along it while it lasts, then stop.
      if (committed_ && goal.travelled < committed_->until) {
        command_ = committed_->command;
        command_time_ = now;
        ROS_WARN_THROTTLE(
            1.0, "tentacles_planner: %s; driving on along the last feasible tentacle, %.2f m of it left",
            step.message.c_str(), committed_->until - goal.travelled);
        set_status("driving", format("on the last feasible tentacle, %.2f m to go", distance));
        return;
      }
      command_.reset();
      committed_.reset();
      ROS_WARN_THROTTLE(1.0, "tentacles_planner: %s", step.message.c_str());
      set_status("blocked", step.message);
      return;
    }
    command_ = step.command;
    command_time_ = now;
    committed_ = Commitment{step.command, goal.travelled + step.candidates[*step.chosen].checked_length};
    path_pub_.publish(path_msg(step.chosen_path, s_.map_frame, now));
    set_status("driving", format("tentacle %d, zoom %.2f, %.2f m to go", step.candidates[*step.chosen].index,
                                 zoom, distance));
  }

  void arrive(double distance) {
    if (run_) goal_->travelled = run_->progress();
    if (goal_->steps > 0)
      ROS_INFO("tentacles_planner: %d planning steps, %.2f ms on average, %.2f ms at most", goal_->steps,
               goal_->step_ms / goal_->steps, goal_->max_step_ms);
    const double seconds = (ros::Time::now() - goal_->accepted).toSec();
    finish("arrived", format("within %.3f m of the goal (tolerance %g m) after %.1f s and %.2f m", distance,
                             s_.planner.arrival_tolerance, seconds, goal_->travelled));
  }

  void finish(const std::string& status, const std::string& detail) {
    if (status == "arrived" || status == "cancelled")
      ROS_INFO("tentacles_planner: %s: %s", status.c_str(), detail.c_str());
    else
      ROS_WARN("tentacles_planner: %s: %s", status.c_str(), detail.c_str());
    goal_.reset();
    run_.reset();
    command_.reset();
    committed_.reset();
    set_status(status, detail);
    publish_zero();
    marker_pub_.publish(markers_.clear(s_.map_frame, ros::Time::now()));
  }

  // --- control --------------------------------------------------------------------------------------------

  void on_control(const ros::TimerEvent&) {
    std::string why;
    const auto state = measured_state(why);
    if (!state) {
      publish_zero();
      committed_.reset();  // once stopped, the robot no longer drives that tentacle
      if (goal_) {
        ROS_WARN_THROTTLE(1.0, "tentacles_planner: stopping: %s", why.c_str());
        if (!stopped_) set_status("stopped", why);  // once: the reason's numbers change every tick
        stopped_ = true;
      } else {
        ROS_WARN_THROTTLE(10.0, "tentacles_planner: idle, and could not drive: %s", why.c_str());
      }
      return;
    }
    if (footprint_pub_.getNumSubscribers() > 0)
      footprint_pub_.publish(
          polygon_msg(core::footprint_at(s_.robot, state->pose), s_.map_frame, ros::Time::now()));
    if (!goal_) return publish_zero();
    const bool resumed = std::exchange(stopped_, false);
    if (resumed) ROS_INFO("tentacles_planner: inputs are back: driving on");
    const double distance = std::hypot(goal_->point.x - state->pose.x, goal_->point.y - state->pose.y);
    if (distance <= s_.planner.arrival_tolerance) return arrive(distance);
    if (s_.mode == Mode::thesis) return follow(*state, distance, resumed);
    // receding_horizon: the last chosen tentacle's command, while it is fresh.
    const double max_age = std::max(3.0 / s_.replan_rate, 0.5);
    if (!command_) return publish_zero();
    const double age = (ros::Time::now() - command_time_).toSec();
    if (age > max_age) {
      ROS_WARN_THROTTLE(1.0, "tentacles_planner: stopping: the last plan is %.2f s old", age);
      return publish_zero();
    }
    drive(*command_);
  }

  void follow(const core::State& state, double distance, bool resumed) {
    const core::FollowOutput out = run_->follow(state.pose, 1.0 / s_.control_rate);
    if (out.off_path)
      return finish("failed", format("off the planned path by %.2f m (~max_path_error = %.2f m) at %.2f of "
                                     "%.2f m: stopping; send the goal again to plan anew",
                                     out.path_error, s_.gains.max_path_error, out.progress, run_->length()));
    // Past the chain's end the last tentacle goes on for up to a second, in case the robot lags the plan.
    if (out.finished && out.progress > run_->length() + run_->last_speed() * 1.0)
      return finish("failed",
                    format("drove the whole plan (%.2f m) but stopped %.3f m from the goal, outside "
                           "the tolerance of %g m",
                           run_->length(), distance, s_.planner.arrival_tolerance));
    if (out.segment != shown_segment_ || resumed) {
      shown_segment_ = out.segment;
      if (marker_pub_.getNumSubscribers() > 0)
        marker_pub_.publish(
            markers_.update(run_->candidates(out.segment, s_.marker_points), s_.map_frame, ros::Time::now()));
      set_status("driving", format("segment %d of %d (tentacle %d), %.2f of %.2f m", out.segment + 1,
                                   run_->segment_count(), run_->segment_tentacle(out.segment), out.progress,
                                   run_->length()));
    }
    drive(out.command);
  }

  void on_replan(const ros::TimerEvent&) { replan(); }

  /// A driving command. The modified tentacles assume that the yaw rate ramps at alpha; a base that turns
  /// faster would drive a tighter transient than planned, so the yaw rate is ramped here (a robot that slews
  /// at alpha itself, as the thesis model does, drives the same either way).
  void drive(core::Command command) {
    if (s_.ramp_yaw_rate) {
      const double step = s_.planner.rotational_acceleration / s_.control_rate;
      command.yaw_rate = std::clamp(command.yaw_rate, last_yaw_rate_ - step, last_yaw_rate_ + step);
    }
    last_yaw_rate_ = command.yaw_rate;
    cmd_pub_.publish(twist_of(command));
  }

  /// A stop is never ramped.
  void publish_zero() {
    last_yaw_rate_ = 0.0;
    cmd_pub_.publish(geometry_msgs::Twist());
  }

  void set_status(const std::string& status, const std::string& detail) {
    std_msgs::String message;
    message.data = status + ": " + detail;
    if (message.data == last_status_) return;
    last_status_ = message.data;
    status_pub_.publish(message);
  }

  Settings s_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher cmd_pub_, path_pub_, marker_pub_, footprint_pub_, status_pub_;
  ros::Subscriber map_sub_, odom_sub_, goal_sub_, cancel_sub_;
  ros::Timer control_timer_, replan_timer_;

  std::unique_ptr<core::Planner> planner_;  // rebuilt only when a new map arrives
  nav_msgs::Odometry odom_;
  ros::Time odom_received_;
  std::optional<Goal> goal_;
  std::optional<core::Command> command_;  // receding_horizon: the chosen tentacle's (v_k, omega_j)
  ros::Time command_time_;
  struct Commitment {
    core::Command command;
    double until = 0.0;  // Goal::travelled at the end of the tentacle's checked length [m]
  };
  std::optional<Commitment> committed_;  // receding_horizon: the last chosen tentacle
  std::unique_ptr<core::PlanRun> run_;   // thesis: the chain and its follower
  int shown_segment_ = -1;
  double last_yaw_rate_ = 0.0;  // the yaw rate last sent on cmd_vel [rad/s]
  bool stopped_ = false;        // stopped for missing inputs while a goal is active
  TentacleMarkers markers_;
  std::string last_status_;
};

}  // namespace

}  // namespace tentacles_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "tentacles_planner");
  ros::NodeHandle nh, pnh("~");
  try {
    tentacles_ros::ParamReader params(pnh);
    tentacles_ros::PlannerNode node(nh, pnh, tentacles_ros::read_settings(params));
    ros::spin();
  } catch (const tentacles_ros::ParamError& e) {
    ROS_FATAL("tentacles_planner: error: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_FATAL("tentacles_planner: internal error: %s", e.what());
    return 1;
  }
  return 0;
}
