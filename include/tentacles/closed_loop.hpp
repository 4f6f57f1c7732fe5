#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/live_layer.hpp"
#include "tentacles/moving_obstacles.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles {

// The receding-horizon loop that a chair runs, on the library's simulator, with the driven footprint checked
// against the map all the way. Its decisions (arrival, progress, the commitment to the last feasible
// tentacle, the veto) are a PlanningSession's (tentacles/session.hpp), as the ROS node's receding_horizon
// mode's are: drive_closed_loop() is one session update a control tick, planning every ticks_per_replan
// ticks from the Forecast's prediction, with the Forecast's drives_free as the session's `admissible`.

/// Issue 14 points 2-3: the loop among people (ClosedLoopParams::crowd), opt-in. At each planning step the
/// loop takes a scan (simulate_scan) from the true pose at that time, integrates it into a LiveObstacleLayer
/// on the planner's map, and plans with Planner::with_map(layer.merged()): the tentacles, the braking
/// distance (BrakingDistance), the veto of what the robot would drive (keep_stop_free) and the turns on the
/// spot are all checked against what the laser saw. The truth checked along the driven path is then the map,
/// the unmapped obstacles and the pedestrians where they are at each instant.
struct CrowdLoopParams {
  Crowd crowd;            // the pedestrians and unmapped obstacles (make_crowd)
  LidarParams lidar;      // the chair's laser; scan k is seeded with its seed and k
  LiveLayerParams layer;  // how the scans mark and clear the live layer
  // A contact counts as a collision (ClosedLoopResult::collision, moving_contact) only while the chair moves:
  // its fastest footprint point, |v| + R |ω| with R the footprint's circumscribed radius, faster than this
  // [m/s], in [0, 10]. A contact at rest (the pedestrians walk blind, and may walk into a chair standing
  // still) is rest_contact.
  double moving_speed = 0.05;
  // Point 3, slowing near people: while a live mark lies within this distance of the axle midpoint and in
  // front of the axle (not behind it), plan with the planner's slower_speed_set (PlannerConfig), when it
  // has one [m], in [0, 100]; 0: never.
  double slow_distance = 0.0;
  // Point 3, yielding to people: while a live mark that moved (marked now where, two scans before, nothing
  // was marked within two cells, and no static obstacle lies within two cells) lies within this distance of
  // the axle midpoint, and for yield_time after, the chair stands still: the loop sends stops instead of the
  // session's decisions [m], in [0, 100]; 0: never. The pedestrians walk blind; a chair that keeps moving
  // while one comes near is walked into while moving.
  double yield_distance = 0.0;
  double yield_time = 1.0;  // [s], in [0, 3600]
  // Point 3, predicting people: each scan also goes to a MovingObstacleTracker on the planner's map, and each
  // planning step keeps its candidates clear of where the confirmed moving tracks will be (PredictedContact,
  // from the time its state is predicted for: the scan's plus the model's latency and motor lag), its
  // eliminations counted as "predicted_contact"; the veto refuses a decision (chosen or committed) whose
  // next replan period, and the stop after it, PredictedContact fails. false: no prediction.
  bool predict = false;
  TrackerParams tracker;
  PredictionParams prediction;
  // A rear-aware turn on the spot: with a positive time, the live layer keeps when each cell was seen free
  // (LiveLayerParams::track_observed), and a turn on the spot (recovery, final approach, goal heading) may
  // sweep only cells seen free within this time, or under the chair when it starts (observed_turn,
  // SessionInput::seen_turn): the 270-degree laser is blind behind, where the chair's back swings [s], in
  // [0, 3600]; 0: the turn as the merged map allows it.
  double turn_seen_within = 0.0;
};

/// The loop's settings, with the node's defaults.
struct ClosedLoopParams {
  double control_rate = 30.0;      // commands per second, the node's cmd_vel [Hz], in [1, 1000]
  int ticks_per_replan = 3;        // a planning step every this many commands (10 Hz at 30 Hz), in 1..1000
  double progress_timeout = 30.0;  // give up when the goal comes no nearer by min_progress for this long [s],
                                   // in (0, 10000]
  double time_limit = 300.0;   // robot time after which a run ends, whatever it is doing [s], in (0, 10000];
                               // with control_rate, at most 1e7 control ticks
  bool ramp_yaw_rate = true;   // the commanded yaw rate moves toward ω_j at no more than α, as the node's
  bool keep_stop_free = true;  // a decision also needs a free stop after it, as the robot model brakes
  double clearance_limit = 0.2;  // the closest approach is measured up to this distance [m], in (0, 10]
  // Issue 13 point 5: the heading to reach at the destination (SessionParams::goal_yaw) [rad]; empty: none.
  std::optional<double> goal_yaw;
  // Issue 14 points 2-3: among people, seen by a simulated laser; empty: the loop as it was (the map alone).
  std::optional<CrowdLoopParams> crowd;
};

/// Throws InvalidArgument naming the field and the value.
void validate(const ClosedLoopParams& params);

/// What the robot is doing at an instant, judged by the command in effect at the robot (after the model's
/// latency), not by the one last sent.
enum class Claim : std::uint8_t {
  none = 0,       // before the first command takes effect: the start's own motion
  chosen = 1,     // the command of the tentacle that the last planning step chose
  committed = 2,  // every tentacle was blocked: driving on along the last chosen one
  stopping = 3,   // a stop (nothing feasible, arrived, no progress): braking, then at rest
  turning = 4,    // issue 13 point 5: a turn on the spot (recovery, final approach, goal heading)
};
inline constexpr std::size_t kClaimKinds = 5;
std::string_view to_string(Claim claim);
/// True for the commands that the planner vouches for: chosen, committed and turning.
bool claims_safety(Claim claim);

enum class LoopOutcome : std::uint8_t {
  arrived,              // within the arrival tolerance, then braked to rest
  blocked,              // at rest with every tentacle blocked and nothing to drive on along
  no_progress,          // the goal came no nearer for progress_timeout, then braked to rest
  time_limit,           // still going at the time limit
  destination_invalid,  // Planner::check_destination refused it: braked to rest at once
};
std::string_view to_string(LoopOutcome outcome);

/// Where the driven footprint first collided under one claim.
struct LoopCollision {
  Elimination reason = Elimination::none;  // none: a stretch between checks that could not be proven free
  double time = 0.0;                       // [s]
  Pose pose;
};

struct ClosedLoopResult {
  LoopOutcome outcome = LoopOutcome::time_limit;
  double time = 0.0;           // robot time at the end [s]
  double driven_length = 0.0;  // of the axle midpoint [m]
  int steps = 0;               // planning steps
  int committed_steps = 0;     // steps that found every tentacle blocked and drove on along the commitment
  int stops = 0;               // steps that found every tentacle blocked and nothing to drive on along
  int vetoed = 0;  // chosen tentacles refused because what the robot would drive under them is not free
  int turning_steps = 0;  // issue 13 point 5: planning updates that turned on the spot (or stopped to)
  // Control ticks whose measured state was outside the core's range (|v| <= 50 m/s, |ω| <= 10 rad/s, |x|,
  // |y| <= 1e8 m), as a robot model with absurd noise can make it: the loop sends a stop instead and drops
  // the commitment, as the ROS node drops such odometry, until a planning step decides anew. The first one's
  // reason, "measured yaw_rate = 26.1: must be in
  // [-10, 10] rad/s".
  int unusable_measurements = 0;
  std::string unusable_reason;
  std::array<std::optional<LoopCollision>, kClaimKinds> collision;  // the first, per claim
  std::array<double, kClaimKinds>
      closest;  // least footprint clearance per claim, at most clearance_limit [m]
  std::array<double, kClaimKinds> duration{};  // robot time spent under each claim [s]
  // Issue 13, point 6 (MRPB's computational efficiency): the wall time of each planning cycle, the session
  // update that planned (its Planner::step and the decision's forecasts), on this machine's steady clock
  // [s]. The only figures of a run that vary from one run to the next.
  double planning_time_total = 0.0;
  double planning_time_max = 0.0;
  int planning_cycles = 0;
  // Issue 14 point 2, with ClosedLoopParams::crowd: contacts of the true footprint with the map, an unmapped
  // obstacle or a pedestrian, split by whether the chair was moving (CrowdLoopParams::moving_speed). Only the
  // moving ones count as collisions: `collision` (per claim) then holds them alone; `closest` counts every
  // contact. A stretch that could not be proven free counts as a contact at its start.
  std::optional<LoopCollision> moving_contact;  // the first while moving
  std::optional<LoopCollision> rest_contact;    // the first at rest
  int scans = 0;                                // laser scans integrated
  int slow_steps = 0;                           // planning steps at the slower set near live marks
  int yield_steps = 0;                          // planning steps whose decision was not sent: yielding
  int predicted_steps =
      0;  // planning steps with at least one confirmed moving track (CrowdLoopParams::predict)
  int predicted_vetoes = 0;  // decisions that PredictedContact refused in the veto
};

/// One control tick of a run, as it began.
struct LoopTick {
  RobotState state;               // the robot as measured
  VelocityCommand command;        // what was sent
  Claim sent = Claim::none;       // the claim of what was sent
  Claim in_effect = Claim::none;  // the claim of the command in effect at the robot (after the latency)
  bool planned = false;           // a planning step ran at this tick
  double clearance = 0.0;         // of the footprint, up to clearance_limit [m]
};

/// Drives the robot from `start` (the thesis model: moving at the speed set's speed, with the start's yaw
/// rate; the realistic model: from rest, starts_at_rest()) toward
/// `destination` in closed loop, as the node does: a planning step every ticks_per_replan commands, the
/// chosen tentacle's command (v_k, ω_j) at the control rate with its yaw rate ramped at α, the commitment to
/// the last chosen tentacle when every tentacle is blocked, else a stop; arrival and no progress end it with
/// a stop. Beyond the node, from what the robot will really drive:
///  - the ramp starts from the yaw rate that the robot is asked for (the node's starts from 0 after a stop);
///  - each step plans from the state predicted for when its command takes effect: the measured pose carried
///    on along what was already asked, over the model's latency and motor lag;
///  - a decision (chosen or committed) is sent only if what the robot model (its noise aside) drives under
///  it,
///    from the measured state, until the next decision takes effect, and then (keep_stop_free) through a stop
///    to rest, is proven free for the planner's footprint; pad that by tracking_margin() for the noise;
///  - the commitment is checked again from the predicted state each step, and ends before the robot would
///    drive past its checked end.
/// The footprint of `truth` (the robot as it is) is checked along the driven path without gaps: between two
/// checked poses every footprint point moves less than their summed clearances, or the stretch is split until
/// it does (down to 1/1024 of a control period; a stretch still unproven counts as a collision).
///
/// `start` as validate(MotionState) takes it, `destination` within 1e8 m. Work: at most time_limit x
/// control_rate <= 1e7 ticks; a tick advances the simulator to where commands take effect (the realistic
/// model: 1 ms integration steps) and looks at the footprint's clearance at each piece's end, splitting a
/// piece that it cannot prove free in halves, at most 10 times deep (2,047 looks); a planning step is one
/// Planner::step, a prediction over the model's latency and lag, and for each decision (the chosen tentacle,
/// then the commitment) one forecast of ticks_per_replan ticks and then of the stop until rest, at most 60 s
/// of robot time (a model that brakes slower than that gets no decision: the loop stops). `trace`, when
/// given, gets one LoopTick a tick.
ClosedLoopResult drive_closed_loop(const Planner& planner, const CollisionChecker& truth,
                                   const MotionState& start, Vec2 destination, const RobotModelParams& model,
                                   const ClosedLoopParams& params, std::vector<LoopTick>* trace = nullptr);

/// A bound on how far any point of the footprint strays, over one decision of the loop, from the path that
/// the loop predicts and the planner checks [m]: from the measured state, through the delay that the loop
/// predicts over (the model's latency and motor lag), to when the next decision takes effect. Pad the
/// planner's footprint by it (as the ROS node's footprint_padding pads it). The thesis model drives the
/// prediction exactly: 0. For the realistic model the bound adds, over that horizon H:
///  - wheel noise: at most 6 standard deviations on each wheel (a draw beyond has odds below 2e-9): a speed
///    error e_v = 6σ and a yaw-rate error 12σ/ℓ;
///  - the motor lag τ taken as a pure delay of the slew-limited yaw rate: a first-order lag follows a signal
///    whose slope is at most α within 2ατ of that signal delayed by τ;
/// so a yaw-rate error e_ω = 12σ/ℓ + 2ατ, and any footprint point at most e_v H + (v + e_v) e_ω H²/2 +
/// r e_ω H off, r being its distance from the axle midpoint. While the speed changes (a start from rest, a
/// stop) the robot does not drive the planner's tentacle at all (it is slower, and brakes along a curvature);
/// there the loop does not lean on the margin for the model's own motion: each decision is sent only if what
/// the model drives under it, its linear and wheel limits and lag included, from the measured state and the
/// reference that the commands made, is proven free for the padded footprint (keep_stop_free), so the margin
/// has only the noise to cover, and its noise terms hold for any speed up to `speed`.
/// The robot's track width and α are `robot`'s; `speed` in [0, 50] m/s, `footprint_radius` in [0, 100] m.
double tracking_margin(const Robot& robot, const RobotModelParams& model, const ClosedLoopParams& params,
                       double speed, double footprint_radius);

/// The distance from the checker's footprint at `pose` to the nearest thing that a sweep would fail on: an
/// obstacle cell's square, a boundary, the map's edge [m]. 0 when it touches or overlaps one; `limit` when
/// nothing is nearer than that, `limit` in (0, 10] m. Exact (to round-off) below the limit.
double footprint_clearance(const CollisionChecker& checker, const Pose& pose, double limit);

}  // namespace tentacles
