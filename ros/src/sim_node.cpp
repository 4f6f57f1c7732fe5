// tentacles_sim: the library's DifferentialDriveSimulator acting as the robot, in real time (ros::Time) or,
// with ~time_scale > 0, as the clock of a simulated time that runs that many times faster (/clock, for nodes
// with /use_sim_time). It obeys cmd_vel, publishes odom and the tf odom -> base_link (with a static identity
// map -> odom), serves a map_server map as a latched OccupancyGrid, and checks the true footprint against
// that map at every step. Issue 14 point 5: it may also hold what the map does not (configured unmapped
// boxes, a seeded crowd of pedestrians and unmapped obstacles, include/tentacles/crowd.hpp), publish them as
// markers, check the footprint against them too, and publish a simulated laser scan (simulate_scan) that sees
// them.

#include <geometry_msgs/Pose2D.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/error.hpp"
#include "tentacles/io/map_server.hpp"
#include "tentacles/obstacle_clearance.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles_ros/convert.hpp"
#include "tentacles_ros/core.hpp"
#include "tentacles_ros/params.hpp"

namespace tentacles_ros {

namespace {

struct SimSettings {
  std::string map_file;
  bool unknown_is_free = false;
  tentacles::Robot robot;
  tentacles::RobotModelParams model;
  tentacles::MotionState start;
  double rate = 50.0;        // steps and odometry messages per second [Hz]
  double cmd_timeout = 0.5;  // a command older than this is replaced by a stop, as a base's watchdog does [s]
  double clearance_limit = 1.0;  // clearances are searched up to this distance [m]
  double time_scale = 0.0;       // > 0: publish /clock, simulated time running this many times faster [-]
  double clock_step = 0.01;      // simulated seconds per /clock message [s]
  std::string map_frame = "map", odom_frame = "odom", base_frame = "base_link";
  // Issue 14 point 5: what the map does not hold, and a laser that sees it.
  std::vector<tentacles::Shape> unmapped_boxes;  // ~unmapped_boxes: [[x0, y0, x1, y1], ...] [m]
  tentacles::CrowdParams crowd;              // ~people, ~unmapped, ~crowd_seed: seeded, about ~crowd_route
  std::vector<tentacles::Vec2> crowd_route;  // [[x, y], ...] [m]
  double scan_rate = 0.0;                    // [Hz], [0, 100]; 0: no scan
  tentacles::LidarParams lidar;              // ~scan_beams, ~scan_field_of_view, ..., ~laser_x, ...
  std::string laser_frame = "laser";
};

SimSettings read_sim_settings(ParamReader& p) {
  SimSettings s;
  s.map_file = p.text("map_file", "");
  if (s.map_file.empty()) p.fail("map_file", "is required: the map_server YAML to serve on map");
  s.unknown_is_free = p.boolean("unknown_is_free", s.unknown_is_free);
  s.robot = read_robot(p);
  s.model = read_model_params(p);
  s.start.pose.x = p.real("start_x", 0.0);
  s.start.pose.y = p.real("start_y", 0.0);
  s.start.pose.theta = p.real("start_theta", 0.0);
  s.start.yaw_rate = p.real("start_yaw_rate", 0.0);
  s.rate = p.real("rate", s.rate);
  if (!(s.rate > 0.0 && s.rate <= 1000.0))
    p.fail("rate", "= " + number(s.rate) + ": must be in (0, 1000] Hz");
  s.cmd_timeout = p.real("cmd_timeout", s.cmd_timeout);
  if (!(s.cmd_timeout >= 0.0))
    p.fail("cmd_timeout", "= " + number(s.cmd_timeout) + ": must be >= 0 s (0: none)");
  s.clearance_limit = p.real("clearance_limit", s.clearance_limit);
  if (!(s.clearance_limit > 0.0 && s.clearance_limit <= 10.0))
    p.fail("clearance_limit", "= " + number(s.clearance_limit) + ": must be in (0, 10] m");
  s.time_scale = p.real("time_scale", s.time_scale);
  if (!(s.time_scale >= 0.0 && s.time_scale <= 100.0))
    p.fail("time_scale", "= " + number(s.time_scale) + ": must be in [0, 100] (0: real time)");
  if (s.time_scale > 0.0 && !ros::Time::isSimTime())
    p.fail("time_scale", "= " + number(s.time_scale) + ": needs the parameter /use_sim_time true");
  s.clock_step = p.real("clock_step", s.clock_step);
  if (!(s.clock_step >= 1e-4 && s.clock_step <= 0.1))
    p.fail("clock_step", "= " + number(s.clock_step) + ": must be in [0.0001, 0.1] s");
  s.map_frame = p.text("map_frame", s.map_frame);
  s.odom_frame = p.text("odom_frame", s.odom_frame);
  s.base_frame = p.text("base_frame", s.base_frame);
  if (s.map_frame.empty() || s.odom_frame.empty() || s.base_frame.empty())
    throw ParamError("~map_frame, ~odom_frame and ~base_frame must name frames");
  // Issue 14 point 5.
  for (const std::vector<double>& box :
       p.rows("unmapped_boxes", 4, "[x0, y0, x1, y1] with x0 < x1, y0 < y1 [m]")) {
    if (!(box[0] < box[2] && box[1] < box[3]))
      p.fail("unmapped_boxes", "[" + std::to_string(s.unmapped_boxes.size()) + "] = [" + number(box[0]) +
                                   ", " + number(box[1]) + ", " + number(box[2]) + ", " + number(box[3]) +
                                   "]: must be [x0, y0, x1, y1] with x0 < x1, y0 < y1 [m]");
    s.unmapped_boxes.push_back(tentacles::Rectangle{
        {0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])}, box[2] - box[0], box[3] - box[1], 0.0});
  }
  s.crowd.people = p.integer("people", s.crowd.people);
  s.crowd.unmapped = p.integer("unmapped", s.crowd.unmapped);
  const int crowd_seed = p.integer("crowd_seed", 1);
  if (crowd_seed < 0) p.fail("crowd_seed", "= " + std::to_string(crowd_seed) + ": must be >= 0");
  s.crowd.seed = static_cast<std::uint64_t>(crowd_seed);
  validated([&] { tentacles::validate(s.crowd); });
  for (const std::vector<double>& point : p.rows("crowd_route", 2, "[x, y] [m]"))
    s.crowd_route.push_back({point[0], point[1]});
  if ((s.crowd.people > 0 || s.crowd.unmapped > 0) && s.crowd_route.empty())
    p.fail("crowd_route",
           "is required with ~people or ~unmapped: [[x, y], ...] from the start to the goal [m]");
  s.scan_rate = p.real("scan_rate", s.scan_rate);
  if (!(s.scan_rate >= 0.0 && s.scan_rate <= 100.0))
    p.fail("scan_rate", "= " + number(s.scan_rate) + ": must be in [0, 100] Hz (0: no scan)");
  s.lidar.beams = p.integer("scan_beams", s.lidar.beams);
  s.lidar.field_of_view = p.real("scan_field_of_view", s.lidar.field_of_view);
  s.lidar.range_min = p.real("scan_range_min", s.lidar.range_min);
  s.lidar.range_max = p.real("scan_range_max", s.lidar.range_max);
  s.lidar.range_noise = p.real("scan_range_noise", s.lidar.range_noise);
  const int scan_seed = p.integer("scan_seed", 1);
  if (scan_seed < 0) p.fail("scan_seed", "= " + std::to_string(scan_seed) + ": must be >= 0");
  s.lidar.seed = static_cast<std::uint64_t>(scan_seed);
  s.lidar.mount = {p.real("laser_x", 0.0), p.real("laser_y", 0.0), p.real("laser_theta", 0.0)};
  try {  // the library names LidarParams' fields; the parameters are scan_<field> and laser_<x, y, theta>
    tentacles::validate(s.lidar);
  } catch (const tentacles::InvalidArgument& e) {
    const std::string what = e.what();
    throw ParamError(what.rfind("mount.", 0) == 0 ? "~laser_" + what.substr(6) : "~scan_" + what);
  }
  s.laser_frame = p.text("laser_frame", s.laser_frame);
  if (s.laser_frame.empty()) p.fail("laser_frame", "= \"\": must name a frame");
  p.check_no_others();
  return s;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, SimSettings settings)
      : s_(std::move(settings)),
        simulator_(s_.robot, s_.model),
        map_(load(s_.map_file, s_.unknown_is_free)),
        checker_(map_, s_.robot),
        crowd_(make_crowd(s_, *map_)) {
    reach_ = s_.robot.footprint.circumscribed_radius();
    const std::string at_start = collision(s_.start.pose);
    if (!at_start.empty())
      throw ParamError("~start_x, ~start_y, ~start_theta = (" + number(s_.start.pose.x) + ", " +
                       number(s_.start.pose.y) + ", " + number(s_.start.pose.theta) +
                       "): the footprint collides there (" + at_start + ")");
    simulator_.reset(s_.start, 0.0);

    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    collided_pub_ = pnh.advertise<std_msgs::Bool>("collided", 1, true);
    clearance_pub_ = pnh.advertise<std_msgs::Float64>("clearance", 1, true);
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &SimNode::on_cmd_vel, this);
    pause_sub_ = pnh.subscribe("pause_odometry", 1, &SimNode::on_pause, this);
    reset_sub_ = pnh.subscribe("reset", 1, &SimNode::on_reset, this);
    if (s_.scan_rate > 0.0) scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 5);
    if (!crowd_.people.empty() || !crowd_.unmapped.empty())
      crowd_pub_ = nh.advertise<visualization_msgs::MarkerArray>("pedestrians", 1, true);
    if (s_.time_scale > 0.0) {
      clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
      sim_now_ = ros::Time(1.0);  // 0 would be "no stamp"
      publish_clock();
    }

    const ros::Time now = this->now();
    start_time_ = now;
    map_pub_.publish(grid_msg(map_->grid(), s_.map_frame, now));
    std::vector<geometry_msgs::TransformStamped> statics;
    if (s_.map_frame != s_.odom_frame) {
      geometry_msgs::TransformStamped identity;
      identity.header.stamp = now;
      identity.header.frame_id = s_.map_frame;
      identity.child_frame_id = s_.odom_frame;
      identity.transform.rotation.w = 1.0;
      statics.push_back(identity);
    }
    if (s_.scan_rate > 0.0) {  // the laser on the robot
      geometry_msgs::TransformStamped mount;
      mount.header.stamp = now;
      mount.header.frame_id = s_.base_frame;
      mount.child_frame_id = s_.laser_frame;
      mount.transform.translation.x = s_.lidar.mount.x;
      mount.transform.translation.y = s_.lidar.mount.y;
      mount.transform.rotation = quaternion_of(s_.lidar.mount.theta);
      statics.push_back(mount);
      next_scan_ = now;
    }
    if (!statics.empty()) static_broadcaster_.sendTransform(statics);
    if (crowd_pub_) crowd_pub_.publish(crowd_markers(people_at(0.0), crowd_.unmapped, s_.map_frame, now));
    publish_collided();
    last_step_ = last_command_ = now;
    clearance_ = clearance(s_.start.pose);
    publish_clearance();
    if (s_.time_scale > 0.0) {
      // Each wall tick advances the simulated time by one clock step: on a busy machine the simulated time
      // slows down rather than jumping ahead of the robot.
      next_odometry_ = sim_now_;
      clock_timer_ =
          nh.createWallTimer(ros::WallDuration(s_.clock_step / s_.time_scale), &SimNode::on_clock, this);
    } else {
      timer_ = nh.createTimer(ros::Duration(1.0 / s_.rate), &SimNode::on_timer, this);
    }
    ROS_INFO(
        "tentacles_sim: %s model, map %s (%d x %d cells at %g m/cell), robot %s at (%.3f, %.3f, %.3f), %g "
        "Hz, "
        "%s",
        std::string(tentacles::to_string(s_.model.kind)).c_str(), s_.map_file.c_str(), map_->grid().width(),
        map_->grid().height(), map_->grid().resolution(), s_.robot.name.c_str(), s_.start.pose.x,
        s_.start.pose.y, s_.start.pose.theta, s_.rate,
        s_.time_scale > 0.0
            ? ("simulated time at " + number(s_.time_scale) + " x real time on /clock").c_str()
            : "real time");
    if (s_.scan_rate > 0.0 || !crowd_.people.empty() || !crowd_.unmapped.empty())
      ROS_INFO("tentacles_sim: %zu unmapped obstacles, %zu pedestrians; %s", crowd_.unmapped.size(),
               crowd_.people.size(),
               s_.scan_rate > 0.0 ? ("a laser scan of " + std::to_string(s_.lidar.beams) + " beams at " +
                                     number(s_.scan_rate) + " Hz on scan, frame " + s_.laser_frame)
                                        .c_str()
                                  : "no laser scan");
  }

  ~SimNode() {
    ROS_INFO("tentacles_sim: least footprint clearance %.3f m%s", clearance_,
             collided_ ? ", and the footprint COLLIDED" : ", no collision");
  }

 private:
  /// The configured unmapped boxes, and the seeded crowd about ~crowd_route (none without people or
  /// unmapped obstacles).
  static tentacles::Crowd make_crowd(const SimSettings& s, const tentacles::CollisionMap& map) {
    tentacles::Crowd crowd;
    if (s.crowd.people > 0 || s.crowd.unmapped > 0) {
      try {
        crowd = tentacles::make_crowd(s.crowd, map, s.crowd_route);
      } catch (const tentacles::InvalidArgument& e) {
        throw ParamError(std::string("~people, ~unmapped, ~crowd_route: ") + e.what());
      }
    }
    crowd.unmapped.insert(crowd.unmapped.end(), s.unmapped_boxes.begin(), s.unmapped_boxes.end());
    return crowd;
  }

  /// The crowd's clock: seconds since the simulator started [s].
  double crowd_time(const ros::Time& now) const { return (now - start_time_).toSec(); }

  static std::shared_ptr<const tentacles::CollisionMap> load(const std::string& file, bool unknown_is_free) {
    try {
      return prepare_map(tentacles::io::load_map_server(file), unknown_is_free);
    } catch (const tentacles::InvalidArgument& e) {
      throw ParamError(std::string("~map_file: ") + e.what());
    } catch (const std::runtime_error& e) {
      throw ParamError(std::string("~map_file: ") + e.what());
    }
  }

  /// "" when the footprint at the pose is free, else why not: obstacle, boundary or off_map.
  std::string collision(const tentacles::Pose& pose) const {
    const tentacles::Elimination reason = checker_.check_pose(pose);
    if (reason != tentacles::Elimination::none) return std::string(tentacles::to_string(reason));
    if (!crowd_.unmapped.empty() &&
        tentacles::polygon_clearance(s_.robot.footprint.at(pose), crowd_.unmapped, 1.0) <= 0.0)
      return "unmapped obstacle";
    return "";
  }

  /// The footprint's distance to the nearest obstacle cell, up to ~clearance_limit (the map's edge is not
  /// one: the corridor is open to it) [m].
  double clearance(const tentacles::Pose& pose) const {
    const std::vector<tentacles::Vec2> footprint = s_.robot.footprint.at(pose);
    const double to_map = tentacles::obstacle_clearance(*map_, footprint, s_.clearance_limit);
    if (crowd_.unmapped.empty()) return to_map;
    return std::min(to_map, tentacles::polygon_clearance(footprint, crowd_.unmapped, s_.clearance_limit));
  }

  /// Advances the robot to `now`, checking the footprint along the way.
  void advance_to(const ros::Time& now) {
    double remaining = std::clamp((now - last_step_).toSec(), 0.0, 0.5);
    last_step_ = now;
    // Steps short enough that no point of the footprint moves more than a quarter cell, so that the check
    // cannot step over one.
    const tentacles::RobotState& state = simulator_.state();
    const double speed = std::max(std::abs(state.speed) + std::abs(state.yaw_rate) * reach_, 0.05);
    const double max_step = std::max(0.25 * map_->grid().resolution() / speed, 1e-3);
    const double start = (now - start_time_).toSec() - remaining;
    double done = 0.0;
    while (remaining > 0.0) {
      const double step = std::min(remaining, max_step);
      simulator_.advance(step);
      remaining -= step;
      done += step;
      check_pose(start + done);
    }
  }

  /// `time`: the crowd's clock [s].
  void check_pose(double time) {
    const tentacles::RobotState& state = simulator_.state();
    std::string reason = collision(state.pose);
    // A pedestrian walking into a chair at rest is not the chair's collision (the people walk blind).
    const bool moving = state.speed != 0.0 || state.yaw_rate != 0.0;
    if (reason.empty() && moving && !crowd_.people.empty() &&
        tentacles::polygon_clearance(s_.robot.footprint.at(state.pose), people_at(time), 1.0) <= 0.0)
      reason = "pedestrian";
    if (!reason.empty() && !collided_) {
      collided_ = true;
      ROS_ERROR("tentacles_sim: the footprint collides (%s) at (%.3f, %.3f, %.3f), t = %.2f s",
                reason.c_str(), state.pose.x, state.pose.y, state.pose.theta, state.time);
      publish_collided();
    }
  }

  /// ROS time, or the simulated time this node keeps.
  ros::Time now() const { return s_.time_scale > 0.0 ? sim_now_ : ros::Time::now(); }

  void publish_clock() {
    rosgraph_msgs::Clock clock;
    clock.clock = sim_now_;
    clock_pub_.publish(clock);
  }

  void on_clock(const ros::WallTimerEvent&) {
    sim_now_ += ros::Duration(s_.clock_step);
    publish_clock();
    if (sim_now_ < next_odometry_) return advance_to(sim_now_);
    next_odometry_ += ros::Duration(1.0 / s_.rate);
    if (next_odometry_ < sim_now_) next_odometry_ = sim_now_;
    tick(sim_now_);
  }

  /// Puts the robot at rest at a pose (soak runs start each round somewhere new); refused where the footprint
  /// collides.
  void on_reset(const geometry_msgs::Pose2D::ConstPtr& message) {
    const tentacles::Pose pose{message->x, message->y, message->theta};
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
      ROS_WARN("tentacles_sim: ~reset ignored: the pose is not finite");
      return;
    }
    const std::string reason = collision(pose);
    if (!reason.empty()) {
      ROS_WARN("tentacles_sim: ~reset to (%.3f, %.3f, %.3f) ignored: the footprint collides there (%s)",
               pose.x, pose.y, pose.theta, reason.c_str());
      return;
    }
    advance_to(now());
    simulator_.reset({pose, 0.0}, 0.0);
    simulator_.command({0.0, 0.0});
    ROS_INFO("tentacles_sim: reset to (%.3f, %.3f, %.3f) at rest", pose.x, pose.y, pose.theta);
  }

  void on_cmd_vel(const geometry_msgs::Twist::ConstPtr& message) {
    const tentacles::VelocityCommand command = command_of(*message);
    if (!std::isfinite(command.speed) || !std::isfinite(command.yaw_rate)) {
      ROS_WARN_THROTTLE(1.0, "tentacles_sim: cmd_vel ignored: not finite");
      return;
    }
    const ros::Time now = this->now();
    advance_to(now);  // the old command holds until now, the new one from now on
    simulator_.command(command);
    last_command_ = now;
    stopped_by_watchdog_ = false;
  }

  void on_pause(const std_msgs::Bool::ConstPtr& message) {
    if (message->data == paused_) return;
    paused_ = message->data;
    ROS_WARN("tentacles_sim: odometry %s on request",
             paused_ ? "PAUSED (no odom, no tf odom -> base_link)" : "resumed");
  }

  void on_timer(const ros::TimerEvent&) { tick(ros::Time::now()); }

  /// Advances the robot to `now`, applies the watchdog, and publishes the odometry and tf.
  void tick(const ros::Time& now) {
    advance_to(now);
    if (s_.cmd_timeout > 0.0 && !stopped_by_watchdog_ && (now - last_command_).toSec() > s_.cmd_timeout) {
      stopped_by_watchdog_ = true;
      simulator_.command({0.0, 0.0});
      if (std::abs(simulator_.state().speed) > 1e-9)
        ROS_WARN("tentacles_sim: no cmd_vel for %.2f s (~cmd_timeout): stopping",
                 (now - last_command_).toSec());
    }
    const tentacles::RobotState state = simulator_.state();
    const double now_clearance = clearance(state.pose);  // sampled at ~rate
    if (now_clearance < clearance_ - 1e-4) {
      clearance_ = now_clearance;
      publish_clearance();
    }
    if (paused_) return publish_scan(state.pose, now);
    odom_pub_.publish(odometry_msg(state, s_.odom_frame, s_.base_frame, now));
    geometry_msgs::TransformStamped t;
    t.header.stamp = now;
    t.header.frame_id = s_.odom_frame;
    t.child_frame_id = s_.base_frame;
    t.transform.translation.x = state.pose.x;
    t.transform.translation.y = state.pose.y;
    t.transform.rotation = quaternion_of(state.pose.theta);
    broadcaster_.sendTransform(t);
    publish_scan(state.pose, now);  // after the tf of its stamp, which the planner looks up for it
  }

  std::vector<tentacles::Shape> people_at(double time) const {
    std::vector<tentacles::Shape> people;
    people.reserve(crowd_.people.size());
    for (const tentacles::Pedestrian& p : crowd_.people)
      people.push_back(tentacles::Circle{tentacles::position(p, time), p.radius});
    return people;
  }

  /// At ~scan_rate, stamped as the odometry and tf of this tick: what the laser sees from the true pose (the
  /// map, the unmapped obstacles, the pedestrians), and the crowd's markers. Scans go on while the odometry
  /// is paused: the laser is another sensor.
  void publish_scan(const tentacles::Pose& pose, const ros::Time& now) {
    if (s_.scan_rate <= 0.0 && crowd_.people.empty()) return;
    if (now < next_scan_) return;
    const double period = 1.0 / (s_.scan_rate > 0.0 ? s_.scan_rate : 10.0);
    next_scan_ += ros::Duration(period);
    if (next_scan_ < now) next_scan_ = now;
    const double time = crowd_time(now);
    if (s_.scan_rate > 0.0)
      scan_pub_.publish(
          laser_scan_msg(tentacles::simulate_scan(map_->world(), crowd_, pose, time, s_.lidar, scan_index_++),
                         s_.laser_frame, now, period));
    if (!crowd_.people.empty())
      crowd_pub_.publish(crowd_markers(people_at(time), crowd_.unmapped, s_.map_frame, now));
  }

  void publish_collided() {
    std_msgs::Bool message;
    message.data = collided_;
    collided_pub_.publish(message);
  }

  void publish_clearance() {
    std_msgs::Float64 message;
    message.data = clearance_;
    clearance_pub_.publish(message);
  }

  SimSettings s_;
  tentacles::DifferentialDriveSimulator simulator_;
  std::shared_ptr<const tentacles::CollisionMap> map_;
  tentacles::CollisionChecker checker_;  // the unpadded footprint on map_
  tentacles::Crowd crowd_;               // issue 14 point 5: what the map does not hold
  ros::Publisher map_pub_, odom_pub_, collided_pub_, clearance_pub_, clock_pub_, scan_pub_, crowd_pub_;
  ros::Subscriber cmd_sub_, pause_sub_, reset_sub_;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  ros::Timer timer_;
  ros::WallTimer clock_timer_;
  ros::Time sim_now_, next_odometry_;  // with ~time_scale: the simulated time, and when odometry is next due
  ros::Time last_step_, last_command_;
  ros::Time start_time_, next_scan_;  // the crowd's clock starts at start_time_; the next scan is due then
  std::uint64_t scan_index_ = 0;      // seeds each scan's noise
  bool paused_ = false, collided_ = false, stopped_by_watchdog_ = false;
  double clearance_ = INFINITY;
  double reach_ = 0.0;  // the footprint's farthest point from the axle midpoint [m]
};

}  // namespace

}  // namespace tentacles_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "tentacles_sim");
  ros::NodeHandle nh, pnh("~");
  try {
    tentacles_ros::ParamReader params(pnh);
    tentacles_ros::SimNode node(nh, pnh, tentacles_ros::read_sim_settings(params));
    ros::spin();
  } catch (const tentacles_ros::ParamError& e) {
    ROS_FATAL("tentacles_sim: error: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_FATAL("tentacles_sim: internal error: %s", e.what());
    return 1;
  }
  return 0;
}
