#pragma once

#include "tentacles/collision.hpp"
#include "tentacles/dwa.hpp"
#include "tentacles/params.hpp"
#include "tentacles/route.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

/// Which candidates a step sweeps for collisions. Both choose the same tentacle.
enum class CandidateChecks {
  until_chosen,  // in order of cost, stopping at the chosen one: what a control loop needs
  all,           // every candidate, for pictures, markers and the per-reason counts of every step
};

/// The planner's settings (spec §5-§7), with the thesis's defaults.
struct PlannerConfig {
  Method method = Method::modified;
  int speed_set = 0;         // in 0..pattern.speed_set_count - 1
  PatternParams pattern;     // its α is the robot's (Robot::rotational_acceleration)
  double sigma = 0.4;        // σ, the smallest zoom-in rate [-], in [0.01, 1]; the set's tightest tentacle
                             // at zoom σ turns at most at 10 rad/s
  double goal_weight = 4.0;  // α1, weight of d_g [1/m], in [0, 1e6]
  double time_weight = 1.0;  // α2, weight of t_path [1/s], in [0, 1e6]
  // What goal_weight weighs: the thesis's straight-line d_g (euclidean), or beyond the thesis the route's
  // cost-to-go (RouteCritic, route_critic.hpp), a Dijkstra search from the destination over the map inflated
  // for the footprint's inscribed circle; the session then counts progress along the route too.
  Heuristic heuristic = Heuristic::euclidean;
  double route_wall_weight = 2.0;  // the route's wall cost at the inscribed radius [-], in [0, 100]
  double route_wall_decay = 0.5;   // the distance over which it falls by e [m], in (0, 100]
  double clearance_weight = 0.0;   // beyond the thesis: weight of ClearanceCritic's shortfall [1/m], in [0,
                                   // 1e6]; 0 (the thesis's heuristic) leaves it out
  double wanted_clearance = 0.3;  // the clearance below which ClearanceCritic scores a shortfall [m], (0, 10]
  double arrival_tolerance = 5.0;  // arrived within this distance of the destination [m], in (0, 100]
  int max_iterations = 500;        // the loop always ends after this many tentacles, in 1..10000
  int progress_window = 30;        // stop with no_progress when this many tentacles in a row (1..10000) ...
  double min_progress = 0.25;   // ... bring the robot no nearer than this to the destination [m], [0, 1000]
  double control_period = 0.0;  // > 0: lengths rounded to whole control periods, L = v n Δt (spec §8) [s]; 0
                                // or in [0.001, 1], and the set's longest tentacle so rounded at most 1000 m
  bool dead_end_check = true;  // beyond the thesis: never choose a tentacle from whose end every tentacle is
                               // blocked, when another candidate has a way on
  // Issue 13 point 2, beyond the thesis: the footprint padded by this margin on every side for every
  // collision check, the route's inflation and the clearance critic (padded_robot(), robot.hpp) [m], in [0,
  // 1]; 0 (the default) checks the footprint as it is.
  double footprint_margin = 0.0;
  // Issue 13 point 5, beyond the thesis (the thesis's second item of future work); all off by default, and
  // only in an online session (a finite progress_timeout: the receding horizon and drive_closed_loop).
  // Every tentacle blocked and nothing to drive on along: turn on the spot toward the freest heading (with
  // heuristic route, toward the route's descent), then plan again (SessionStatus::recovering).
  bool pivot_recovery = false;
  double pivot_yaw_rate = 0.3;  // the fastest turn on the spot [rad/s], in (0, 10]
  // Within this distance of the destination [m], in [0, 100] (0: off), when the chosen tentacle does not
  // arrive and the destination lies more than kFinalApproachBearing off the heading: turn on the spot to face
  // it, then plan again (a short final approach instead of circling just outside the arrival circle).
  double final_approach_distance = 0.0;
  double yaw_tolerance = 0.1;  // a turn on the spot (and the goal heading) ends within this [rad], (0, 1]
  // Issue 13, point 6's peer: Method::dwa's settings (dwa.hpp), dwa_local_planner's defaults; unused by the
  // tentacle methods.
  DwaParams dwa;
  // Issue 13 points 3 and 4 (d), beyond the thesis, for the receding-horizon loops (drive_closed_loop, the
  // ROS node's receding_horizon mode); the defaults leave the thesis's chain as it was. The stopping
  // distance at speed v is v^2 / (2 braking_deceleration) + v braking_latency + stop_margin
  // (stopping_distance()).
  // A candidate blocked along its way still counts, up to its last free sample, when that part is at least
  // the stopping distance: the critics score it there and a session commits to that part only. The offline
  // chain (Planner::plan) drives whole tentacles, as the thesis does: leave it off there.
  bool partial_tentacles = false;
  double stop_margin = 0.1;  // free length beyond the braking distance that a candidate needs [m], [0, 10]
  // The deceleration the planner counts on for a stop [m/s^2], 0 (no braking check, the thesis) or in
  // [0.01, 1000]: no more than the chair brakes at (RobotModelParams::max_deceleration in the simulator).
  // When it is set, or partial_tentacles is, every candidate must be free for the stopping distance at the
  // set's speed v_k (BrakingDistance, prerequisites.hpp), and the session's commitment keeps it free too.
  double braking_deceleration = 0.0;
  double braking_latency = 0.0;  // what the robot drives before it brakes: the command's latency and the
                                 // motors' lag, and the time to the next decision [s], [0, 10]
  // Issue 13 point 4 (b), beyond the thesis: a change of speed set where the place asks for it; -1 (the
  // default) is none. With faster_speed_set, a step first plans at that set and keeps its choice when the
  // chosen tentacle is free whole (not partial): faster in the open. Else it plans at speed_set, and with
  // slower_speed_set, when nothing is chosen there or the chosen tentacle is partial, plans at the slower
  // set and takes its choice when it has one (one that is whole, in the partial case): slower in tight
  // places. Every set's tentacle is driven at its own v_k.
  int slower_speed_set = -1;  // -1, or in 0..speed_set - 1
  int faster_speed_set = -1;  // -1, or in speed_set + 1..speed_set_count - 1, within the robot's top speed
  // Issue 13 point 4 (a), beyond the thesis (its first item of future work): modified tentacles with a
  // speed transient (TentacleSpec::speed_transient). When the step is given the robot's speed v0 (the
  // session's plan_from_speed or measured speed) and it differs from the set's v_k, each tentacle starts at
  // v0 and reaches v_k at linear_acceleration (or linear_deceleration), its yaw rate chasing κ_j v(t) at α:
  // the path that the robot drives when it starts from rest, or changes speed set, under the session's
  // command, which follows the profile. From a yaw rate that is a tighter curvature at v0 than the set's
  // tightest tentacle at zoom σ (a turn on the spot, v0 ~ 0), the thesis's modified tentacle at v_k instead.
  // Off (the default): the thesis's tentacles, at v_k from the start. Modified method only.
  bool speed_transient = false;
  double linear_acceleration = 0.5;  // [m/s^2], in [0.01, 1000]: no more than the chair accelerates at
  double linear_deceleration = 1.0;  // [m/s^2], in [0.01, 1000]: no more than the chair brakes at
  // Issue 13 point 7 (MRPB), beyond the thesis: how much a sweep grows the footprint between its samples
  // [m], 0 or in [0.001, 1]. 0 (the default) grows it by 0.45 cells (4.5 cm on a 0.1 m map: a 0.635 m chair
  // then needs 0.725 m, padding aside, to pass between walls); else by the smaller of this and 0.45 cells,
  // with samples close enough that no footprint point moves more than twice it between two (more samples:
  // a 1 cm margin costs up to 4.5 times the samples on a 0.1 m map). The same proof that nothing between
  // samples collides (CollisionChecker).
  double sweep_margin = 0.0;
  // Issue 13 points 5 and 7, beyond the thesis: more ways out for pivot_recovery (online sessions only); off
  // by default. Every manoeuvre below is checked with the footprint, and vetted by the caller's forecast,
  // as a turn on the spot is (PlanningSession::update); none ever checks with less than the robot's own
  // footprint (footprint_margin 0).
  // Where the footprint padded by footprint_margin already overlaps something at the measured pose (so that
  // every tentacle, turn and reverse fails at its start), the recovery checks its turn or reverse with the
  // footprint padded by this margin instead [m]: -1 (the default) is never, else in [0, footprint_margin].
  // Use the tracking error of a slow manoeuvre (tracking_margin() at pivot and reverse speeds).
  double recovery_margin = -1.0;
  // When no turn on the spot is free (or the last recovery turns came to nothing), drive straight back up to
  // this far [m], in [0, 10] (0: never), at reverse_speed, its footprint swept backwards, then plan again.
  double reverse_distance = 0.0;
  double reverse_speed = 0.1;  // [m/s], in [0.01, 50]
  CheckMode check_mode = CheckMode::fast;
  CandidateChecks candidate_checks = CandidateChecks::until_chosen;
};

/// Throws InvalidArgument naming the field and the value.
void validate(const PlannerConfig& config);

/// Whether the step checks the braking distance (BrakingDistance): braking_deceleration set, or
/// partial_tentacles on.
bool checks_braking(const PlannerConfig& config);
/// How far the robot drives at `speed` (>= 0) [m/s] before it is at rest, with the margin:
/// speed^2 / (2 braking_deceleration) (nothing when it is 0) + speed braking_latency + stop_margin [m].
double stopping_distance(const PlannerConfig& config, double speed);

}  // namespace tentacles
