// tentacles_planner: the modified-tentacles planner as a ROS 1 node. Every planning decision is the library's
// (its PlanningSession in receding_horizon mode: arrival, the progress window, the commitment to the last
// feasible tentacle; Planner::plan and its follower in thesis mode; the code the CLI runs, its own types);
// this file gathers the inputs, keeps the robot safe when they are missing, wrong or late, and publishes.
//
// Two threads. The control thread (the global callback queue: the control timer, odometry, goals, cancel)
// publishes cmd_vel at ~control_rate whatever the planner does. The planning thread (its own queue and
// AsyncSpinner: the map and the re-planning timer) runs the library and never holds the lock the control
// thread needs while it plans; the control thread watches its deadline and brakes when it is missed. Every
// message is checked (inputs.hpp) before use, and no exception leaves a callback.

#include <actionlib/server/action_server.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tentacles/error.hpp"
#include "tentacles/follower.hpp"
#include "tentacles/limits.hpp"
#include "tentacles/live_layer.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/session.hpp"
#include "tentacles/speed_set.hpp"
#include "tentacles_ros/convert.hpp"
#include "tentacles_ros/core.hpp"
#include "tentacles_ros/inputs.hpp"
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
  tentacles::PlannerConfig planner;
  tentacles::Robot robot;           // as it is: the published footprint
  double padding = 0.0;             // the planner keeps this far from obstacles [m]
  tentacles::Robot planning_robot;  // grown by the padding: what the tentacles are checked with
  tentacles::FollowerGains gains;
  bool unknown_is_free = false;
  double control_rate = 30.0;  // [Hz]
  double replan_rate = 10.0;   // [Hz]: receding_horizon steps; both modes pick up new goals at this rate
  double transform_timeout =
      1.0;  // the pose from tf may be this old; 0: any age [s]. Above odom_timeout, so
            // that lost odometry (which also stops tf from a simulator) is reported as such
  tentacles::SessionParams session;  // receding_horizon: the library's PlanningSession's own settings
  double step_deadline = 0.2;        // receding_horizon: a step running longer brakes the robot [s]
  double plan_deadline = 5.0;        // thesis: a plan taking longer fails the goal [s]
  double path_spacing = 0.05;        // between the poses of the published path [m]
  int marker_points = 40;            // LINE_STRIP vertices per tentacle marker
  bool ramp_yaw_rate = true;         // cmd_vel's yaw rate moves toward omega_j at no more than alpha
  bool goal_heading = false;         // issue 13 point 5: after arrival, turn to the goal's heading
  bool turns_on_the_spot = false;    // issue 13 point 5: the session may command (0, omega)
  std::string map_frame = "map", odom_frame = "odom", base_frame = "base_link";
  InputLimits limits;      // what the topics may carry
  CommandLimits commands;  // what cmd_vel may carry
  // Issue 14 point 4: laser scans on `scan` (receding_horizon), integrated into the live obstacle layer.
  bool use_scan = true;       // subscribe; the layer is used once a scan comes
  double scan_timeout = 0.5;  // an older scan is refused, and once scans came, none for this long stops [s]
  tentacles::LiveLayerParams live;   // ~live_decay_time, ~live_marking_range, ~live_clearing_range, ...
  double live_obstacles_rate = 2.0;  // the live layer on live_obstacles at most this often [Hz]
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
  s.limits.odom_timeout = p.real("odom_timeout", s.limits.odom_timeout);
  if (!(s.limits.odom_timeout > 0.0 && s.limits.odom_timeout <= 10.0))
    p.fail("odom_timeout", format("= %g: must be in (0, 10] s", s.limits.odom_timeout));
  s.transform_timeout = p.real("transform_timeout", s.transform_timeout);
  if (!(s.transform_timeout >= 0.0 && s.transform_timeout <= 60.0))
    p.fail("transform_timeout", format("= %g: must be in [0, 60] s (0: any age)", s.transform_timeout));
  // Online: no progress is judged in robot time (the library's default, infinity, counts planning steps).
  s.session.progress_timeout = p.real("progress_timeout", 30.0);
  if (!(s.session.progress_timeout > 0.0 && s.session.progress_timeout <= 3600.0))
    p.fail("progress_timeout", format("= %g: must be in (0, 3600] s", s.session.progress_timeout));
  s.step_deadline = p.real("step_deadline", s.step_deadline);
  if (!(s.step_deadline > 0.0 && s.step_deadline <= 10.0))
    p.fail("step_deadline", format("= %g: must be in (0, 10] s", s.step_deadline));
  s.plan_deadline = p.real("plan_deadline", s.plan_deadline);
  if (!(s.plan_deadline > 0.0 && s.plan_deadline <= 600.0))
    p.fail("plan_deadline", format("= %g: must be in (0, 600] s", s.plan_deadline));
  s.path_spacing = p.real("path_spacing", s.path_spacing);
  // Bounded below: each cycle publishes the tentacle's length over this many poses.
  if (!(s.path_spacing >= 0.001 && s.path_spacing <= 10.0))
    p.fail("path_spacing", format("= %g: must be in [0.001, 10] m", s.path_spacing));
  s.marker_points = p.integer("marker_points", s.marker_points);
  if (s.marker_points < 2 || s.marker_points > 1000)
    p.fail("marker_points", format("= %d: must be in 2..1000", s.marker_points));
  s.gains.lateral = p.real("lateral_gain", s.gains.lateral);
  if (!(s.gains.lateral >= 0.0 && s.gains.lateral <= 100.0))
    p.fail("lateral_gain", format("= %g: must be in [0, 100] 1/m^2", s.gains.lateral));
  s.gains.heading = p.real("heading_gain", s.gains.heading);
  if (!(s.gains.heading >= 0.0 && s.gains.heading <= 100.0))
    p.fail("heading_gain", format("= %g: must be in [0, 100] 1/m", s.gains.heading));
  s.gains.max_path_error = p.real("max_path_error", s.gains.max_path_error);
  if (!(s.gains.max_path_error > 0.0 && s.gains.max_path_error <= 10.0))
    p.fail("max_path_error", format("= %g: must be in (0, 10] m", s.gains.max_path_error));
  s.ramp_yaw_rate = p.boolean("ramp_yaw_rate", s.ramp_yaw_rate);
  s.unknown_is_free = p.boolean("unknown_is_free", s.unknown_is_free);
  s.map_frame = p.text("map_frame", s.map_frame);
  s.odom_frame = p.text("odom_frame", s.odom_frame);
  s.base_frame = p.text("base_frame", s.base_frame);
  if (s.map_frame.empty()) p.fail("map_frame", "= \"\": must name a frame");
  if (s.odom_frame.empty()) p.fail("odom_frame", "= \"\": must name a frame");
  if (s.base_frame.empty()) p.fail("base_frame", "= \"\": must name a frame");
  s.planner = read_planner_config(p);
  // The thesis mode drives the chain on control ticks: tentacle lengths in whole control periods (spec §8).
  if (s.mode == Mode::thesis) s.planner.control_period = 1.0 / s.control_rate;
  s.robot = read_robot(p);
  s.padding = p.real("footprint_padding", s.padding);
  validated([&] { s.planning_robot = padded(s.robot, s.padding); });
  // The robot may drive on along the last feasible tentacle while its footprint is within half the padding
  // of it (at least 1 cm), and only while the rest lasts until the next planning step: v_k / replan_rate.
  s.session.commitment_tolerance = std::max(0.5 * s.padding, 0.01);

  // What cmd_vel may carry: the speed set's v_k, and the tightest tentacle's yaw rate at the smallest zoom
  // plus, in thesis mode, the follower's largest correction.
  double speed = 0.0, step_yaw_rate = 0.0;
  validated([&] {
    // The fastest set that a step may plan at (issue 13 point 4 (b): faster_speed_set).
    speed = tentacles::SpeedSet(s.planner.pattern, std::max(s.planner.speed_set, s.planner.faster_speed_set))
                .speed();
    step_yaw_rate = max_step_yaw_rate(s.planner);
    // The planner as every map will build it, on one cell: a speed set above the robot's top speed is refused
    // now rather than when the first map comes.
    tentacles::Planner(prepare_map(tentacles::OccupancyGrid(tentacles::GridInfo{1, 1, 0.05, {}}), false),
                       s.planning_robot, s.planner);
  });
  s.commands.max_speed = speed;
  s.session.min_commitment_length = speed / s.replan_rate;
  // Issue 13 point 5: the goal's heading as the goal heading, reached by a turn on the spot after arrival.
  s.goal_heading = p.boolean("goal_heading", s.goal_heading);
  const bool turns = s.mode == Mode::receding_horizon &&
                     (s.planner.pivot_recovery || s.planner.final_approach_distance > 0.0 || s.goal_heading);
  if (turns) step_yaw_rate = std::max(step_yaw_rate, s.planner.pivot_yaw_rate);
  s.turns_on_the_spot = turns;
  // Issue 13 points 5 and 7: the session's straight reverse, (-reverse_speed, 0), part of its recovery
  // (pivot_recovery) and off unless reverse_distance is set; the thesis mode only follows its chain forward.
  if (s.mode == Mode::receding_horizon && s.planner.pivot_recovery && s.planner.reverse_distance > 0.0)
    s.commands.max_reverse_speed = s.planner.reverse_speed;
  validated([&] { tentacles::validate(s.session); });
  s.commands.max_yaw_rate =
      step_yaw_rate +
      (s.mode == Mode::thesis ? speed * (s.gains.lateral * s.gains.max_path_error + s.gains.heading) : 0.0);
  // What the odometry may carry: by default twice what the node commands. A measurement beyond that is a
  // broken sensor or a robot that something else drives, not one this planner can plan for.
  // Never above the library's range either: the planner could not plan from such a state.
  const double top_speed = tentacles::kMaxSpeed, top_yaw_rate = tentacles::kMaxYawRate;
  s.limits.max_speed = p.real("max_speed", std::min(2.0 * s.commands.max_speed, top_speed));
  if (!(s.limits.max_speed >= s.commands.max_speed && s.limits.max_speed <= top_speed))
    p.fail("max_speed", format("= %g: must be in [v_k = %g, %g] m/s", s.limits.max_speed, speed, top_speed));
  s.limits.max_yaw_rate = p.real("max_yaw_rate", std::min(2.0 * s.commands.max_yaw_rate, top_yaw_rate));
  if (!(s.limits.max_yaw_rate >= s.commands.max_yaw_rate && s.limits.max_yaw_rate <= top_yaw_rate))
    p.fail("max_yaw_rate", format("= %g: must be in [%g (the fastest yaw rate the node commands), %g] rad/s",
                                  s.limits.max_yaw_rate, s.commands.max_yaw_rate, top_yaw_rate));
  s.limits.max_pose_jump = p.real("max_pose_jump", s.limits.max_pose_jump);
  if (!(s.limits.max_pose_jump >= 0.0 && s.limits.max_pose_jump <= 1000.0))
    p.fail("max_pose_jump", format("= %g: must be in [0, 1000] m", s.limits.max_pose_jump));
  s.limits.max_heading_jump = p.real("max_heading_jump", s.limits.max_heading_jump);
  if (!(s.limits.max_heading_jump >= 0.0 && s.limits.max_heading_jump <= 7.0))
    p.fail("max_heading_jump", format("= %g: must be in [0, 7] rad", s.limits.max_heading_jump));
  // Issue 14 point 4.
  s.use_scan = p.boolean("use_scan", s.use_scan);
  s.scan_timeout = p.real("scan_timeout", s.scan_timeout);
  if (!(s.scan_timeout > 0.0 && s.scan_timeout <= 10.0))
    p.fail("scan_timeout", format("= %g: must be in (0, 10] s", s.scan_timeout));
  s.live.decay_time = p.real("live_decay_time", s.live.decay_time);
  s.live.marking_range = p.real("live_marking_range", s.live.marking_range);
  s.live.clearing_range = p.real("live_clearing_range", s.live.clearing_range);
  s.live.distance_cap = p.real("live_distance_cap", s.live.distance_cap);
  try {  // the library's message names live.<field>; the parameter is ~live_<field>
    tentacles::validate(s.live);
  } catch (const tentacles::InvalidArgument& e) {
    std::string what = e.what();
    if (what.rfind("live.", 0) == 0) what = what.substr(5);
    throw ParamError("~live_" + what);
  }
  s.live_obstacles_rate = p.real("live_obstacles_rate", s.live_obstacles_rate);
  if (!(s.live_obstacles_rate > 0.0 && s.live_obstacles_rate <= 100.0))
    p.fail("live_obstacles_rate", format("= %g: must be in (0, 100] Hz", s.live_obstacles_rate));
  const int max_map_cells = p.integer("max_map_cells", static_cast<int>(s.limits.max_map_cells));
  if (max_map_cells < 1 || max_map_cells > 200'000'000)
    p.fail("max_map_cells", format("= %d: must be in 1..200000000", max_map_cells));
  s.limits.max_map_cells = static_cast<std::size_t>(max_map_cells);
  p.check_no_others();
  return s;
}

using MoveBaseServer = actionlib::ActionServer<move_base_msgs::MoveBaseAction>;

/// A job for the planning thread's callback queue.
class Job : public ros::CallbackInterface {
 public:
  explicit Job(std::function<void()> work) : work_(std::move(work)) {}
  CallResult call() override {
    work_();
    return Success;
  }

 private:
  std::function<void()> work_;
};

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, Settings settings)
      : s_(std::move(settings)),
        tf_listener_(tf_buffer_),
        planning_nh_(nh),
        odom_tracker_(s_.limits),
        tf_tracker_(s_.limits) {
    planning_nh_.setCallbackQueue(&planning_queue_);
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    path_pub_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("tentacles", 1, true);
    footprint_pub_ = nh.advertise<geometry_msgs::PolygonStamped>("footprint", 1);
    status_pub_ = pnh.advertise<std_msgs::String>("status", 1, true);
    diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1);
    // The control thread: everything that must answer within a control period.
    odom_sub_ = nh.subscribe("odom", 10, &PlannerNode::on_odom, this);
    goal_sub_ = nh.subscribe("/move_base_simple/goal", 1, &PlannerNode::on_goal, this);
    cancel_sub_ = pnh.subscribe("cancel", 1, &PlannerNode::on_cancel, this);
    // Issue 14 point 4: move_base's action beside its simple goal, on the control thread's queue like them.
    action_server_ = std::make_unique<MoveBaseServer>(
        nh, "move_base", [this](MoveBaseServer::GoalHandle gh) { on_action_goal(gh); },
        [this](MoveBaseServer::GoalHandle gh) { on_action_cancel(gh); }, false);
    action_server_->start();
    control_timer_ = nh.createTimer(ros::Duration(1.0 / s_.control_rate), &PlannerNode::on_control, this);
    // The planning thread: the map (building a collision map takes milliseconds to seconds) and the library.
    map_sub_ = planning_nh_.subscribe("map", 1, &PlannerNode::on_map, this);
    // Issue 14 point 4: scans on the planning thread, which owns the live layer; each is planned on at once.
    if (s_.use_scan && s_.mode == Mode::receding_horizon) {
      scan_sub_ = planning_nh_.subscribe("scan", 5, &PlannerNode::on_scan, this);
      live_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("live_obstacles", 1, true);
    }
    replan_timer_ =
        planning_nh_.createTimer(ros::Duration(1.0 / s_.replan_rate), &PlannerNode::on_replan, this);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      set_status("idle", "waiting for a map, odometry and a goal");
    }
    std::string replanning =
        s_.mode == Mode::receding_horizon ? format(", re-planning at %g Hz", s_.replan_rate) : "";
    if (s_.commands.max_reverse_speed > 0.0)
      replanning += format(", recovery reverses up to %g m at %g m/s", s_.planner.reverse_distance,
                           s_.planner.reverse_speed);
    ROS_INFO(
        "tentacles_planner: %s mode, %s tentacles, speed set %d (%.3f m/s), alpha %g rad/s^2, robot %s "
        "padded by %g m, control at %g Hz%s; odometry accepted up to %g m/s and %g rad/s",
        s_.mode == Mode::thesis ? "thesis" : "receding_horizon",
        std::string(tentacles::to_string(s_.planner.method)).c_str(), s_.planner.speed_set,
        s_.commands.max_speed, s_.robot.rotational_acceleration, s_.robot.name.c_str(), s_.padding,
        s_.control_rate, replanning.c_str(), s_.limits.max_speed, s_.limits.max_yaw_rate);
  }

  ros::CallbackQueue& planning_queue() { return planning_queue_; }

 private:
  struct Goal {
    std::uint64_t generation = 0;  // generation_ when it was accepted
    tentacles::Vec2 point;
    ros::Time accepted;
    // receding_horizon: the library's loop for this goal. Called by one thread at a time: the planning
    // thread while in_flight_ is set, else either thread under mutex_.
    std::shared_ptr<GoalSession> session;
    int steps = 0;                            // receding_horizon: planning updates ...
    double step_ms = 0.0, max_step_ms = 0.0;  // ... their total and longest wall time
  };
  /// A goal that passed the message checks, waiting for the planning thread to check it against the map.
  struct Pending {
    std::uint64_t generation = 0;
    tentacles::Vec2 point;
    double yaw = 0.0;  // the goal's heading in the map frame [rad]
  };
  /// The robot's state as the control thread last measured it, for the planning thread.
  struct Measured {
    tentacles::MotionState state;
    double speed = 0.0;  // [m/s]
    ros::Time time;
  };
  /// Thesis mode: the chain Planner::plan made once, and its follower.
  struct ThesisRun {
    tentacles::PlanResult plan;
    std::optional<tentacles::PlanFollower> follower;  // when it arrived with at least one segment
  };
  /// The library call running on the planning thread.
  struct InFlight {
    std::uint64_t generation = 0;
    ros::Time started;
    bool missed = false;  // the control thread found it past its deadline
  };
  struct Refusals {
    std::uint64_t count = 0;
    std::string last;
    std::chrono::steady_clock::time_point warned;
  };
  struct Statistics {
    std::map<std::string, Refusals> refused;  // per input: odometry, transform, map, goal
    std::uint64_t jumps = 0, missed_deadlines = 0, late_results = 0, bad_commands = 0, callback_errors = 0;
    std::uint64_t steps = 0, plans = 0, control_ticks = 0;
    std::uint64_t reverse_commands = 0;  // cmd_vel messages of the recovery's reverse
    double max_step_ms = 0.0, total_step_ms = 0.0;
    double max_command_gap = 0.0;  // the longest ROS-time gap between two cmd_vel messages [s]
    // Issue 14 points 4 and 5: scans integrated, the time it took [ms], the live marks, and from a scan's
    // arrival to the first cmd_vel planned on it [ms] (wall time).
    std::uint64_t scans = 0, scan_latencies = 0;
    std::size_t live_marks = 0;
    double total_integrate_ms = 0.0, max_integrate_ms = 0.0;
    double total_scan_latency_ms = 0.0, max_scan_latency_ms = 0.0, last_scan_latency_ms = 0.0;
    ros::Time max_command_gap_at, last_command;
    std::string last_error;
  };

  // --- boundaries ------------------------------------------------------------------------------------------

  /// Runs a callback's body; whatever it throws, the chair is stopped, the goal dropped with the reason, and
  /// the node goes on.
  template <class F>
  void guarded(const char* where, F&& body) {
    try {
      body();
      return;
    } catch (const std::exception& e) {
      callback_failed(where, e.what());
    } catch (...) {
      callback_failed(where, "an exception that is not a std::exception");
    }
  }

  void callback_failed(const char* where, const char* what) noexcept {
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.callback_errors;
      stats_.last_error = std::string(where) + ": " + what;
      ROS_ERROR("tentacles_planner: internal error in %s: %s: stopping", where, what);
      if (goal_)
        finish("failed", format("internal error in %s: %s: stopping; the node goes on", where, what));
      else
        publish_zero();
    } catch (...) {
      // Nothing more can be done here; the control loop publishes zero until a goal is accepted again.
    }
  }

  /// Counts a refused message and warns about it at most once a second per input.
  void refuse(const std::string& input, const std::string& why, bool error = false) {
    Refusals& r = stats_.refused[input];
    ++r.count;
    r.last = why;
    const auto now = std::chrono::steady_clock::now();
    if (now - r.warned < std::chrono::seconds(1)) return;
    r.warned = now;
    if (error)
      ROS_ERROR("tentacles_planner: %s refused (%llu so far): %s", input.c_str(),
                static_cast<unsigned long long>(r.count), why.c_str());
    else
      ROS_WARN("tentacles_planner: %s refused (%llu so far): %s", input.c_str(),
               static_cast<unsigned long long>(r.count), why.c_str());
  }

  // --- inputs (control thread) -----------------------------------------------------------------------------

  void on_odom(const nav_msgs::Odometry::ConstPtr& message) {
    guarded("the odometry callback", [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      const Checked<OdometryInput> odom =
          check_odometry(*message, s_.limits, s_.odom_frame, ros::Time::now().toSec());
      if (!odom) return refuse("odometry", odom.reason);
      const PoseTracker::Update update = odom_tracker_.update(odom.value->pose);
      if (update.verdict == PoseTracker::Verdict::refused) return refuse("odometry", update.reason);
      if (update.verdict == PoseTracker::Verdict::jumped && pose_from_odometry())
        pose_jumped("odometry", update);
      odom_ = *odom.value;
    });
  }

  void on_cancel(const std_msgs::Empty::ConstPtr&) {
    guarded("the cancel callback", [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      const bool waiting = pending_.has_value();
      pending_.reset();
      ++generation_;
      if (goal_ || waiting) finish("cancelled", "the goal was cancelled on ~cancel");
    });
  }

  void on_goal(const geometry_msgs::PoseStamped::ConstPtr& message) {
    guarded("the goal callback", [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      end_action(ActionEnd::preempted, "preempted by a goal on " + goal_sub_.getTopic());
      take_goal(*message);
    });
  }

  // Issue 14 point 4: the MoveBase action. A goal is accepted at once (as move_base's SimpleActionServer
  // does) and then handled as a goal on /move_base_simple/goal; it ends succeeded (arrived), aborted
  // (rejected or failed, the status text saying why) or, cancelled or replaced by a newer goal of either
  // kind, preempted.
  void on_action_goal(MoveBaseServer::GoalHandle gh) {
    guarded("the MoveBase goal callback", [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      end_action(ActionEnd::preempted, "preempted by a new MoveBase goal");
      gh.setAccepted("accepted: checking it against the map");
      action_goal_ = gh;
      take_goal(gh.getGoal()->target_pose);
    });
  }

  void on_action_cancel(MoveBaseServer::GoalHandle gh) {
    guarded("the MoveBase cancel callback", [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!action_goal_ || *action_goal_ != gh) {
        gh.setCanceled(move_base_msgs::MoveBaseResult(), "cancelled: it was no longer being driven");
        return;
      }
      const bool waiting = pending_.has_value();
      pending_.reset();
      ++generation_;
      if (goal_ || waiting)
        finish("cancelled", "the MoveBase goal was cancelled");
      else
        end_action(ActionEnd::preempted, "cancelled: the MoveBase goal was cancelled");
    });
  }

  enum class ActionEnd { succeeded, aborted, preempted };
  /// Ends the MoveBase goal being driven, if there is one, with the status text. Under the lock (actionlib's
  /// own lock is taken after ours, never before: it calls back without holding it).
  void end_action(ActionEnd end, const std::string& text) {
    if (!action_goal_) return;
    MoveBaseServer::GoalHandle gh = *action_goal_;
    action_goal_.reset();
    const move_base_msgs::MoveBaseResult result;
    switch (end) {
      case ActionEnd::succeeded:
        return gh.setSucceeded(result, text);
      case ActionEnd::aborted:
        return gh.setAborted(result, text);
      case ActionEnd::preempted:
        return gh.setCanceled(result, text);
    }
  }

  /// A goal from either interface, under the lock: it ends the one being driven, is checked, and waits for
  /// the planning thread.
  void take_goal(const geometry_msgs::PoseStamped& message) {
    // Whatever it turns out to be, a new goal ends the one being driven.
    pending_.reset();
    ++generation_;
    if (goal_) {
      ROS_INFO("tentacles_planner: the goal (%.3f, %.3f) is replaced by a new one", goal_->point.x,
               goal_->point.y);
      drop_goal();
      publish_zero();
    }
    const Checked<GoalInput> goal = check_goal(message);
    if (!goal) return reject(goal.reason);
    tentacles::Vec2 point = goal.value->point;
    double yaw = goal.value->yaw;
    const std::string frame = goal.value->frame.empty() ? s_.map_frame : goal.value->frame;
    if (frame != s_.map_frame) {
      geometry_msgs::TransformStamped t;
      try {
        t = tf_buffer_.lookupTransform(s_.map_frame, frame, ros::Time(0));
      } catch (const tf2::TransformException& e) {
        return reject(format("the goal is in frame \"%s\", which tf cannot transform to \"%s\": %s",
                             frame.c_str(), s_.map_frame.c_str(), e.what()));
      }
      const Checked<StampedPose> checked = check_transform(t, ros::Time::now().toSec(), 0.0, true);
      if (!checked)
        return reject(format("the transform %s -> %s is refused: %s", s_.map_frame.c_str(), frame.c_str(),
                             checked.reason.c_str()));
      const tf2::Transform transform(
          tf2::Quaternion(t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
                          t.transform.rotation.w),
          tf2::Vector3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z));
      const tf2::Vector3 p = transform * tf2::Vector3(point.x, point.y, message.pose.position.z);
      point = {p.x(), p.y()};
      yaw += yaw_of(t.transform.rotation);
      if (!(std::abs(point.x) <= kMaxCoordinate && std::abs(point.y) <= kMaxCoordinate))
        return reject(format("the goal is at (%g, %g) in \"%s\": must be within %g m of the origin", point.x,
                             point.y, s_.map_frame.c_str(), kMaxCoordinate));
    }
    pending_ = Pending{generation_, point, yaw};
    // The planning thread checks it against the map; wake it now rather than at its next tick.
    planning_queue_.addCallback(boost::make_shared<Job>([this] { on_pending(); }));
  }

  // --- inputs and planning (planning thread)
  // ----------------------------------------------------------------

  void on_map(const SerializedGrid::ConstPtr& serialized) {
    guarded("the map callback", [&] {
      const Checked<nav_msgs::OccupancyGrid> message =
          deserialize_grid(serialized->bytes.data(), serialized->bytes.size());
      if (!message) {
        std::lock_guard<std::mutex> lock(mutex_);
        refuse("map", message.reason);
        ROS_ERROR("tentacles_planner: map ignored: %s", message.reason.c_str());
        return;
      }
      const nav_msgs::MapMetaData& info = message.value->info;
      const Checked<MapInput> map = check_map(*message.value, s_.limits, s_.map_frame, map_stamp_);
      if (!map) {
        std::lock_guard<std::mutex> lock(mutex_);
        refuse("map", map.reason);
        ROS_ERROR("tentacles_planner: map ignored: %s", map.reason.c_str());
        return;
      }
      std::shared_ptr<const tentacles::Planner> planner;
      std::shared_ptr<const tentacles::CollisionMap> static_map;
      const auto started = std::chrono::steady_clock::now();
      try {
        static_map = prepare_map(map.value->grid, s_.unknown_is_free);
        planner = std::make_shared<const tentacles::Planner>(static_map, s_.planning_robot, s_.planner);
      } catch (const tentacles::InvalidArgument& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        refuse("map", e.what());
        ROS_ERROR("tentacles_planner: map ignored: %s", e.what());
        return;
      }
      ROS_INFO("tentacles_planner: map of %u x %u cells at %g m/cell, prepared in %.1f ms", info.width,
               info.height, info.resolution, milliseconds_since(started));
      // Issue 13: the route to the goal being driven, on the new map, built here rather than in the next
      // step.
      std::optional<tentacles::Vec2> driven_to;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (goal_ && goal_->session) driven_to = goal_->point;
      }
      if (driven_to) planner->route(*driven_to);
      planner_ = std::move(planner);
      static_map_ = std::move(static_map);
      live_
          .reset();  // issue 14 point 4: built on the new map at the next scan; the marks go with the old one
      map_stamp_ = map.value->stamp;
      std::optional<Pending> again;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        have_map_ = true;
        if (!goal_) return;
        // The receding horizon's session goes on over the new map: the last chosen tentacle, checked on the
        // old one, is driven on only where the new map leaves its rest free.
        if (goal_->session) {
          goal_->session->planner = *planner_;
          goal_->session->live_map.reset();
          goal_->session->session.refresh_route();  // a cache hit when it is the goal built for above
        }
        // The thesis mode's chain was checked on the old map: it is planned anew from where the robot is.
        // The receding horizon plans on the new map from its next step, now.
        if (s_.mode == Mode::thesis) {
          again = Pending{++generation_, goal_->point};
          drop_goal();
          publish_zero();
          pending_ = again;
        }
      }
      if (again)
        on_pending();
      else
        step();
    });
  }

  /// Issue 14 point 4: a laser scan, checked, placed at the laser's pose in the map frame at its stamp (tf),
  /// integrated into the live layer, and planned on at once. A scan that is refused (bad, stale, or without a
  /// transform) is dropped with a one-line error naming the field and its value, and counted; once scans have
  /// come, none for ~scan_timeout stops the robot (measured_state).
  void on_scan(const SerializedScan::ConstPtr& serialized) {
    guarded("the scan callback", [&] {
      const auto arrived = std::chrono::steady_clock::now();
      const double now = ros::Time::now().toSec();
      const Checked<sensor_msgs::LaserScan> deserialized =
          deserialize_scan(serialized->bytes.data(), serialized->bytes.size());
      if (!deserialized) return refuse_scan(deserialized.reason);
      const sensor_msgs::LaserScan* const message = &*deserialized.value;
      const Checked<ScanInput> in = check_scan(*message, now, s_.scan_timeout);
      if (!in) return refuse_scan(in.reason);
      if (!static_map_) return;  // no map yet: nothing to merge it with
      geometry_msgs::TransformStamped t;
      try {
        // The transform at the scan's stamp; the odometry's tf of that instant may come a little after it.
        t = tf_buffer_.lookupTransform(s_.map_frame, in.value->frame, message->header.stamp,
                                       ros::Duration(0.1));
      } catch (const tf2::TransformException& e) {
        return refuse_scan(format("no transform %s -> %s at header.stamp = %.3f: %s", s_.map_frame.c_str(),
                                  in.value->frame.c_str(), in.value->stamp, e.what()));
      }
      const Checked<StampedPose> sensor = check_transform(t, now, s_.scan_timeout, false);
      if (!sensor)
        return refuse_scan(format("the transform %s -> %s is refused: %s", s_.map_frame.c_str(),
                                  in.value->frame.c_str(), sensor.reason.c_str()));
      const auto integrating = std::chrono::steady_clock::now();
      try {
        const tentacles::RangeScan scan = range_scan(*in.value, sensor.value->pose);
        if (!live_) {
          live_ = std::make_unique<tentacles::LiveObstacleLayer>(static_map_, s_.live);  // shares the map
          ROS_INFO("tentacles_planner: laser scans on %s: planning on the map and the live obstacle layer",
                   scan_sub_.getTopic().c_str());
        }
        live_->integrate(scan);
      } catch (const tentacles::InvalidArgument& e) {
        return refuse_scan(e.what());
      }
      const double integrate_ms = milliseconds_since(integrating);
      if (live_pub_.getNumSubscribers() > 0 &&
          (last_live_publish_.isZero() ||
           (ros::Time::now() - last_live_publish_).toSec() >= 1.0 / s_.live_obstacles_rate)) {
        last_live_publish_ = ros::Time::now();
        live_pub_.publish(grid_msg(live_->live_grid(), s_.map_frame, message->header.stamp));
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        last_scan_ = in.value->stamp;
        if (goal_ && goal_->session) scan_arrived_ = arrived;
        ++stats_.scans;
        stats_.live_marks = live_->live_marks();
        stats_.total_integrate_ms += integrate_ms;
        stats_.max_integrate_ms = std::max(stats_.max_integrate_ms, integrate_ms);
      }
      step();
    });
  }

  void refuse_scan(const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex_);
    refuse("scan", why, true);
  }

  void on_replan(const ros::TimerEvent&) {
    guarded("the planning timer", [&] {
      on_pending_unguarded();
      if (s_.mode == Mode::receding_horizon) step();
    });
  }

  void on_pending() {
    guarded("goal acceptance", [&] { on_pending_unguarded(); });
  }

  /// A pending goal: checked against the map and the robot's state, then accepted (and planned) or rejected.
  void on_pending_unguarded() {
    Pending pending;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pending_) return;
      pending = *pending_;
      pending_.reset();
      if (!planner_) return reject("no map yet on " + map_sub_.getTopic());
    }
    const tentacles::DestinationCheck destination = planner_->check_destination(pending.point);
    // Issue 13: the route (heuristic route) is built here, on the planning thread and without the lock, not
    // in the session's constructor under the lock nor in the first planning step (~step_deadline).
    if (destination.valid) planner_->route(pending.point);
    std::unique_lock<std::mutex> lock(mutex_);
    if (generation_ != pending.generation) return;  // cancelled or replaced meanwhile
    if (!destination.valid) return reject(destination.reason);
    const std::optional<Measured> measured = fresh_measurement();
    if (!measured) return reject("cannot plan now: " + last_why_);
    Goal goal;
    goal.generation = pending.generation;
    goal.point = pending.point;
    goal.accepted = ros::Time::now();
    const double distance =
        std::hypot(goal.point.x - measured->state.pose.x, goal.point.y - measured->state.pose.y);
    if (s_.mode == Mode::receding_horizon) {
      try {
        tentacles::SessionParams params = s_.session;
        if (s_.goal_heading) params.goal_yaw = pending.yaw;
        goal.session = std::make_shared<GoalSession>(*planner_, goal.point, measured->state, params);
      } catch (const tentacles::InvalidArgument& e) {
        return reject(std::string("cannot plan from the measured state: ") + e.what());
      }
      if (goal.session->session.status() == tentacles::SessionStatus::destination_invalid)
        return reject("the planner refused the goal");
    }
    goal_ = std::move(goal);
    ROS_INFO("tentacles_planner: goal (%.3f, %.3f) accepted, %.2f m from the robot at (%.3f, %.3f, %.3f)",
             goal_->point.x, goal_->point.y, distance, measured->state.pose.x, measured->state.pose.y,
             measured->state.pose.theta);
    if (s_.mode == Mode::thesis) {
      set_status("driving", "planning the chain");
      plan_thesis(lock, measured->state);
    } else {
      set_status("driving", format("goal accepted, %.2f m to go", distance));
    }
  }

  /// The control thread's last measured state carried to now, when it is at most two control periods old;
  /// else measured now (a map or a goal that came between two control ticks). Under the lock.
  std::optional<Measured> fresh_measurement() {
    const ros::Time now = ros::Time::now();
    if (measured_) {
      const double dt = (now - measured_->time).toSec();
      if (dt >= -0.01 && dt <= 2.0 / s_.control_rate + 0.05) {
        Measured m = *measured_;
        carry(m.state, m.speed, std::max(dt, 0.0));
        m.time = now;
        return m;
      }
    }
    std::string why;
    const std::optional<tentacles::MotionState> state = measured_state(now, why);
    if (!state) {
      last_why_ = why;
      return std::nullopt;
    }
    return Measured{*state, odom_->speed, now};
  }

  /// Thesis mode: Planner::plan, without the lock, under ~plan_deadline.
  void plan_thesis(std::unique_lock<std::mutex>& lock, const tentacles::MotionState& start) {
    const std::uint64_t generation = goal_->generation;
    const tentacles::Vec2 point = goal_->point;
    in_flight_ = InFlight{generation, ros::Time::now(), false};
    lock.unlock();
    const auto started = std::chrono::steady_clock::now();
    auto run = std::make_unique<ThesisRun>();
    try {
      run->plan = planner_->plan(start, point);
      if (run->plan.status == tentacles::PlanStatus::arrived && !run->plan.segments.empty())
        run->follower.emplace(run->plan, start, s_.gains);
    } catch (...) {
      lock.lock();
      in_flight_.reset();
      throw;
    }
    const double ms = milliseconds_since(started);
    lock.lock();
    watch_deadline(ros::Time::now());  // a plan that ended between two control ticks is held to it too
    in_flight_.reset();
    ++stats_.plans;
    if (!goal_ || goal_->generation != generation) {
      ++stats_.late_results;
      return;  // cancelled, replaced, or failed for the missed deadline
    }
    const tentacles::PlanResult& plan = run->plan;
    if (plan.status != tentacles::PlanStatus::arrived) {
      const std::string name(tentacles::to_string(plan.status));
      ROS_WARN("tentacles_planner: no plan (%s): %s", name.c_str(), plan.message.c_str());
      const std::string status =
          plan.status == tentacles::PlanStatus::destination_invalid ? "rejected" : "failed";
      drop_goal();
      set_status(status, name + ": " + plan.message);
      publish_zero();
      return;
    }
    if (plan.segments.empty())  // already within the tolerance
      return arrive(std::hypot(point.x - start.pose.x, point.y - start.pose.y), 0.0);
    const std::vector<tentacles::PathPoint> points = tentacles::path_points(plan, start, s_.path_spacing);
    std::vector<tentacles::Pose> path;
    path.reserve(points.size());
    for (const tentacles::PathPoint& q : points) path.push_back({q.x, q.y, q.theta});
    run_ = std::move(run);
    shown_segment_ = -1;
    path_pub_.publish(path_msg(path, s_.map_frame, ros::Time::now()));
    ROS_INFO("tentacles_planner: planned in %.1f ms: %s", ms, run_->plan.message.c_str());
    set_status("driving", run_->plan.message);
  }

  /// Receding horizon: one planning update of the goal's session from the measured state, without the lock,
  /// under ~step_deadline. The session decides; this publishes what it decided.
  void step() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!goal_ || !goal_->session || (in_flight_ && in_flight_->generation == goal_->generation)) return;
    const std::optional<Measured> measured = fresh_measurement();
    if (!measured) {
      command_.reset();  // the control loop stops the robot and says why
      return;
    }
    if (!goal_) return;  // measuring found the pose jumped, and dropped the goal
    const std::shared_ptr<GoalSession> session = goal_->session;
    const std::uint64_t generation = goal_->generation;
    const ros::Time now = ros::Time::now();
    const bool show = marker_pub_.getNumSubscribers() > 0;
    in_flight_ = InFlight{generation, now, false};
    // Issue 14 point 4: this step plans on every scan integrated so far; the first cmd_vel after it is the
    // first that reflects the latest one.
    const std::optional<std::chrono::steady_clock::time_point> scan_arrived =
        std::exchange(scan_arrived_, {});
    lock.unlock();

    const auto started = std::chrono::steady_clock::now();
    tentacles::SessionUpdate update;
    std::string refused;  // the library refused the update's input (a clock that went back)
    try {
      // Issue 14 point 4: on the static map and the live marks, when scans come (the session is the planning
      // thread's while the step is in flight).
      if (live_) {
        std::shared_ptr<const tentacles::CollisionMap> merged = live_->merged();
        if (merged != session->live_map) {
          session->planner = planner_->with_map(merged);
          session->live_map = std::move(merged);
        }
      }
      update = session->session.update(input(*measured, now, true));
    } catch (const tentacles::InvalidArgument& e) {
      refused = e.what();
    } catch (...) {
      lock.lock();
      in_flight_.reset();
      throw;
    }
    const double ms = milliseconds_since(started);

    lock.lock();
    watch_deadline(ros::Time::now());  // a step that ended between two control ticks is held to it too
    const bool missed = in_flight_ && in_flight_->missed;
    in_flight_.reset();
    ++stats_.steps;
    stats_.total_step_ms += ms;
    stats_.max_step_ms = std::max(stats_.max_step_ms, ms);
    if (!goal_ || goal_->generation != generation || missed) {
      // Its state is old: the robot has been braked (missed) or the goal is another one now.
      ++stats_.late_results;
      return;
    }
    if (!refused.empty()) return finish("failed", "the planning session refused the update: " + refused);
    if (scan_arrived) scan_reflected_ = scan_arrived;
    ++goal_->steps;
    goal_->step_ms += ms;
    goal_->max_step_ms = std::max(goal_->max_step_ms, ms);
    if (show && update.step)
      marker_pub_.publish(markers_.update(*update.step, s_.marker_points, s_.map_frame, now));
    publish_decision(update, measured->state, now);
  }

  static tentacles::SessionInput input(const Measured& measured, const ros::Time& now, bool plan) {
    tentacles::SessionInput in;
    in.time = now.toSec();
    in.measured = measured.state;
    in.measured_speed = measured.speed;
    in.plan = plan;
    return in;
  }

  /// What the session decided, on cmd_vel (through the control loop), ~status and the path.
  void publish_decision(const tentacles::SessionUpdate& update, const tentacles::MotionState& measured,
                        const ros::Time& now) {
    const std::string name(tentacles::to_string(update.status));
    switch (update.status) {
      case tentacles::SessionStatus::driving:
        command_ = update.command;
        command_time_ = ros::Time::now();
        // The tentacle driven, its part that counts.
        if (update.step && update.tentacle)
          path_pub_.publish(path_msg(
              update.tentacle->sample(s_.path_spacing, update.checked_length, tentacles::SampleSpacing::even),
              s_.map_frame, now));
        return set_status("driving", update.message);
      case tentacles::SessionStatus::committed:
        command_ = update.command;
        command_time_ = ros::Time::now();
        ROS_WARN_THROTTLE(1.0, "tentacles_planner: %s", update.message.c_str());
        return set_status("driving", update.message);
      case tentacles::SessionStatus::recovering:  // issue 13 point 5: a turn on the spot, (0, ω), or a stop
      case tentacles::SessionStatus::turning:
        // (0, ω), the straight reverse (-reverse_speed, 0) swept free behind the measured pose by this very
        // update, or a stop (never ramped) before either
        if (update.command.yaw_rate != 0.0 || update.command.speed < 0.0)
          command_ = update.command;
        else
          command_.reset();
        command_time_ = ros::Time::now();
        if (update.status == tentacles::SessionStatus::recovering)
          ROS_WARN_THROTTLE(1.0, "tentacles_planner: %s", update.message.c_str());
        return set_status(name, update.message);
      case tentacles::SessionStatus::arrived:
        return arrive(measured);
      case tentacles::SessionStatus::blocked:
        command_.reset();
        ROS_WARN_THROTTLE(1.0, "tentacles_planner: %s", update.message.c_str());
        return set_status("blocked", update.message);
      case tentacles::SessionStatus::unusable_measurement:
        command_.reset();
        ROS_WARN_THROTTLE(1.0, "tentacles_planner: %s", update.message.c_str());
        return set_status("stopped", "the measured state is out of the planner's range: " + update.message);
      case tentacles::SessionStatus::no_progress:
      case tentacles::SessionStatus::iteration_limit:
      case tentacles::SessionStatus::destination_invalid:
        return finish("failed", name + ": " + update.message + ": stopping");
    }
  }

  // --- goals (either thread, under the lock) ---------------------------------------------------------------

  void reject(const std::string& why) {
    Refusals& r = stats_.refused["goal"];  // counted, and warned about below, every time
    ++r.count;
    r.last = why;
    ROS_WARN("tentacles_planner: goal rejected: %s", why.c_str());
    set_status("rejected", why, Repeat::always);
  }

  void drop_goal() {
    goal_.reset();
    run_.reset();
    command_.reset();
  }

  /// Receding horizon: the session found the measured state within the tolerance.
  void arrive(const tentacles::MotionState& measured) {
    arrive(std::hypot(goal_->point.x - measured.pose.x, goal_->point.y - measured.pose.y),
           goal_->session->session.travelled());
  }

  void arrive(double distance, double travelled) {
    if (goal_->steps > 0)
      ROS_INFO("tentacles_planner: %d planning steps, %.2f ms on average, %.2f ms at most", goal_->steps,
               goal_->step_ms / goal_->steps, goal_->max_step_ms);
    const double seconds = (ros::Time::now() - goal_->accepted).toSec();
    finish("arrived", format("within %.3f m of the goal (tolerance %g m) after %.1f s and %.2f m", distance,
                             s_.planner.arrival_tolerance, seconds, travelled));
  }

  void finish(const std::string& status, const std::string& detail) {
    if (status == "arrived" || status == "cancelled")
      ROS_INFO("tentacles_planner: %s: %s", status.c_str(), detail.c_str());
    else
      ROS_WARN("tentacles_planner: %s: %s", status.c_str(), detail.c_str());
    ++generation_;
    drop_goal();
    set_status(status, detail, Repeat::always);
    publish_zero();
    marker_pub_.publish(markers_.clear(s_.map_frame, ros::Time::now()));
  }

  /// A pose source jumped, and the jump held: whatever was planned was for a pose the robot no longer has.
  void pose_jumped(const std::string& source, const PoseTracker::Update& update) {
    ++stats_.jumps;
    if (goal_)
      return finish("failed", format("the pose from %s jumped %.2f m (%s): the plan was for the old pose; "
                                     "stopping, send the goal again",
                                     source.c_str(), update.jump, update.reason.c_str()));
    ROS_WARN("tentacles_planner: the pose from %s jumped %.2f m (%s); no goal was being driven",
             source.c_str(), update.jump, update.reason.c_str());
  }

  // --- control (control thread) ----------------------------------------------------------------------------

  bool pose_from_odometry() const { return s_.map_frame == s_.odom_frame; }

  /// Carries a state `dt` seconds forward at its speed and yaw rate.
  static void carry(tentacles::MotionState& state, double speed, double dt) {
    const double heading = state.pose.theta + 0.5 * state.yaw_rate * dt;
    state.pose.x += speed * dt * std::cos(heading);
    state.pose.y += speed * dt * std::sin(heading);
    state.pose.theta += state.yaw_rate * dt;
  }

  /// Age and count of what was refused since a time, for the stop's reason.
  std::string refused_since(const std::string& input) const {
    const auto it = stats_.refused.find(input);
    if (it == stats_.refused.end() || it->second.count == 0) return "";
    return format("; %llu %s messages refused so far, the last: %s",
                  static_cast<unsigned long long>(it->second.count), input.c_str(), it->second.last.c_str());
  }

  /// The robot's pose in the map frame and its measured yaw rate, or why there is none now.
  std::optional<tentacles::MotionState> measured_state(const ros::Time& now, std::string& why) {
    if (!have_map_) {
      why = "no map on " + map_sub_.getTopic();
      return std::nullopt;
    }
    if (!odom_) {
      why = "no odometry on " + odom_sub_.getTopic() + " yet" + refused_since("odometry");
      return std::nullopt;
    }
    const double age = now.toSec() - odom_->pose.stamp;
    if (age > s_.limits.odom_timeout) {
      why = format("no odometry on %s for %.2f s (~odom_timeout = %.2f s)", odom_sub_.getTopic().c_str(), age,
                   s_.limits.odom_timeout) +
            refused_since("odometry");
      return std::nullopt;
    }
    // Issue 14 point 4: once the planner plans on scans, it does not drive blind when they stop.
    if (last_scan_ && now.toSec() - *last_scan_ > s_.scan_timeout) {
      why = format("no laser scan integrated from %s for %.2f s (~scan_timeout = %.2f s)",
                   scan_sub_.getTopic().c_str(), now.toSec() - *last_scan_, s_.scan_timeout) +
            refused_since("scan");
      return std::nullopt;
    }
    tentacles::MotionState state;
    state.yaw_rate = odom_->yaw_rate;
    StampedPose pose = odom_->pose;
    if (!pose_from_odometry()) {
      geometry_msgs::TransformStamped t;
      try {
        t = tf_buffer_.lookupTransform(s_.map_frame, s_.base_frame, ros::Time(0));
      } catch (const tf2::TransformException& e) {
        why = std::string("no pose from tf: ") + e.what();
        return std::nullopt;
      }
      const Checked<StampedPose> checked = check_transform(t, now.toSec(), s_.transform_timeout, false);
      if (!checked) {
        refuse("transform", checked.reason);
        why = format("the pose %s -> %s from tf is refused: %s", s_.map_frame.c_str(), s_.base_frame.c_str(),
                     checked.reason.c_str());
        return std::nullopt;
      }
      pose = *checked.value;
      // At 30 Hz control and 50 Hz odometry, tf often still holds the pose of the last tick: only a new one
      // is tracked.
      const auto& baseline = tf_tracker_.baseline();
      if (!baseline || baseline->stamp != pose.stamp) {
        const PoseTracker::Update update = tf_tracker_.update(pose);
        if (update.verdict == PoseTracker::Verdict::refused) {
          refuse("transform", update.reason);
          why = "the pose from tf is refused: " + update.reason;
          return std::nullopt;
        }
        if (update.verdict == PoseTracker::Verdict::jumped) pose_jumped("tf", update);
      }
    }
    state.pose = pose.pose;
    // The pose is as old as its stamp: carry it to now at the measured speed and yaw rate, so that the
    // tentacles start where the robot is (a few centimetres at 50 Hz odometry and 0.25 m/s).
    carry(state, odom_->speed, std::clamp(now.toSec() - pose.stamp, 0.0, s_.limits.odom_timeout));
    return state;
  }

  /// A planning call past its deadline brakes the robot (receding_horizon) or fails the goal (thesis); it is
  /// counted and reported once. The control thread looks at every tick, the planning thread when the call
  /// ends.
  void watch_deadline(const ros::Time& now) {
    if (!in_flight_ || in_flight_->missed) return;
    const double running = (now - in_flight_->started).toSec();
    const double deadline = s_.mode == Mode::thesis ? s_.plan_deadline : s_.step_deadline;
    if (!(running > deadline)) return;
    in_flight_->missed = true;
    ++stats_.missed_deadlines;
    if (!goal_ || goal_->generation != in_flight_->generation) return;
    if (s_.mode == Mode::thesis)
      return finish("failed", format("planning has run for %.2f s, over ~plan_deadline = %.2f s: stopping",
                                     running, deadline));
    command_.reset();
    ROS_WARN_THROTTLE(
        1.0,
        "tentacles_planner: the planning step has run for %.3f s, over ~step_deadline = %.3f s (%llu missed "
        "so far): braking",
        running, deadline, static_cast<unsigned long long>(stats_.missed_deadlines));
    set_status("stopped", format("the planning step missed ~step_deadline = %.3f s: braking", deadline));
  }

  void on_control(const ros::TimerEvent&) {
    guarded("the control loop", [&] { control(); });
  }

  void control() {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    ++stats_.control_ticks;
    watch_deadline(now);
    std::string why;
    const auto state = measured_state(now, why);
    if (!state) {
      measured_.reset();
      last_why_ = why;
      publish_zero();
      if (goal_) {
        ROS_WARN_THROTTLE(1.0, "tentacles_planner: stopping: %s", why.c_str());
        if (!stopped_) set_status("stopped", why);  // once: the reason's numbers change every tick
        stopped_ = true;
      } else {
        ROS_WARN_THROTTLE(10.0, "tentacles_planner: idle, and could not drive: %s", why.c_str());
      }
      return publish_diagnostics(now);
    }
    measured_ = Measured{*state, odom_->speed, now};
    last_why_.clear();
    if (footprint_pub_.getNumSubscribers() > 0)
      footprint_pub_.publish(polygon_msg(s_.robot.footprint.at(state->pose), s_.map_frame, now));
    publish_diagnostics(now);
    if (!goal_) return publish_zero();
    if (action_goal_) {  // MoveBase's feedback: where the robot is, at the control rate
      move_base_msgs::MoveBaseFeedback feedback;
      feedback.base_position.header.frame_id = s_.map_frame;
      feedback.base_position.header.stamp = now;
      feedback.base_position.pose = pose_msg(state->pose);
      action_goal_->publishFeedback(feedback);
    }
    const bool resumed = std::exchange(stopped_, false);
    if (resumed) ROS_INFO("tentacles_planner: inputs are back: driving on");
    if (s_.mode == Mode::thesis) {
      const double distance = std::hypot(goal_->point.x - state->pose.x, goal_->point.y - state->pose.y);
      if (distance <= s_.planner.arrival_tolerance)
        return arrive(distance, run_ && run_->follower ? run_->follower->progress() : 0.0);
      if (!run_) return publish_zero();  // still planning
      return follow(*state, distance, resumed);
    }
    // receding_horizon: between two planning steps the session judges arrival at the control rate (not while
    // a step runs on the planning thread: the session has one caller at a time). Then the last chosen
    // tentacle's command, while it is fresh.
    if (goal_->session && !in_flight_) {
      tentacles::SessionUpdate update;
      try {
        update = goal_->session->session.update(input(*measured_, now, false));
      } catch (const tentacles::InvalidArgument& e) {
        return finish("failed", std::string("the planning session refused the update: ") + e.what());
      }
      if (update.status == tentacles::SessionStatus::arrived) return arrive(*state);
      // Issue 13 point 5: arrival with a goal heading stops at once, to turn on the spot at the next step.
      if (update.status == tentacles::SessionStatus::turning && update.command.yaw_rate == 0.0)
        command_.reset();
    }
    if (!command_) return publish_zero();
    double max_age = std::max(3.0 / s_.replan_rate, 0.5);
    // The session swept the reverse only kReverseStopAllowance past what it has left: without a planning
    // update that sweeps it again from where the robot is, it goes on for at most half that allowance.
    const bool reversing = command_->speed < 0.0 && s_.commands.max_reverse_speed > 0.0;
    if (reversing)
      max_age = std::min(2.0 / s_.replan_rate,
                         0.5 * tentacles::kReverseStopAllowance / s_.commands.max_reverse_speed);
    const double age = (now - command_time_).toSec();
    if (age > max_age) {
      ROS_WARN_THROTTLE(1.0, "tentacles_planner: stopping: the last %s is %.2f s old (at most %.2f s)",
                        reversing ? "sweep of the reverse" : "plan", age, max_age);
      return publish_zero();
    }
    drive(*command_, state->yaw_rate);
  }

  void follow(const tentacles::MotionState& state, double distance, bool resumed) {
    const tentacles::PlanFollower::Output out = run_->follower->update(state.pose, 1.0 / s_.control_rate);
    const tentacles::PlanResult& plan = run_->plan;
    const double length = plan.length();
    if (out.off_path)
      return finish("failed", format("off the planned path by %.2f m (~max_path_error = %.2f m) at %.2f of "
                                     "%.2f m: stopping; send the goal again to plan anew",
                                     out.path_error, s_.gains.max_path_error, out.progress, length));
    // Past the chain's end the last tentacle goes on for up to a second, in case the robot lags the plan.
    if (out.finished && out.progress > length + plan.segments.back().tentacle.speed() * 1.0)
      return finish("failed",
                    format("drove the whole plan (%.2f m) but stopped %.3f m from the goal, outside "
                           "the tolerance of %g m",
                           length, distance, s_.planner.arrival_tolerance));
    if (out.segment != shown_segment_ || resumed) {
      shown_segment_ = out.segment;
      const tentacles::Segment& segment = plan.segments.at(static_cast<std::size_t>(out.segment));
      if (marker_pub_.getNumSubscribers() > 0)
        marker_pub_.publish(markers_.update(plan.steps.at(static_cast<std::size_t>(segment.step)),
                                            s_.marker_points, s_.map_frame, ros::Time::now()));
      set_status("driving", format("segment %d of %d (tentacle %d), %.2f of %.2f m", out.segment + 1,
                                   static_cast<int>(plan.segments.size()), segment.tentacle.index(),
                                   out.progress, length));
    }
    drive(out.command, state.yaw_rate);
  }

  /// A driving command. The modified tentacles assume that the yaw rate ramps at alpha from the measured one;
  /// a base that turned faster would drive a tighter transient than planned, so the yaw rate is ramped here
  /// (a robot that slews at alpha itself, as the thesis model does, drives the same either way). After a stop
  /// the ramp starts from the measured yaw rate, as the tentacle does: a robot still turning after a stop
  /// (the thesis model slews its yaw rate down at alpha) would otherwise first be slowed to zero and drive
  /// wide of the tentacle. A command that is not finite or beyond what the node may command is never sent:
  /// zero instead.
  void drive(tentacles::VelocityCommand command, double measured_yaw_rate) {
    // The recovery's reverse is swept as a straight line: its yaw rate is 0, not a ramp toward it (a yaw rate
    // left from before the stop is the base's to slew away, and the next update sweeps from where it went).
    if (s_.ramp_yaw_rate && command.speed >= 0.0)
      command.yaw_rate = ramp_yaw_rate(command.yaw_rate, last_yaw_rate_, measured_yaw_rate,
                                       s_.robot.rotational_acceleration / s_.control_rate);
    if (const std::string bad = check_command(command, s_.commands); !bad.empty()) {
      ++stats_.bad_commands;
      stats_.last_error = "command refused: " + bad;
      ROS_ERROR_THROTTLE(1.0, "tentacles_planner: command refused (%s): braking", bad.c_str());
      return publish_zero();
    }
    last_yaw_rate_ = command.yaw_rate;
    if (command.speed < 0.0) ++stats_.reverse_commands;
    publish(twist_of(command));
  }

  /// A stop is never ramped.
  void publish_zero() {
    last_yaw_rate_.reset();
    publish(geometry_msgs::Twist());
  }

  void publish(const geometry_msgs::Twist& twist) {
    const ros::Time now = ros::Time::now();
    if (!stats_.last_command.isZero()) {
      const double gap = (now - stats_.last_command).toSec();
      if (gap > stats_.max_command_gap) {
        stats_.max_command_gap = gap;
        stats_.max_command_gap_at = now;
      }
      // Only an overloaded machine (or a paused simulated clock) delays the control thread: say so.
      if (gap > 3.0 / s_.control_rate)
        ROS_WARN_THROTTLE(1.0,
                          "tentacles_planner: cmd_vel %.3f s after the last one (control period %.3f s): "
                          "the control loop ran late",
                          gap, 1.0 / s_.control_rate);
    }
    stats_.last_command = now;
    cmd_pub_.publish(twist);
    if (scan_reflected_) {  // issue 14 point 5: from the scan's arrival to this cmd_vel, planned on it
      const double ms = milliseconds_since(*scan_reflected_);
      scan_reflected_.reset();
      ++stats_.scan_latencies;
      stats_.total_scan_latency_ms += ms;
      stats_.max_scan_latency_ms = std::max(stats_.max_scan_latency_ms, ms);
      stats_.last_scan_latency_ms = ms;
    }
  }

  /// Progress is published when it changes; a goal's answer (rejected, or how it ended) every time, so that
  /// each goal hears one, even a second goal refused for the same reason as the first.
  enum class Repeat { when_changed, always };
  void set_status(const std::string& status, const std::string& detail,
                  Repeat repeat = Repeat::when_changed) {
    std_msgs::String message;
    message.data = status + ": " + detail;
    if (repeat == Repeat::always || message.data != last_status_) {
      last_status_ = message.data;
      status_pub_.publish(message);
    }
    // The MoveBase goal ends with the goal's answer as its status text (after ~status has it).
    if (status == "arrived")
      end_action(ActionEnd::succeeded, message.data);
    else if (status == "failed" || status == "rejected")
      end_action(ActionEnd::aborted, message.data);
    else if (status == "cancelled")
      end_action(ActionEnd::preempted, message.data);
  }

  /// Once a second on /diagnostics: the counts of refused inputs, missed deadlines and errors, and the step
  /// times. Level WARN while anything was refused or missed in the last period, ERROR after an internal
  /// error.
  void publish_diagnostics(const ros::Time& now) {
    if (!last_diagnostics_.isZero() && (now - last_diagnostics_).toSec() < 1.0) return;
    last_diagnostics_ = now;
    diagnostic_msgs::DiagnosticStatus status;
    status.name = ros::this_node::getName() + ": inputs and deadlines";
    status.hardware_id = "tentacles_planner";
    const auto add = [&](const std::string& key, const std::string& value) {
      diagnostic_msgs::KeyValue kv;
      kv.key = key;
      kv.value = value;
      status.values.push_back(kv);
    };
    const auto count = [](std::uint64_t n) { return std::to_string(n); };
    std::uint64_t refused = 0;
    for (const char* input : {"odometry", "transform", "map", "goal", "scan"}) {
      const auto it = stats_.refused.find(input);
      const std::uint64_t n = it == stats_.refused.end() ? 0 : it->second.count;
      refused += n;
      add(std::string("refused ") + input, count(n));
      if (n > 0) add(std::string("last refused ") + input, it->second.last);
    }
    add("pose jumps", count(stats_.jumps));
    add("missed deadlines", count(stats_.missed_deadlines));
    add("late results", count(stats_.late_results));
    add("refused commands", count(stats_.bad_commands));
    add("callback errors", count(stats_.callback_errors));
    add("planning steps", count(stats_.steps));
    add("plans", count(stats_.plans));
    add("control ticks", count(stats_.control_ticks));
    add("max step [ms]", format("%.3f", stats_.max_step_ms));
    add("mean step [ms]", format("%.3f", stats_.steps ? stats_.total_step_ms / stats_.steps : 0.0));
    add("max cmd_vel gap [s]", format("%.4f", stats_.max_command_gap));
    add("scans integrated", count(stats_.scans));
    add("live marks", count(stats_.live_marks));
    add("max scan integration [ms]", format("%.3f", stats_.max_integrate_ms));
    add("mean scan integration [ms]",
        format("%.3f", stats_.scans ? stats_.total_integrate_ms / stats_.scans : 0.0));
    add("scan to cmd_vel count", count(stats_.scan_latencies));
    add("max scan to cmd_vel [ms]", format("%.3f", stats_.max_scan_latency_ms));
    add("mean scan to cmd_vel [ms]",
        format("%.3f", stats_.scan_latencies ? stats_.total_scan_latency_ms / stats_.scan_latencies : 0.0));
    add("last scan to cmd_vel [ms]", format("%.3f", stats_.last_scan_latency_ms));
    add("max cmd_vel gap at [s]", format("%.3f", stats_.max_command_gap_at.toSec()));
    add("max command speed [m/s]", format("%.6g", s_.commands.max_speed));
    add("max command yaw rate [rad/s]", format("%.6g", s_.commands.max_yaw_rate));
    add("max command reverse speed [m/s]", format("%.6g", s_.commands.max_reverse_speed));
    add("turns on the spot", s_.turns_on_the_spot ? "yes" : "no");
    add("reverse commands", count(stats_.reverse_commands));
    add("status", last_status_);
    const std::uint64_t troubles = refused + stats_.missed_deadlines + stats_.bad_commands;
    if (stats_.callback_errors > 0) {
      status.level = diagnostic_msgs::DiagnosticStatus::ERROR;
      status.message = "internal error: " + stats_.last_error;
    } else if (troubles > last_troubles_) {
      status.level = diagnostic_msgs::DiagnosticStatus::WARN;
      status.message = "inputs refused or deadlines missed in the last second";
    } else {
      status.level = diagnostic_msgs::DiagnosticStatus::OK;
      status.message = "ok";
    }
    last_troubles_ = troubles;
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = now;
    array.status.push_back(status);
    diagnostics_pub_.publish(array);
  }

  const Settings s_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  // Before the subscriptions and timers on it: they leave it as they are destroyed, so it must outlive them
  // (declared after them, the node aborted on every shutdown with boost::lock_error).
  ros::CallbackQueue planning_queue_;
  ros::NodeHandle planning_nh_;
  ros::Publisher cmd_pub_, path_pub_, marker_pub_, footprint_pub_, status_pub_, diagnostics_pub_;
  ros::Subscriber map_sub_, odom_sub_, goal_sub_, cancel_sub_, scan_sub_;
  ros::Publisher live_pub_;  // issue 14 point 4: the live layer, for Rviz
  ros::Timer control_timer_, replan_timer_;
  std::unique_ptr<MoveBaseServer> action_server_;  // issue 14 point 4: move_base's action, "move_base"

  // The planning thread's own: the planner for the current map, and that map's stamp.
  std::shared_ptr<const tentacles::Planner> planner_;
  double map_stamp_ = 0.0;
  // Issue 14 point 4: the static map, and the live layer on it (built at the first scan after each map).
  std::shared_ptr<const tentacles::CollisionMap> static_map_;
  std::unique_ptr<tentacles::LiveObstacleLayer> live_;
  ros::Time last_live_publish_;

  // Shared by both threads: only under mutex_, which nobody holds while the library plans.
  std::mutex mutex_;
  bool have_map_ = false;
  std::optional<OdometryInput> odom_;  // the last accepted odometry
  PoseTracker odom_tracker_, tf_tracker_;
  std::optional<Measured> measured_;
  std::string last_why_;          // why there was no state, the last time there was none
  std::uint64_t generation_ = 0;  // every new goal, cancel and end of a goal increments it
  std::optional<Pending> pending_;
  std::optional<Goal> goal_;
  std::optional<MoveBaseServer::GoalHandle> action_goal_;  // the MoveBase goal being driven or checked
  // Issue 14 points 4-5: the stamp of the last scan integrated (none before the first), when the latest
  // arrived (until a step takes it), and the arrival of the scan the last step planned on (until a cmd_vel).
  std::optional<double> last_scan_;
  std::optional<std::chrono::steady_clock::time_point> scan_arrived_, scan_reflected_;
  std::optional<InFlight> in_flight_;
  std::optional<tentacles::VelocityCommand>
      command_;  // receding_horizon: the chosen tentacle's (v_k, omega_j)
  ros::Time command_time_;
  std::unique_ptr<ThesisRun> run_;  // thesis: the chain and its follower
  int shown_segment_ = -1;
  std::optional<double> last_yaw_rate_;  // the yaw rate last sent on cmd_vel, none after a stop [rad/s]
  bool stopped_ = false;                 // stopped for missing inputs while a goal is active
  TentacleMarkers markers_;
  std::string last_status_;
  Statistics stats_;
  ros::Time last_diagnostics_;
  std::uint64_t last_troubles_ = 0;
};

}  // namespace

}  // namespace tentacles_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "tentacles_planner");
  ros::NodeHandle nh, pnh("~");
  try {
    tentacles_ros::ParamReader params(pnh);
    tentacles_ros::PlannerNode node(nh, pnh, tentacles_ros::read_settings(params));
    ros::AsyncSpinner planning(1, &node.planning_queue());
    planning.start();
    ros::spin();
    planning.stop();
  } catch (const tentacles_ros::ParamError& e) {
    ROS_FATAL("tentacles_planner: error: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_FATAL("tentacles_planner: internal error: %s", e.what());
    return 1;
  }
  return 0;
}
