#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "tentacles/planner.hpp"
#include "tentacles/simulator.hpp"  // VelocityCommand

namespace tentacles {

/// What the session decided at one update.
enum class SessionStatus : std::uint8_t {
  driving,               // the chosen tentacle's command
  committed,             // every tentacle blocked: driving on along the checked rest of the last chosen one
  arrived,               // within the arrival tolerance (or the last chosen tentacle arrives, offline): stop
  blocked,               // every tentacle blocked and nothing to drive on along: stop (a later update may
                         // find a way)
  no_progress,           // the goal came no nearer by min_progress for the progress window: stop, final
  iteration_limit,       // max_iterations planning steps (offline): stop, final
  destination_invalid,   // refused when the session was built (Planner::check_destination): stop, final
  unusable_measurement,  // the measured state is outside the core's range: stop this cycle, not final
  // Issue 13 point 5, beyond the thesis (PlannerConfig::pivot_recovery, final_approach_distance,
  // SessionParams::goal_yaw): the command is (0, ω), a turn on the spot proven free, or a stop before one.
  recovering,  // every tentacle blocked and nothing to drive on along: turning toward the freest heading (or
               // the route's descent), then planning again
  turning,     // near the destination, turning to face it (the final approach), or arrived and turning to the
               // goal heading
};
std::string_view to_string(SessionStatus status);
/// True for arrived, no_progress, iteration_limit and destination_invalid: later updates change nothing.
bool is_final(SessionStatus status);

/// The session's own settings; the rest (arrival tolerance, min_progress, progress_window, max_iterations,
/// sigma) is the planner's PlannerConfig.
///
/// Offline and online: a session is offline while progress_timeout is infinite (the default). It is then
/// bounded in planning steps, as Planner::plan is: PlannerConfig::progress_window and max_iterations. Online
/// (progress_timeout finite) it is bounded in robot time: progress_timeout, and its caller's own time limit;
/// the step counts are not used, as a control loop plans every few tens of milliseconds.
struct SessionParams {
  // No progress when the goal comes no nearer by PlannerConfig::min_progress for this long, in robot time
  // [s], in (0, 10000]; infinity (the offline default) counts PlannerConfig::progress_window planning steps
  // instead.
  double progress_timeout = INFINITY;
  // How far the measured footprint may be from the committed tentacle for the robot to drive on along it
  // [m], in [0, 10], or infinity for no such check (the node's commitment_tolerance): the distance to the
  // tentacle's nearest point plus the heading error there times the footprint's circumscribed radius.
  // Whatever it is, the rest is swept again from where the robot will be (SessionInput::plan_from).
  double commitment_tolerance = 0.01;
  // The committed rest must be at least this long to be driven on along [m], finite and >= 0: what the robot
  // drives until the next update's command takes effect (drive_closed_loop: v x the replan period). It must
  // also be longer than 0.
  double min_commitment_length = 0.0;
  // Issue 13 point 5: the heading to reach at the destination [rad], finite; empty (the default): none.
  // Online only: after arrival the session turns on the spot to it (status turning) and arrives within
  // PlannerConfig::yaw_tolerance; when that turn is not free it arrives without it and says so.
  std::optional<double> goal_yaw;
  // Issue 13 point 4 (a): a tentacle with a speed transient (PlannerConfig::speed_transient) is commanded by
  // its own profile, (v(t), ω(t)) at t = the time since the planning update that chose it plus this lead
  // [s], in [0, 10]: the command sent at an update is the profile where it should be once that command has
  // been in force until the next (drive_closed_loop: one control period). Every update, planning or not,
  // sends the profile's command then.
  double command_lead = 0.0;
};
/// Throws InvalidArgument naming the field and the value.
void validate(const SessionParams& params);

/// Issue 13 point 4 (a): what a session commands at `time` [s] (>= 0) after the planning update that chose
/// `tentacle`: its profile's speed and yaw rate there with a speed transient, else (v_k, ω_j).
VelocityCommand tentacle_command(const Tentacle& tentacle, double time);

/// Issue 13 point 5: a turn on the spot starts only below this measured speed [m/s].
inline constexpr double kTurnAtRestSpeed = 0.02;
/// The final approach turns to face the destination only when it lies farther off the heading [rad].
inline constexpr double kFinalApproachBearing = 0.35;
/// Final-approach turns per session, at most.
inline constexpr int kMaxApproachTurns = 3;
/// Issue 13 points 5 and 7: a straight reverse of the recovery is at least this long [m] ...
inline constexpr double kMinReverse = 0.05;
/// ... and keeps this much free behind its end, for the stop [m].
inline constexpr double kReverseStopAllowance = 0.05;
/// After this many recovery manoeuvres with no chosen tentacle between them, a reverse comes before a turn.
inline constexpr int kRecoveriesBeforeReverse = 2;

/// One control cycle's input.
struct SessionInput {
  double time = 0.0;     // robot time [s], finite, never decreasing
  MotionState measured;  // the robot as measured: pose and yaw rate
  // Where the command will take effect, when the caller predicts it (latency, motor lag): the session plans
  // from here. Empty: from `measured`.
  std::optional<MotionState> plan_from;
  double ahead_length = 0.0;  // driven from `measured` to `plan_from` [m], finite, >= 0
  // Beyond the lead's proposal:
  double measured_speed = 0.0;  // [m/s]: beyond |v| <= 50 the measurement is unusable (0 when not measured)
  // Issue 13, point 6's peer: the speed at plan_from when the caller predicts it [m/s], |v| <= 50 (beyond:
  // unusable); empty: measured_speed. Method::dwa centres its dynamic window on it (Planner::step's speed).
  std::optional<double> plan_from_speed;
  // The arc length driven since the last planning update [m], finite and >= 0, when the caller knows it
  // (offline: the checked length of the tentacle it drove). Then arrival is the chosen tentacle's: it
  // arrives once that much of an arriving tentacle is driven, as first_arrival found it. Empty (a measured
  // robot): the straight line between the two measured poses, and arrival is the measured distance.
  std::optional<double> driven;
  // False between planning cycles: the session checks `measured` (unusable: a stop), judges arrival from it
  // and returns the decision in force (the last planning update's status, command and tentacle; a blocked
  // stop after an unusable measurement) without a planning step. plan_from, ahead_length and driven are not
  // used; the distance travelled, the progress window and the step count wait for the next planning update.
  bool plan = true;
  // A rear-aware turn on the spot: how far [rad, in [0, |turn|]] a turn from `pose` by `turn` [rad, signed]
  // sweeps only what the caller knows to be free (observed_turn(): what a laser saw free lately). The
  // recovery turns only as far as that, in a direction where it reaches a heading; a turn under way that
  // would sweep further is refused as a blocked one is. Empty: the map's verdict alone.
  std::function<double(const Pose& pose, double turn)> seen_turn;
};

/// What one update returns.
struct SessionUpdate {
  SessionStatus status = SessionStatus::blocked;
  VelocityCommand command;           // (v_k, ω_j) to send; zero when stopping
  std::optional<Tentacle> tentacle;  // what is driven: the chosen tentacle, or the committed one's rest
  double checked_length = 0.0;       // how much of `tentacle` counts [m]
  std::optional<StepResult> step;    // the planning step, when one ran
  double zoom = 1.0;                 // β of that step
  std::string message;               // in words, for logs and status topics
};

/// The loop that a chair runs (thesis Fig. 5.6 driven from measurements), one call per control cycle, in the
/// manner of ruckig's update(). It owns what a loop needs between cycles: d_total, the distance travelled,
/// the progress window, arrival, and the commitment to the last feasible tentacle. Planner::plan is this
/// loop offline (each update from the end of the last chosen tentacle, with `driven`); the ROS node's
/// receding-horizon mode and drive_closed_loop() call it online.
///
/// A planning update, in order:
///  1. a measured state (or plan_from, or measured_speed) outside the core's range: unusable_measurement,
///     the commitment dropped, a stop;
///  2. arrival: the measured distance within PlannerConfig::arrival_tolerance (with `driven`: the last
///     chosen tentacle arrives and its checked length is driven; at the first update, the start's distance);
///  3. the progress window: the goal, at the measured pose, came no nearer than the best distance so far
///     (along the route with PlannerConfig::heuristic route) less min_progress for progress_timeout of robot
///     time (online) or progress_window planning steps (offline, after the first step); then, offline,
///     max_iterations steps: iteration_limit;
///  4. one Planner::step from plan_from, at the zoom of plan_from's distance, with what was travelled up to
///     plan_from (travelled() + ahead_length);
///  5. the chosen tentacle, unless `admissible` vetoes its command (counted in vetoed()); it becomes the
///     commitment, up to travelled() + ahead_length + its checked length;
///  6. else the commitment, when what is left of it from plan_from is longer than 0 and at least
///     min_commitment_length, the measured pose is within commitment_tolerance of it, the rest swept from
///     plan_from is free, and `admissible` passes its command (v_k, v_k κ_j);
///  7. else blocked: a stop, and the commitment is dropped.
/// Where the node and drive_closed_loop() disagreed, the session takes the safer: a commitment needs both the
/// node's off-tentacle tolerance and the loop's sweep of the rest from where the robot will be; a vetoed
/// tentacle never replaces the commitment; an unusable measurement stops the robot at any update (the loop
/// looked only at planning ticks) and never counts as an arrival; a destination that check_destination
/// refuses is never driven to (the loop used to plan toward it).
class PlanningSession {
 public:
  using Admissible = std::function<bool(const VelocityCommand& command, const Tentacle& tentacle)>;
  /// Whether a turn on the spot, command (0, ω), may be sent (issue 13 point 5): drive_closed_loop()'s
  /// forecast of what the robot model drives under it, then a stop.
  using AdmissibleTurn = std::function<bool(const VelocityCommand& command)>;

  /// `planner` must outlive the session. Validates the params and the start (as validate(MotionState) takes
  /// it), then checks the destination: status destination_invalid when refused, or (heuristic route) when no
  /// route reaches the start. With heuristic route it builds the route here (Planner::route).
  PlanningSession(const Planner& planner, Vec2 destination, const MotionState& start,
                  SessionParams params = {});

  /// Throws InvalidArgument for a time that is not finite or goes back, and for a bad ahead_length or
  /// driven; a measured state out of range is not an error but an unusable_measurement.
  /// Online, beyond the thesis (issue 13 point 5): every tentacle blocked and nothing to drive on along
  /// (step 7) with PlannerConfig::pivot_recovery, or near the destination with final_approach_distance, the
  /// session turns on the spot (status recovering, or turning), once the measured speed is below
  /// kTurnAtRestSpeed: to the heading (every 15 degrees up to 165 either way) whose turn,
  /// CollisionChecker::sweep_rotation() from the measured pose, is free, and whose straight way ahead is the
  /// longest free (the route's cost-to-go max(0.5 m, the footprint's radius) ahead the least, with heuristic
  /// route), the smaller bearing to the destination breaking ties. Each planning update sweeps the rest of
  /// the turn again (with what braking the measured yaw rate needs), and asks `admissible_turn`; the command
  /// slows to arrive at the target (ω = min(pivot_yaw_rate, sqrt(2 α |error|))); once a stop would end within
  /// yaw_tolerance of it (or past it: the measured yaw rate coasts ω² / 2α further) the session plans again.
  /// No free turn: blocked, saying so. Issue 13 points 5 and 7: with PlannerConfig::reverse_distance, where
  /// no turn is free (or first, after kRecoveriesBeforeReverse recoveries with no chosen tentacle), a
  /// straight reverse (-reverse_speed, 0), as far as the footprint swept backwards from the measured pose
  /// (Planner::reverse_checker()) is free less kReverseStopAllowance, at most reverse_distance and at least
  /// kMinReverse, each planning update sweeping the rest again and asking `admissible_turn`. With
  /// recovery_margin, where the planner's footprint overlaps something at the measured pose, the turn and the
  /// reverse are checked with Planner::recovery_checker() instead (manoeuvre_checker()).
  SessionUpdate update(const SessionInput& input, const Admissible& admissible = {},
                       const AdmissibleTurn& admissible_turn = {});

  /// After the planner that the session refers to was replaced (a new map, the ROS node's GoalSession): asks
  /// it for the route again (heuristic route), so that progress is counted along the new map's route. Build
  /// it first (Planner::route) where the time is spent, e.g. on the node's planning thread when the map
  /// arrives.
  void refresh_route();

  const Planner& planner() const { return *planner_; }
  Vec2 destination() const { return destination_; }
  const SessionParams& params() const { return params_; }
  double total_distance() const { return total_distance_; }  // d_total, from the start [m]
  double travelled() const { return travelled_; }            // up to the last planning update [m]
  // The least distance to the goal so far [m]: along the route when the planner's heuristic is route.
  double best_distance() const { return best_distance_; }
  int steps() const { return steps_; }                      // planning steps so far
  int committed_steps() const { return committed_steps_; }  // updates that drove on along the commitment
  int vetoed() const { return vetoed_; }                    // chosen tentacles that `admissible` refused
  SessionStatus status() const { return status_; }          // of the last update
  /// Issue 13 points 5 and 7: the checker that the turn or reverse in progress is checked with (the
  /// planner's, or its recovery_checker() where the planner's footprint overlaps something at the measured
  /// pose); a caller's AdmissibleTurn vets the manoeuvre with it.
  const CollisionChecker& manoeuvre_checker() const {
    const CollisionChecker* recovery = manoeuvre_with_recovery_ ? planner_->recovery_checker() : nullptr;
    return recovery ? *recovery : planner_->checker();
  }

 private:
  struct Commitment {
    Tentacle tentacle;      // the last chosen one, as chosen
    double checked_length;  // [m]
    double until;           // travelled() at the end of its checked length [m]
  };

  // Issue 13 point 5: a turn on the spot in progress.
  // Issue 13 points 5 and 7: reverse, a straight reverse (PlannerConfig::reverse_distance).
  enum class TurnKind : std::uint8_t { recovery, approach, heading, reverse };
  struct Turn {
    TurnKind kind;
    double target;  // the heading to reach [rad]; reverse: the length to drive back [m]
    int direction;  // +1 counter-clockwise, -1 clockwise; reverse: -1
    Pose from;      // reverse: where it started
  };
  std::optional<Turn> recovery_turn(const Pose& pose, const CollisionChecker& checker,
                                    const SessionInput& input) const;
  // Issue 13 points 5 and 7: a straight reverse from `pose`, when one of at least kMinReverse is free.
  std::optional<Turn> recovery_reverse(const Pose& pose, const CollisionChecker& checker) const;
  // The robot's footprint (checked by `checker`) driven straight back `length` from `pose`, swept by
  // `reverse`, the planner's reverse_checker(checker).
  SweepResult sweep_back(const Pose& pose, double length, const CollisionChecker& checker,
                         const CollisionChecker& reverse) const;
  std::optional<SessionUpdate> drive_reverse(const SessionInput& input,
                                             const AdmissibleTurn& admissible_turn);
  // The turn's update, or empty when it is done (within yaw_tolerance, or past its target).
  std::optional<SessionUpdate> drive_turn(const SessionInput& input, const AdmissibleTurn& admissible_turn);
  bool online() const { return params_.progress_timeout != INFINITY; }

  SessionUpdate advance(const SessionInput& input, const Admissible& admissible,
                        const AdmissibleTurn& admissible_turn);
  SessionUpdate stop(SessionStatus status, std::string message);
  SessionUpdate decide(const SessionInput& input, const Admissible& admissible,
                       const AdmissibleTurn& admissible_turn);
  double off_commitment(const Pose& pose) const;
  double progress_distance(const Pose& pose) const;  // to the goal: straight, or along the route

  const Planner* planner_;
  Vec2 destination_;
  SessionParams params_;
  std::shared_ptr<const RouteField>
      route_;  // the planner's route to destination_ (heuristic route), else null
  double total_distance_ = 0.0;
  double travelled_ = 0.0;
  Pose last_pose_;
  double best_distance_ = 0.0;
  double best_time_ = 0.0;
  int since_progress_ = 0;  // planning steps since the best distance last improved (offline)
  bool started_ = false;
  double start_time_ = 0.0, last_time_ = 0.0;  // [s]
  int steps_ = 0, chosen_steps_ = 0, committed_steps_ = 0, vetoed_ = 0;
  bool arriving_ = false;  // the commitment's tentacle enters the arrival circle at its checked end
  std::optional<Commitment> committed_;
  SessionUpdate last_;  // the decision in force, without its step
  SessionStatus status_ = SessionStatus::blocked;

  // Issue 13 point 5.
  std::optional<Turn> turn_;  // the turn on the spot in progress
  int approach_turns_ = 0;    // final-approach turns so far, at most kMaxApproachTurns

  // Issue 13 point 4 (a): when the tentacle in force was decided (its profile's time 0) [s].
  double decided_time_ = 0.0;
  // Issue 13 points 5 and 7.
  // The turn or reverse in progress is checked with the planner's recovery_checker() (else its checker()): a
  // flag, not a pointer, because the planner may be replaced in place between two updates (the ROS node's
  // GoalSession on every new live map) and its checkers with it.
  bool manoeuvre_with_recovery_ = false;
  int recoveries_ = 0;                                   // recovery manoeuvres since the last chosen tentacle
};

}  // namespace tentacles
