#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/critics.hpp"
#include "tentacles/params.hpp"
#include "tentacles/prerequisites.hpp"
#include "tentacles/selection_tally.hpp"
#include "tentacles/speed_set.hpp"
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
  double clearance_weight = 0.0;  // beyond the thesis: weight of ClearanceCritic's shortfall [1/m], in [0,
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
  CheckMode check_mode = CheckMode::fast;
  CandidateChecks candidate_checks = CandidateChecks::until_chosen;
};

/// Throws InvalidArgument naming the field and the value.
void validate(const PlannerConfig& config);

/// What the prerequisite and final selection made of one candidate.
struct CandidateVerdict {
  int index = 0;
  bool checked = true;    // by the prerequisite selection; false only when candidate_checks stopped before it
  bool feasible = false;  // checked, and passed every prerequisite of the prerequisite selection
  std::string eliminated_by;  // the name of the reason it was eliminated for, as the tally counts it: at
                              // the prerequisite selection ("obstacle", ...; then not feasible), or by a
                              // look-ahead at final selection ("dead_end"; feasible, passed over); empty
                              // when neither eliminated it
  double checked_length =
      0.0;  // how much of it counts: its length, or less where it enters the arrival circle [m]
  double blocked_at = 0.0;     // where the prerequisite that eliminated it failed: the sweep's first failing
                               // sample, the end of one that leads into a dead end [m]
  bool arrives = false;        // enters the arrival circle
  double cost = 0.0;           // h, whether feasible or not
  double goal_distance = 0.0;  // d_g at checked_length [m]
};

/// How a step ended.
enum class StepStatus {
  chosen,           // a candidate is chosen
  all_eliminated,   // the prerequisite selection eliminated every candidate (spec §7, step 3)
  all_passed_over,  // some are feasible, but a look-ahead passed over each one (they lead into dead ends)
};
std::string_view to_string(StepStatus status);

/// One planning step: state -> candidates -> verdicts -> choice (or why nothing survived).
struct StepResult {
  MotionState state;
  double zoom = 1.0;
  std::vector<Tentacle> tentacles;
  std::vector<CandidateVerdict> verdicts;
  StepStatus status = StepStatus::all_eliminated;
  std::optional<int> chosen;  // index into tentacles, when status is chosen
  SelectionTally tally;       // per reason over the checked candidates; every candidate is checked when
                              // nothing is chosen
  int unchecked = 0;          // candidates left unchecked (candidate_checks = until_chosen)
  // The work it took: at most n + n² sweeps and n² look-ahead tentacles for n tentacles per set, and at most
  // Planner::worst_sweep_samples() samples visited per sweep.
  StepWork work;
};

enum class PlanStatus { arrived, destination_invalid, all_blocked, iteration_limit, no_progress };
std::string_view to_string(PlanStatus status);

/// A chosen tentacle as it was driven: from its start state for `length` metres.
struct Segment {
  Tentacle tentacle;
  double length = 0.0;  // [m], at most the tentacle's length
  double zoom = 1.0;
  int step = 0;  // index into PlanResult::steps
};

struct PlanResult {
  PlanStatus status = PlanStatus::iteration_limit;
  std::string message;
  std::vector<Segment> segments;
  std::vector<StepResult> steps;  // every step's candidates, for pictures and markers
  double length() const;          // [m]
  double duration() const;        // [s]
  MotionState end_state() const;
};

/// The planned path as rows (x, y, theta, t), every `spacing` metres along each segment and at each segment's
/// end. Throws InvalidArgument when that is more than kMaxPathPoints (1e7), naming the least spacing.
struct PathPoint {
  double x, y, theta, t;
};
std::vector<PathPoint> path_points(const PlanResult& plan, const MotionState& start, double spacing = 0.1);

/// Whether the destination can be reached at all (spec §7 step 1), or the robot can start from its start.
struct EndpointCheck {
  bool valid = true;
  std::string reason;  // why not, in words, naming the destination or the start
};
using DestinationCheck = EndpointCheck;
using StartCheck = EndpointCheck;

/// The planner of thesis Fig. 5.6. Immutable once built; step() and plan() may run in several threads at
/// once.
///
/// Cost: with n tentacles per set and N = worst_sweep_samples(), one step builds at most n + n² tentacles
/// (the candidates, then at most n look-ahead tentacles from each feasible candidate it passes over) and
/// sweeps each once over at most N samples, with one first_arrival each (at most L / kMinArrivalStep + 2
/// states) and one check_sample per look-ahead tentacle. In the default `until_chosen` mode with a free way
/// on, that is n tentacles, one sweep and one look-ahead tentacle. A plan is at most max_iterations steps,
/// and keeps every step's n tentacles and verdicts. Custom critics and prerequisites add their own cost: a
/// critic's for each of the n candidates, a prerequisite's for each candidate that reaches it.
class Planner {
 public:
  /// Validates the config, the critics' weights (in [0, 1e6]), the prerequisites' reasons (see
  /// validate(EliminationReason); each name once) and, through the checker, the robot; and that
  /// worst_sweep_samples() is at most kMaxSweepSamples, so that no step can exceed it. Without `critics`, the
  /// thesis's heuristic (thesis_critics()), and a ClearanceCritic when config.clearance_weight > 0. The
  /// prerequisites are the FootprintSweep, then the DeadEndLookAhead when config.dead_end_check; each of
  /// `prerequisites` comes after the built-in ones of its stage, in the order given.
  Planner(std::shared_ptr<const CollisionMap> map, Robot robot, PlannerConfig config,
          std::vector<WeightedCritic> critics = {},
          std::vector<std::shared_ptr<const Prerequisite>> prerequisites = {});

  const PlannerConfig& config() const { return config_; }
  const CollisionChecker& checker() const { return checker_; }
  const SpeedSet& speed_set() const { return set_; }

  /// The candidate tentacles from a state at a zoom-in rate.
  std::vector<Tentacle> generate(const MotionState& state, double zoom) const;
  /// Tentacle `index` (in 0..tentacle_count - 1) of generate(state, zoom), alone.
  Tentacle tentacle(const MotionState& state, int index, double zoom) const;
  /// One step: generate, score (the critics), prerequisite selection, final selection (with the
  /// look-aheads). The state as validate(MotionState) takes it, the destination in range (|x|, |y| <= 1e8 m),
  /// zoom in [sigma, 1], travelled_length finite and >= 0.
  StepResult step(const MotionState& state, Vec2 destination, double zoom, double travelled_length) const;
  DestinationCheck check_destination(Vec2 destination) const;
  /// Whether the robot can start from `start` (as validate(MotionState) takes it): on the map, and its
  /// footprint at the start's heading clear of the map's edge, the boundaries and the obstacles, as the first
  /// sample of every tentacle's sweep would find it. plan() does not ask: from a start that fails, every
  /// tentacle is blocked at its first sample.
  StartCheck check_start(const MotionState& start) const;
  /// The whole loop from a start state (as validate(MotionState) takes it).
  PlanResult plan(const MotionState& start, Vec2 destination) const;
  /// The most lattice samples that one sweep of any step can have, over every tentacle of the set at every
  /// zoom in [sigma, 1] and start yaw rate up to kMaxYawRate.
  double worst_sweep_samples() const;

 private:
  PlannerConfig config_;
  SpeedSet set_;
  CollisionChecker checker_;
  std::vector<WeightedCritic> critics_;
  std::vector<std::shared_ptr<const Prerequisite>> prerequisites_;  // the prerequisite selection's, in order
  std::vector<std::shared_ptr<const Prerequisite>> look_aheads_;    // final selection's, in order
  SelectionTally empty_tally_;                                      // their reasons, each counted 0
};

/// Where a tentacle first comes within `tolerance` (in [0, 100] m) of `destination` (|x|, |y| <= 1e8 m),
/// searched up to its length; empty if never. At most L / kMinArrivalStep + 2 states.
std::optional<double> first_arrival(const Tentacle& tentacle, Vec2 destination, double tolerance);

}  // namespace tentacles
