#pragma once

#include "tentacles/planner.hpp"

namespace tentacles {

/// PlannerConfig's settings by name, the one place their names are written: a scenario's `planner:` section
/// (adapters/io) and the ROS nodes' private parameters (ros/src/params.cpp) both walk this list, and
/// validate(PlannerConfig) names the same fields in its messages. Calls `visit(name, field)` for each, in
/// this order, with a reference to the field: Method& for `method` (modified | classic | dwa, to_string and
/// parse_method), Heuristic& for `heuristic` (euclidean | route, to_string and parse_heuristic), int& for
/// whole numbers, double& for reals (units and ranges beside PlannerConfig's members), bool& for switches. A
/// const config gives const references. Not in it: check_mode and candidate_checks, which are how a caller
/// runs the planner rather than what it plans.
template <class Config, class Visit>
void visit_planner_fields(Config& config, Visit&& visit) {
  visit("method", config.method);
  visit("speed_set", config.speed_set);
  visit("speed_scale", config.pattern.speed_scale);
  visit("length_scale", config.pattern.length_scale);
  visit("sigma", config.sigma);
  visit("goal_weight", config.goal_weight);
  visit("time_weight", config.time_weight);
  visit("heuristic", config.heuristic);
  visit("route_wall_weight", config.route_wall_weight);
  visit("route_wall_decay", config.route_wall_decay);
  visit("clearance_weight", config.clearance_weight);
  visit("wanted_clearance", config.wanted_clearance);
  visit("arrival_tolerance", config.arrival_tolerance);
  visit("max_iterations", config.max_iterations);
  visit("progress_window", config.progress_window);
  visit("min_progress", config.min_progress);
  visit("control_period", config.control_period);
  visit("dead_end_check", config.dead_end_check);
  // Issue 13 points 2 and 5.
  visit("footprint_margin", config.footprint_margin);
  visit("pivot_recovery", config.pivot_recovery);
  visit("pivot_yaw_rate", config.pivot_yaw_rate);
  visit("final_approach_distance", config.final_approach_distance);
  visit("yaw_tolerance", config.yaw_tolerance);
  // Issue 13, point 6's peer: Method::dwa's (dwa.hpp), named as dwa_local_planner names them.
  visit("dwa_vx_samples", config.dwa.vx_samples);
  visit("dwa_vth_samples", config.dwa.vth_samples);
  visit("dwa_sim_time", config.dwa.sim_time);
  visit("dwa_sim_granularity", config.dwa.sim_granularity);
  visit("dwa_sim_period", config.dwa.sim_period);
  visit("dwa_acc_lim_x", config.dwa.acc_lim_x);
  visit("dwa_decel_lim_x", config.dwa.decel_lim_x);
  visit("dwa_max_vel_theta", config.dwa.max_vel_theta);
  visit("dwa_path_distance_bias", config.dwa.path_distance_bias);
  visit("dwa_goal_distance_bias", config.dwa.goal_distance_bias);
  visit("dwa_occdist_scale", config.dwa.occdist_scale);
  visit("dwa_forward_point_distance", config.dwa.forward_point_distance);
  visit("dwa_inflation_radius", config.dwa.inflation_radius);
  visit("dwa_cost_scaling_factor", config.dwa.cost_scaling_factor);
  // Issue 13 points 3 and 4 (d): partial tentacles and the braking distance.
  visit("partial_tentacles", config.partial_tentacles);
  visit("stop_margin", config.stop_margin);
  visit("braking_deceleration", config.braking_deceleration);
  visit("braking_latency", config.braking_latency);
  // Issue 13 point 4 (b): a change of speed set.
  visit("slower_speed_set", config.slower_speed_set);
  visit("faster_speed_set", config.faster_speed_set);
  // Issue 13 point 4 (a): the speed transient.
  visit("speed_transient", config.speed_transient);
  visit("linear_acceleration", config.linear_acceleration);
  visit("linear_deceleration", config.linear_deceleration);
  // Issue 13 point 7 (MRPB): the sweep's margin.
  visit("sweep_margin", config.sweep_margin);
  // Issue 13 points 5 and 7: more ways out of a recovery.
  visit("recovery_margin", config.recovery_margin);
  visit("reverse_distance", config.reverse_distance);
  visit("reverse_speed", config.reverse_speed);
}

}  // namespace tentacles
