#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/critics.hpp"
#include "tentacles/plan_result.hpp"
#include "tentacles/planner_config.hpp"
#include "tentacles/prerequisites.hpp"
#include "tentacles/route.hpp"
#include "tentacles/speed_set.hpp"
#include "tentacles/step_result.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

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
/// on, that is n tentacles, one sweep and one look-ahead tentacle. With partial_tentacles every candidate
/// is swept before it is scored (n sweeps, and one more for each that BrakingDistance checks beyond its
/// checked part); with slower_speed_set or faster_speed_set a step may be taken at up to three sets, each
/// within the bound of its own set. A plan is at most max_iterations steps,
/// and keeps every step's n tentacles and verdicts. Custom critics and prerequisites add their own cost: a
/// critic's for each of the n candidates, a prerequisite's for each candidate that reaches it.
class Planner {
 public:
  /// Validates the config, the critics' weights (in [0, 1e6]), the prerequisites' reasons (see
  /// validate(EliminationReason); each name once) and, through the checker, the robot; and that
  /// worst_sweep_samples() is at most kMaxSweepSamples, so that no step can exceed it. Without `critics`, the
  /// thesis's heuristic (thesis_critics(); with config.heuristic route, a RouteCritic in place of d_g), and a
  /// ClearanceCritic when config.clearance_weight > 0; for Method::dwa, dwa_critics() (and the same
  /// ClearanceCritic). The prerequisites are the FootprintSweep, then the DeadEndLookAhead when
  /// config.dead_end_check (never for Method::dwa, which has no look-ahead); each of
  /// `prerequisites` comes after the built-in ones of its stage, in the order given.
  Planner(std::shared_ptr<const CollisionMap> map, Robot robot, PlannerConfig config,
          std::vector<WeightedCritic> critics = {},
          std::vector<std::shared_ptr<const Prerequisite>> prerequisites = {});

  /// Issue 14 point 1: this planner (config, robot, critics, prerequisites, route cache, slower and faster
  /// planners) on another map of the same grid (require_same_grid), e.g. LiveObstacleLayer::merged() each
  /// planning cycle. Its checkers (the planner's, the recovery's and the reverse ones) and the critics that
  /// the planner built itself (ClearanceCritic, dwa_critics()) move to the new map; the route stays the
  /// one of the map that the planner was built on (the RouteCache is shared, so is what it has built); the
  /// critics and prerequisites given to the constructor are shared as they are. Throws InvalidArgument for a
  /// null map or another grid.
  Planner with_map(std::shared_ptr<const CollisionMap> map) const;
  /// Issue 14 point 3: this planner with `prerequisite` (not null) in place of its prerequisite of the same
  /// name() and stage, or after the others of its stage when it has none; in its slower and faster planners
  /// too. A prerequisite that holds one planning cycle's data (PredictedContact's tracks) is given so, each
  /// cycle. Throws InvalidArgument for a null one, or one whose reasons another prerequisite already gives
  /// (or that differ from those of the one it replaces).
  Planner with_prerequisite(std::shared_ptr<const Prerequisite> prerequisite) const;

  const PlannerConfig& config() const { return config_; }
  const CollisionChecker& checker() const { return checker_; }
  const SpeedSet& speed_set() const { return set_; }

  /// The candidate tentacles from a state at a zoom-in rate: the speed set's. For Method::dwa, the dynamic
  /// window's rollouts (dwa.hpp) from the state's yaw rate and `speed` (empty: v_k), generated each step, at
  /// any zoom.
  std::vector<Tentacle> generate(const MotionState& state, double zoom,
                                 std::optional<double> speed = std::nullopt) const;
  /// Issue 13 point 4 (a): whether generate(state, zoom, speed) builds the tentacles with a speed transient:
  /// config().speed_transient on, `speed` (clamped at 0) not the set's v_k, and the state's |yaw rate| at
  /// most speed x the set's tightest curvature at zoom σ (else a turn on the spot: the thesis's tentacles).
  bool plans_speed_transient(const MotionState& state, std::optional<double> speed) const;
  /// Tentacle `index` (in 0..candidate_count() - 1) of generate(state, zoom), alone.
  Tentacle tentacle(const MotionState& state, int index, double zoom) const;
  /// Candidates per step: the set's tentacle count, or Method::dwa's vx_samples x vth_samples.
  int candidate_count() const;
  /// One step: generate, score (the critics), prerequisite selection, final selection (with the
  /// look-aheads). The state as validate(MotionState) takes it, the destination in range (|x|, |y| <= 1e8 m),
  /// zoom in [sigma, 1], travelled_length finite and >= 0. `speed`, the robot's (|v| <= 50 m/s), is where
  /// Method::dwa's window is centred (empty: v_k); the classic and modified methods do not use it, except
  /// with config().speed_transient (issue 13 point 4 (a)), whose tentacles start at it.
  StepResult step(const MotionState& state, Vec2 destination, double zoom, double travelled_length,
                  std::optional<double> speed = std::nullopt) const;
  DestinationCheck check_destination(Vec2 destination) const;
  /// Whether the robot can start from `start` (as validate(MotionState) takes it): on the map, and its
  /// footprint at the start's heading clear of the map's edge, the boundaries and the obstacles, as the first
  /// sample of every tentacle's sweep would find it. plan() does not ask: from a start that fails, every
  /// tentacle is blocked at its first sample.
  StartCheck check_start(const MotionState& start) const;
  /// The route to `destination` (on the map) when config().heuristic is route, built for it on the first
  /// call and cached for the last RouteCache::kRouteCacheSize destinations (thread-safe); null for euclidean.
  /// step() asks for it, so the first step toward a new destination pays for the search
  /// (PlanningSession's constructor asks first).
  std::shared_ptr<const RouteField> route(Vec2 destination) const;
  /// The whole loop from a start state (as validate(MotionState) takes it).
  PlanResult plan(const MotionState& start, Vec2 destination) const;
  /// The most lattice samples that one sweep of any step can have, over every tentacle of the set at every
  /// zoom in [sigma, 1] and start yaw rate up to kMaxYawRate.
  double worst_sweep_samples() const;
  /// The planners of PlannerConfig::slower_speed_set and faster_speed_set (issue 13 point 4 (b)), null when
  /// not set: the same map, robot, critics, prerequisites and route, at that set.
  const Planner* slower() const { return slower_.get(); }
  const Planner* faster() const { return faster_.get(); }
  /// Issue 13 points 5 and 7: the checker of the recovery where the planner's footprint overlaps something at
  /// the measured pose, the robot padded by PlannerConfig::recovery_margin (null when that is -1).
  const CollisionChecker* recovery_checker() const { return recovery_checker_.get(); }
  /// The checker whose footprint is `checker`'s (the planner's or recovery_checker()) turned by π: a forward
  /// sweep of it from (x, y, θ + π) is the robot's straight reverse from (x, y, θ). Null when
  /// PlannerConfig::reverse_distance is 0.
  const CollisionChecker* reverse_checker(const CollisionChecker& checker) const {
    return &checker == recovery_checker_.get() ? recovery_reverse_checker_.get() : reverse_checker_.get();
  }

 private:
  StepResult step_at_set(const MotionState& state, Vec2 destination, double zoom, double travelled_length,
                         std::optional<double> speed) const;
  // The critics that the planner builds when given none, on `checker`.
  static std::vector<WeightedCritic> default_critics(const PlannerConfig& config,
                                                     const CollisionChecker& checker);

  PlannerConfig config_;
  SpeedSet set_;
  CollisionChecker checker_;
  std::vector<WeightedCritic> critics_;
  std::vector<std::shared_ptr<const Prerequisite>> prerequisites_;  // the prerequisite selection's, in order
  std::vector<std::shared_ptr<const Prerequisite>> look_aheads_;    // final selection's, in order
  SelectionTally empty_tally_;                                      // their reasons, each counted 0
  std::shared_ptr<const RouteCache> routes_;        // heuristic route: the routes built so far; else null
  std::shared_ptr<const Planner> slower_, faster_;  // issue 13 point 4 (b); null when not set
  // Issue 13 points 5 and 7; null when not set.
  std::shared_ptr<const CollisionChecker> recovery_checker_, reverse_checker_, recovery_reverse_checker_;
  bool built_critics_ = false;  // issue 14 point 1: critics_ are default_critics(), which with_map rebuilds
};

/// Where a tentacle first comes within `tolerance` (in [0, 100] m) of `destination` (|x|, |y| <= 1e8 m),
/// searched up to its length; empty if never. At most L / kMinArrivalStep + 2 states.
std::optional<double> first_arrival(const Tentacle& tentacle, Vec2 destination, double tolerance);

}  // namespace tentacles
