#include "tentacles/planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "check.hpp"
#include "tentacles/clearance_critic.hpp"
#include "tentacles/dwa.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/prerequisites.hpp"
#include "tentacles/route_critic.hpp"
#include "tentacles/session.hpp"

namespace tentacles {

namespace {

// A prerequisite's reason valid and its name new to the tally, whose counts it keys.
void require_new_reason(const EliminationReason& reason, const std::string& field,
                        const std::vector<ReasonCount>& tally) {
  validate(reason, field);
  if (std::any_of(tally.begin(), tally.end(),
                  [&](const ReasonCount& r) { return r.reason.name == reason.name; }))
    throw InvalidArgument(
        fmt::format("{}.name = \"{}\": must be unique: another prerequisite gives it", field, reason.name));
}

// What tentacle() does to a length when the control period is set: whole periods, at least one.
double quantised_length(double length, double speed, double control_period) {
  if (control_period <= 0.0) return length;
  const double period_length = speed * control_period;
  return std::max(1.0, std::round(length / period_length)) * period_length;
}

}  // namespace

void validate(const PlannerConfig& c) {
  if (c.method != Method::modified && c.method != Method::classic && c.method != Method::dwa)
    detail::fail("method", static_cast<double>(c.method), "modified (0), classic (1) or dwa (2)");
  validate(c.pattern);
  validate_speed_set(c.pattern, c.speed_set);
  detail::require_in("sigma", c.sigma, kMinZoom, 1.0);
  detail::require_in("goal_weight", c.goal_weight, 0.0, kMaxWeight, "1/m");
  detail::require_in("time_weight", c.time_weight, 0.0, kMaxWeight, "1/s");
  if (c.heuristic != Heuristic::euclidean && c.heuristic != Heuristic::route)
    detail::fail("heuristic", static_cast<double>(c.heuristic), "euclidean (0) or route (1)");
  validate(RouteParams{0.0, c.route_wall_weight, c.route_wall_decay});
  detail::require_in("clearance_weight", c.clearance_weight, 0.0, kMaxWeight, "1/m");
  detail::require_above("wanted_clearance", c.wanted_clearance, 0.0, kMaxWantedClearance, "m");
  detail::require_above("arrival_tolerance", c.arrival_tolerance, 0.0, kMaxArrivalTolerance, "m");
  detail::require_count("max_iterations", c.max_iterations, 1, kMaxIterations);
  detail::require_count("progress_window", c.progress_window, 1, kMaxIterations);
  // No step can bring the robot nearer by more than a tentacle's length.
  detail::require_in("min_progress", c.min_progress, 0.0, kMaxTentacleLength, "m");
  detail::require_in("stop_margin", c.stop_margin, 0.0, kMaxStopMargin, "m");
  if (!(c.braking_deceleration == 0.0 || (c.braking_deceleration >= kMinBrakingDeceleration &&
                                          c.braking_deceleration <= kMaxBrakingDeceleration)))
    detail::fail(
        "braking_deceleration", c.braking_deceleration,
        "0 (off) or in " + detail::interval(kMinBrakingDeceleration, kMaxBrakingDeceleration, "m/s^2"));
  detail::require_in("braking_latency", c.braking_latency, 0.0, kMaxBrakingLatency, "s");
  if (c.slower_speed_set != -1 && !(c.slower_speed_set >= 0 && c.slower_speed_set < c.speed_set))
    detail::fail("slower_speed_set", c.slower_speed_set,
                 "-1 (none) or in 0.." + std::to_string(c.speed_set - 1) + " (below speed_set)");
  if (c.faster_speed_set != -1 &&
      !(c.faster_speed_set > c.speed_set && c.faster_speed_set < c.pattern.speed_set_count))
    detail::fail("faster_speed_set", c.faster_speed_set,
                 "-1 (none) or in " + std::to_string(c.speed_set + 1) + ".." +
                     std::to_string(c.pattern.speed_set_count - 1) + " (above speed_set)");
  if (!(c.control_period == 0.0 ||
        (c.control_period >= kMinControlPeriod && c.control_period <= kMaxControlPeriod)))
    detail::fail("control_period", c.control_period,
                 "0 (off) or in " + detail::interval(kMinControlPeriod, kMaxControlPeriod, "s"));
  // Issue 13 point 4 (a).
  if (c.speed_transient && c.method != Method::modified)
    throw InvalidArgument("speed_transient = true: must be false for the " +
                          std::string(to_string(c.method)) +
                          " method (a speed transient is a modified tentacle's)");
  detail::require_in("linear_acceleration", c.linear_acceleration, kMinLinearAcceleration,
                     kMaxLinearAcceleration, "m/s^2");
  detail::require_in("linear_deceleration", c.linear_deceleration, kMinLinearAcceleration,
                     kMaxLinearAcceleration, "m/s^2");
  // What the chosen set implies: its tightest tentacle at the smallest zoom turns within the model's yaw
  // rate, and its longest one, rounded to whole control periods, stays within the longest tentacle.
  // Issue 13 points 2 and 5.
  detail::require_in("footprint_margin", c.footprint_margin, 0.0, kMaxFootprintMargin, "m");
  detail::require_above("pivot_yaw_rate", c.pivot_yaw_rate, 0.0, kMaxYawRate, "rad/s");
  detail::require_in("final_approach_distance", c.final_approach_distance, 0.0, kMaxFinalApproachDistance,
                     "m");
  detail::require_above("yaw_tolerance", c.yaw_tolerance, 0.0, kMaxYawTolerance, "rad");
  // Issue 13 point 7 (MRPB).
  validate_sweep_margin(c.sweep_margin);
  // Issue 13 points 5 and 7.
  if (c.recovery_margin != -1.0 && !(c.recovery_margin >= 0.0 && c.recovery_margin <= c.footprint_margin))
    detail::fail(
        "recovery_margin", c.recovery_margin,
        "-1 (never) or in " + detail::interval(0.0, c.footprint_margin, "m") + " (at most footprint_margin)");
  detail::require_in("reverse_distance", c.reverse_distance, 0.0, kMaxReverseDistance, "m");
  detail::require_in("reverse_speed", c.reverse_speed, kMinSpeed, kMaxSpeed, "m/s");
  const SpeedSet set(c.pattern, c.speed_set);
  const double tightest = set.speed() * std::abs(set.curvature(0)) / c.sigma;
  if (!(tightest <= kMaxYawRate))
    detail::fail("sigma", c.sigma,
                 "at least " + detail::format_rounded_up(c.sigma * tightest / kMaxYawRate) + ": speed set " +
                     std::to_string(c.speed_set) + "'s tightest tentacle turns at " +
                     detail::format_number(tightest) + " rad/s at zoom sigma, at most " +
                     detail::format_number(kMaxYawRate));
  validate(c.dwa);
  if (c.method == Method::dwa && !(set.speed() * c.dwa.sim_time <= kMaxTentacleLength))
    detail::fail("dwa_sim_time", c.dwa.sim_time,
                 "at most " + detail::format_number(kMaxTentacleLength / set.speed()) + " s: speed set " +
                     std::to_string(c.speed_set) + "'s rollouts at " + detail::format_number(set.speed()) +
                     " m/s would be longer than " + detail::format_number(kMaxTentacleLength) + " m");
  const double longest = quantised_length(set.length(set.straight_index()), set.speed(), c.control_period);
  if (!(longest <= kMaxTentacleLength))
    detail::fail("control_period", c.control_period,
                 "shorter: speed set " + std::to_string(c.speed_set) + "'s longest tentacle is " +
                     detail::format_number(longest) + " m in whole control periods, at most " +
                     detail::format_number(kMaxTentacleLength) + " m");
}

bool checks_braking(const PlannerConfig& config) {
  return config.partial_tentacles || config.braking_deceleration > 0.0;
}

double stopping_distance(const PlannerConfig& config, double speed) {
  detail::require_in("speed", speed, 0.0, kMaxSpeed, "m/s");
  const double braking =
      config.braking_deceleration > 0.0 ? speed * speed / (2.0 * config.braking_deceleration) : 0.0;
  return braking + speed * config.braking_latency + config.stop_margin;
}

std::optional<double> first_arrival(const Tentacle& tentacle, Vec2 destination, double tolerance) {
  detail::require_coordinate("destination.x", destination.x);
  detail::require_coordinate("destination.y", destination.y);
  detail::require_in("arrival tolerance", tolerance, 0.0, kMaxArrivalTolerance, "m");
  // Sphere tracing: the distance to the destination changes by at most Δs over Δs of arc, so stepping by the
  // excess distance can never step over the first entry.
  const Pose& start = tentacle.start().pose;
  // Out of reach: the whole tentacle stays farther than the tolerance (with a margin far above round-off).
  if (std::hypot(start.x - destination.x, start.y - destination.y) - tolerance > tentacle.length() + 1e-6)
    return std::nullopt;
  TentacleSample cursor{0.0, 0.0, tentacle.start()};
  cursor = tentacle.step(cursor, 0.0);
  while (true) {
    const double d = std::hypot(cursor.state.pose.x - destination.x, cursor.state.pose.y - destination.y);
    if (d <= tolerance) return cursor.arc_length;
    if (cursor.arc_length >= tentacle.length()) return std::nullopt;
    const double next =
        std::min(tentacle.length(), cursor.arc_length + std::max(d - tolerance, kMinArrivalStep));
    cursor = tentacle.step(cursor, next);
  }
}

Planner::Planner(std::shared_ptr<const CollisionMap> map, Robot robot, PlannerConfig config,
                 std::vector<WeightedCritic> critics,
                 std::vector<std::shared_ptr<const Prerequisite>> prerequisites)
    : config_((validate(config), config)),
      set_(config.pattern, config.speed_set),
      checker_(map, padded_robot(robot, config.footprint_margin), config.check_mode, config.sweep_margin),
      critics_(critics) {
  // Issue 13 point 4 (b): the other sets' planners, with what this one is given, sharing its routes. Their
  // robot is this one's, already padded by footprint_margin.
  auto at_set = [&](int speed_set, std::string_view field) {
    PlannerConfig other = config_;
    other.speed_set = speed_set;
    other.slower_speed_set = other.faster_speed_set = -1;
    other.footprint_margin = 0.0;
    other.recovery_margin = -1.0;
    other.reverse_distance = 0.0;
    const SpeedSet set(other.pattern, speed_set);
    if (checker_.robot().top_speed > 0.0 && set.speed() > checker_.robot().top_speed)
      throw InvalidArgument(fmt::format("{} = {}: v_k = {:.4g} m/s is above {}'s top speed of {:.4g} m/s",
                                        field, speed_set, set.speed(), checker_.robot().name,
                                        checker_.robot().top_speed));
    auto planner = std::make_shared<Planner>(map, checker_.robot(), other, critics, prerequisites);
    return planner;
  };
  std::shared_ptr<Planner> slower, faster;
  if (config_.slower_speed_set >= 0) slower = at_set(config_.slower_speed_set, "slower_speed_set");
  if (config_.faster_speed_set >= 0) faster = at_set(config_.faster_speed_set, "faster_speed_set");
  if (config_.heuristic == Heuristic::route)
    routes_ = std::make_shared<const RouteCache>(
        map, RouteParams{inscribed_radius(checker_.robot().footprint), config_.route_wall_weight,
                         config_.route_wall_decay});
  if (critics_.empty()) {
    critics_ = default_critics(config_, checker_);
    built_critics_ = true;
  }
  for (const auto& other : {slower, faster})
    if (other) other->routes_ = routes_;
  slower_ = std::move(slower);
  faster_ = std::move(faster);
  // Issue 13 points 5 and 7: the recovery's checkers.
  auto turned_around = [&](const Robot& facing) {
    Robot turned = facing;
    for (Vec2& v : turned.footprint.vertices) v = {-v.x, -v.y};
    return std::make_shared<const CollisionChecker>(map, turned, config_.check_mode);
  };
  if (config_.recovery_margin >= 0.0)
    recovery_checker_ = std::make_shared<const CollisionChecker>(
        map, padded_robot(robot, config_.recovery_margin), config_.check_mode);
  if (config_.reverse_distance > 0.0) {
    reverse_checker_ = turned_around(checker_.robot());
    if (recovery_checker_) recovery_reverse_checker_ = turned_around(recovery_checker_->robot());
  }
  for (std::size_t i = 0; i < critics_.size(); ++i) {
    if (!critics_[i].critic) throw InvalidArgument("critics[" + std::to_string(i) + "]: must not be null");
    detail::require_in("critics[" + std::to_string(i) + "].weight", critics_[i].weight, 0.0, kMaxWeight);
  }
  prerequisites_.push_back(std::make_shared<FootprintSweep>());
  if (checks_braking(config_)) prerequisites_.push_back(std::make_shared<BrakingDistance>());
  // dwa_local_planner looks no further than its rollouts: no dead-end look-ahead for Method::dwa.
  if (config_.dead_end_check && config_.method != Method::dwa)
    look_aheads_.push_back(std::make_shared<DeadEndLookAhead>());
  for (std::size_t i = 0; i < prerequisites.size(); ++i) {
    if (!prerequisites[i])
      throw InvalidArgument("prerequisites[" + std::to_string(i) + "]: must not be null");
    (prerequisites[i]->stage() == SelectionStage::prerequisite ? prerequisites_ : look_aheads_)
        .push_back(std::move(prerequisites[i]));
  }
  for (const auto* stage : {&prerequisites_, &look_aheads_})
    for (const auto& prerequisite : *stage) {
      std::vector<EliminationReason> reasons = prerequisite->reasons();
      for (std::size_t j = 0; j < reasons.size(); ++j) {
        EliminationReason& reason = reasons[j];
        require_new_reason(reason, fmt::format("prerequisite {}: reasons[{}]", prerequisite->name(), j),
                           empty_tally_.reasons);
        empty_tally_.reasons.push_back({std::move(reason), prerequisite->stage(), 0});
      }
    }
  empty_tally_.candidates = candidate_count();
  // Here, where every command, experiment and node builds its planner, so that no run drives a speed set that
  // its chair cannot.
  const Robot& chair = checker_.robot();
  if (chair.top_speed > 0.0 && set_.speed() > chair.top_speed)
    throw InvalidArgument(
        fmt::format("speed_set = {}: v_k = {:.4g} m/s is above {}'s top speed of {:.4g} m/s",
                    config_.speed_set, set_.speed(), chair.name, chair.top_speed));
  const double worst = worst_sweep_samples();
  detail::require_at_most(
      "sweep samples", worst, kMaxSweepSamples,
      "the worst sweep of speed set " + std::to_string(config_.speed_set) + " at start yaw rates up to " +
          detail::format_number(kMaxYawRate) + " rad/s on " +
          detail::format_number(checker_.map().grid().resolution()) +
          " m cells: use a coarser map, shorter tentacles (length_scale) or a faster speed set");
}

std::vector<WeightedCritic> Planner::default_critics(const PlannerConfig& config,
                                                     const CollisionChecker& checker) {
  std::vector<WeightedCritic> critics;
  if (config.method == Method::dwa) {
    critics = dwa_critics(config.dwa, checker);
  } else {
    critics = thesis_critics(config.goal_weight, config.time_weight);
    if (config.heuristic == Heuristic::route) critics[0].critic = std::make_shared<RouteCritic>();
  }
  if (config.clearance_weight > 0.0)
    critics.push_back(
        {std::make_shared<ClearanceCritic>(checker, config.wanted_clearance), config.clearance_weight});
  return critics;
}

Planner Planner::with_map(std::shared_ptr<const CollisionMap> map) const {
  if (!map) throw InvalidArgument("map: must not be null");
  Planner planner = *this;
  planner.checker_ = checker_.with_map(map);
  if (built_critics_) planner.critics_ = default_critics(config_, planner.checker_);
  auto moved = [&](const std::shared_ptr<const CollisionChecker>& checker) {
    return checker ? std::make_shared<const CollisionChecker>(checker->with_map(map)) : nullptr;
  };
  planner.recovery_checker_ = moved(recovery_checker_);
  planner.reverse_checker_ = moved(reverse_checker_);
  planner.recovery_reverse_checker_ = moved(recovery_reverse_checker_);
  if (slower_) planner.slower_ = std::make_shared<const Planner>(slower_->with_map(map));
  if (faster_) planner.faster_ = std::make_shared<const Planner>(faster_->with_map(map));
  return planner;
}

Planner Planner::with_prerequisite(std::shared_ptr<const Prerequisite> prerequisite) const {
  if (!prerequisite) throw InvalidArgument("prerequisite: must not be null");
  Planner planner = *this;
  auto& stage =
      prerequisite->stage() == SelectionStage::prerequisite ? planner.prerequisites_ : planner.look_aheads_;
  const auto same = std::find_if(stage.begin(), stage.end(),
                                 [&](const auto& p) { return p->name() == prerequisite->name(); });
  std::vector<EliminationReason> reasons = prerequisite->reasons();
  if (same != stage.end()) {
    const std::vector<EliminationReason> replaced = (*same)->reasons();
    const bool alike = std::equal(reasons.begin(), reasons.end(), replaced.begin(), replaced.end(),
                                  [](const auto& x, const auto& y) { return x.name == y.name; });
    if (!alike)
      throw InvalidArgument(fmt::format("prerequisite {}: its reasons must be those of the one it replaces",
                                        prerequisite->name()));
    *same = prerequisite;
  } else {
    for (std::size_t j = 0; j < reasons.size(); ++j)
      require_new_reason(reasons[j], fmt::format("prerequisite {}: reasons[{}]", prerequisite->name(), j),
                         planner.empty_tally_.reasons);
    // The tally lists the reasons stage by stage, in the prerequisites' order: the new ones after the last of
    // their stage.
    auto& tally = planner.empty_tally_.reasons;
    auto at = tally.end();
    if (prerequisite->stage() == SelectionStage::prerequisite)
      at = std::find_if(tally.begin(), tally.end(),
                        [](const ReasonCount& r) { return r.stage != SelectionStage::prerequisite; });
    for (EliminationReason& reason : reasons)
      at = std::next(tally.insert(at, {std::move(reason), prerequisite->stage(), 0}));
    stage.push_back(prerequisite);
  }
  if (slower_) planner.slower_ = std::make_shared<const Planner>(slower_->with_prerequisite(prerequisite));
  if (faster_) planner.faster_ = std::make_shared<const Planner>(faster_->with_prerequisite(prerequisite));
  return planner;
}

std::shared_ptr<const RouteField> Planner::route(Vec2 destination) const {
  if (!routes_) return nullptr;
  return routes_->get(destination);
}

int Planner::candidate_count() const {
  return config_.method == Method::dwa ? config_.dwa.vx_samples * config_.dwa.vth_samples
                                       : set_.tentacle_count();
}

double Planner::worst_sweep_samples() const {
  if (config_.method == Method::dwa) {
    // A rollout at (v, ω) is v T long with v T κ = ω T, so its samples, max(v T / 0.02, T (v + r_c |ω|) /
    // (0.9 cells)) (sample_spacing), grow with v and |ω|: the fastest, tightest one bounds them all.
    const double v = set_.speed(), omega = config_.dwa.max_vel_theta;
    return checker_.sweep_samples(v * config_.dwa.sim_time * (1.0 + 1e-12), omega / v * (1.0 + 1e-9));
  }
  // A sweep at zoom β of tentacle j covers at most β l_j, rounded to whole periods (at most half a period
  // more, or one period), and its curvature peaks at most at max(ω_max / v for the transient, |κ_j| / σ): the
  // spacing shrinks and the count grows with both, so their bounds bound it.
  const double v = set_.speed();
  const double period_length = v * config_.control_period;
  const double start_curvature = config_.method == Method::modified ? kMaxYawRate / v : 0.0;
  double worst = 0.0;
  for (int j = 0; j < set_.tentacle_count(); ++j) {
    const double length = config_.control_period > 0.0
                              ? std::max(set_.length(j) + 0.5 * period_length, period_length)
                              : set_.length(j);
    // A margin over the round-off of the curvatures that tentacles compute.
    const double curvature =
        std::max(start_curvature, std::abs(set_.curvature(j)) / config_.sigma) * (1.0 + 1e-9);
    worst = std::max(worst, checker_.sweep_samples(length * (1.0 + 1e-12), curvature));
  }
  return worst;
}

bool Planner::plans_speed_transient(const MotionState& state, std::optional<double> speed) const {
  if (!config_.speed_transient || config_.method != Method::modified || !speed) return false;
  const double start_speed = std::max(0.0, *speed);
  return start_speed != set_.speed() &&
         std::abs(state.yaw_rate) <= start_speed * std::abs(set_.curvature(0)) / config_.sigma;
}

Tentacle Planner::tentacle(const MotionState& state, int index, double zoom) const {
  if (config_.method == Method::dwa) {
    detail::require_count("index", index, 0, candidate_count() - 1);
    return generate(state, zoom).at(static_cast<std::size_t>(index));
  }
  TentacleSpec spec = tentacle_spec(set_, index, checker_.robot().rotational_acceleration, zoom);
  // Whole control periods, so that a controller switching on its ticks drives exactly this length.
  spec.length = quantised_length(spec.length, spec.speed, config_.control_period);
  return Tentacle(config_.method, state, spec);
}

std::vector<Tentacle> Planner::generate(const MotionState& state, double zoom,
                                        std::optional<double> speed) const {
  std::vector<Tentacle> tentacles;
  if (config_.method == Method::dwa) {
    // The candidate source of Method::dwa: the dynamic window's samples from this state, anew each step,
    // rolled out from it; zoom does not apply.
    const double alpha = checker_.robot().rotational_acceleration;
    const DynamicWindow window =
        dynamic_window(config_.dwa, set_.speed(), alpha, speed.value_or(set_.speed()), state.yaw_rate);
    const std::vector<TentacleSpec> specs = dwa_samples(config_.dwa, window, alpha);
    tentacles.reserve(specs.size());
    for (const TentacleSpec& spec : specs) tentacles.emplace_back(Method::dwa, state, spec);
    return tentacles;
  }
  tentacles.reserve(set_.tentacle_count());
  // Issue 13 point 4 (a): from the robot's speed, when it is not the set's; not from a turn on the spot,
  // whose curvature at v0 no tentacle of the set has.
  const double start_speed = speed ? std::max(0.0, *speed) : set_.speed();
  const bool transient = plans_speed_transient(state, speed);
  for (int j = 0; j < set_.tentacle_count(); ++j) {
    if (!transient) {
      tentacles.push_back(tentacle(state, j, zoom));
      continue;
    }
    TentacleSpec spec = tentacle_spec(set_, j, checker_.robot().rotational_acceleration, zoom);
    spec.speed_transient = true;
    spec.start_speed = start_speed;
    spec.linear_acceleration = config_.linear_acceleration;
    spec.linear_deceleration = config_.linear_deceleration;
    tentacles.emplace_back(config_.method, state, spec);
  }
  return tentacles;
}

StepResult Planner::step(const MotionState& state, Vec2 destination, double zoom, double travelled_length,
                         std::optional<double> speed) const {
  // Issue 13 point 4 (b): faster in the open, slower in tight places.
  if (faster_) {
    StepResult fast = faster_->step_at_set(state, destination, zoom, travelled_length, speed);
    if (fast.chosen && !fast.verdicts[*fast.chosen].partial) return fast;
  }
  StepResult own = step_at_set(state, destination, zoom, travelled_length, speed);
  if (slower_ && (!own.chosen || own.verdicts[*own.chosen].partial)) {
    StepResult slow = slower_->step_at_set(state, destination, zoom, travelled_length, speed);
    if (slow.chosen && (!own.chosen || !slow.verdicts[*slow.chosen].partial)) return slow;
  }
  return own;
}

StepResult Planner::step_at_set(const MotionState& state, Vec2 destination, double zoom,
                                double travelled_length, std::optional<double> speed) const {
  validate(state, "state");
  detail::require_coordinate("destination.x", destination.x);
  detail::require_coordinate("destination.y", destination.y);
  // Below sigma, the work bound checked when the planner was built would not hold.
  detail::require_in("zoom", zoom, config_.sigma, 1.0);
  detail::require_non_negative("travelled_length", travelled_length);
  if (speed) detail::require_in("speed", *speed, -kMaxSpeed, kMaxSpeed, "m/s");
  StepResult result;
  result.state = state;
  result.zoom = zoom;
  result.tentacles = generate(state, zoom, speed);
  result.verdicts.resize(result.tentacles.size());
  result.tally = empty_tally_;
  // The heuristic needs no collision check, so it comes first: then the checks can go in order of cost.
  const std::shared_ptr<const RouteField> to_goal = route(destination);
  StepContext context{destination, travelled_length, set_.speed(), zoom, this, to_goal.get()};
  // Issue 13 point 7: the candidates' sweeps share what they prove.
  SweepMemo sweep_memo;
  context.sweep_memo = &sweep_memo;
  // Method::dwa scores the distance to the route's part within twice a rollout's reach (dwa.hpp).
  std::vector<Vec2> dwa_path;
  if (config_.method == Method::dwa) {
    dwa_path = local_path(to_goal.get(), {state.pose.x, state.pose.y}, destination,
                          2.0 * set_.speed() * config_.dwa.sim_time);
    context.local_path = &dwa_path;
  }
  // Partial tentacles: every candidate is swept first, as its score needs to know how far it is free; the
  // footprint sweep (the first prerequisite) is then not run again.
  const bool partial = config_.partial_tentacles;
  const double needed_free = checks_braking(config_) ? stopping_distance(config_, set_.speed()) : 0.0;
  for (std::size_t i = 0; i < result.tentacles.size(); ++i) {
    const Tentacle& tentacle = result.tentacles[i];
    CandidateVerdict& verdict = result.verdicts[i];
    verdict.index = tentacle.index();
    const auto arrival = first_arrival(tentacle, destination, config_.arrival_tolerance);
    verdict.arrives = arrival.has_value();
    verdict.checked_length = arrival.value_or(tentacle.length());
    if (partial) {
      const SweepResult sweep = checker_.sweep(tentacle, verdict.checked_length, &sweep_memo);
      ++result.work.sweeps;
      result.work.samples_visited += sweep.visited;
      if (sweep.reason != Elimination::none) {
        if (sweep.free_length >= needed_free) {
          verdict.checked_length = sweep.free_length;
          verdict.blocked_at = sweep.arc_length;
          verdict.arrives = false;
          verdict.partial = true;
        } else {
          verdict.eliminated_by = to_string(sweep.reason);
          verdict.blocked_at = sweep.arc_length;
        }
      }
    }
    const CandidateView view{
        &tentacle, verdict.checked_length,
        verdict.arrives || verdict.partial ? tentacle.state_at(verdict.checked_length) : tentacle.end(),
        verdict.arrives, verdict.partial};
    verdict.goal_distance = std::hypot(view.end.pose.x - destination.x, view.end.pose.y - destination.y);
    double cost = 0.0;
    for (const auto& term : critics_) cost += term.weight * term.critic->score(context, view);
    verdict.cost = cost;
  }
  // The view that the critics scored, again (the arrival's state only for a candidate that arrives).
  auto view_of = [&](int i) {
    const Tentacle& tentacle = result.tentacles[i];
    const CandidateVerdict& verdict = result.verdicts[i];
    return CandidateView{
        &tentacle, verdict.checked_length,
        verdict.arrives || verdict.partial ? tentacle.state_at(verdict.checked_length) : tentacle.end(),
        verdict.arrives, verdict.partial};
  };
  // A candidate passes a stage when none of its prerequisites, in order, eliminates it; the first that does
  // gives the reason it is counted for.
  auto passes = [&](const std::vector<std::shared_ptr<const Prerequisite>>& stage, int i) {
    // Partial tentacles: the footprint sweep ran before the critics; what it eliminated is counted here.
    const bool swept = partial && &stage == &prerequisites_;
    if (swept && !result.verdicts[i].eliminated_by.empty()) {
      result.tally.add(result.verdicts[i].eliminated_by);
      return false;
    }
    for (std::size_t k = swept ? 1 : 0; k < stage.size(); ++k) {
      const auto& prerequisite = stage[k];
      const PrerequisiteVerdict found = prerequisite->check(context, view_of(i), result.work);
      if (found.passed()) continue;
      result.tally.add(found.reason);
      result.verdicts[i].eliminated_by = found.reason;
      result.verdicts[i].blocked_at = found.at;
      return false;
    }
    return true;
  };
  auto check = [&](int i) {
    if (!passes(prerequisites_, i)) return;
    result.verdicts[i].feasible = true;
    ++result.tally.feasible;
  };
  const bool check_all = config_.candidate_checks == CandidateChecks::all || partial;
  std::vector<int> order(result.verdicts.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = static_cast<int>(i);
    if (check_all) check(order[i]);
  }
  // Final selection: the lowest h among the feasible wins (the lower index on a tie), unless a look-ahead
  // passes it over. Checking in this order and stopping at the winner chooses the same one.
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return result.verdicts[a].cost < result.verdicts[b].cost; });
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int i = order[k];
    if (!check_all) check(i);
    if (!result.verdicts[i].feasible || !passes(look_aheads_, i)) continue;
    result.chosen = i;
    result.status = StepStatus::chosen;
    if (!check_all) {
      for (std::size_t rest = k + 1; rest < order.size(); ++rest)
        result.verdicts[order[rest]].checked = false;
      result.unchecked = static_cast<int>(order.size() - k - 1);
    }
    return result;
  }
  result.status = result.tally.feasible == 0 ? StepStatus::all_eliminated : StepStatus::all_passed_over;
  return result;
}

namespace {

// "which spans (x0, y0) to (x1, y1)": the map's extent, for a message about a point off it.
std::string map_extent_text(const OccupancyGrid& grid) {
  double x0, y0, x1, y1;
  grid.to_world({0.0, 0.0}, x0, y0);
  grid.to_world({double(grid.width()), double(grid.height())}, x1, y1);
  return fmt::format("which spans ({:.3f}, {:.3f}) to ({:.3f}, {:.3f})", x0, y0, x1, y1);
}

}  // namespace

DestinationCheck Planner::check_destination(Vec2 destination) const {
  const World& world = checker_.map().world();
  const OccupancyGrid& grid = world.grid;
  if (!std::isfinite(destination.x) || !std::isfinite(destination.y))
    return {false, fmt::format("destination ({}, {}) is not a finite point", destination.x, destination.y)};
  if (!grid.contains(destination.x, destination.y))
    return {false, fmt::format("destination ({}, {}) is off the map, {}", destination.x, destination.y,
                               map_extent_text(grid))};
  const GridPoint g = grid.to_grid(destination.x, destination.y);
  if (checker_.map().obstacle(static_cast<int>(g.x), static_cast<int>(g.y)))
    return {false, fmt::format("destination ({}, {}) is inside an obstacle", destination.x, destination.y)};
  for (const Boundary& boundary : world.boundaries)
    if (violates(boundary, {destination}))
      return {false,
              fmt::format("destination ({}, {}) lies beyond a boundary", destination.x, destination.y)};
  constexpr int kHeadings = 16;
  for (int h = 0; h < kHeadings; ++h) {
    const Pose pose{destination.x, destination.y, 2.0 * std::numbers::pi * h / kHeadings};
    if (checker_.check_pose(pose) == Elimination::none) return {};
  }
  return {false,
          fmt::format("destination ({}, {}) is too tight: the robot's footprint collides there at every "
                      "heading",
                      destination.x, destination.y)};
}

StartCheck Planner::check_start(const MotionState& start) const {
  validate(start, "start");
  const Pose& pose = start.pose;
  const OccupancyGrid& grid = checker_.map().grid();
  if (!grid.contains(pose.x, pose.y))
    return {false, fmt::format("start ({}, {}) is off the map, {}", pose.x, pose.y, map_extent_text(grid))};
  const std::string_view why = [&]() -> std::string_view {
    switch (checker_.check_pose(pose)) {
      case Elimination::none:
        return "";
      case Elimination::off_map:
        return "reaches off the map";
      case Elimination::boundary:
        return "touches or crosses a boundary";
      case Elimination::obstacle:
        return "overlaps an obstacle";
    }
    return "collides";
  }();
  if (why.empty()) return {};
  return {false, fmt::format("start ({}, {}) at heading {} rad: the robot's footprint there {}", pose.x,
                             pose.y, pose.theta, why)};
}

PlanResult Planner::plan(const MotionState& start, Vec2 destination) const {
  // The session offline: each update from the end of the last chosen tentacle, which it drove whole (up to
  // where it enters the arrival circle), in the robot time that the chain takes.
  PlanningSession session(*this, destination, start);
  PlanResult result;
  MotionState state = start;
  double time = 0.0;  // [s]
  std::optional<double> driven;
  double speed = set_.speed();  // [m/s]
  while (true) {
    SessionInput input;
    input.time = time;
    input.measured = state;
    input.driven = driven;
    // As the chain drives: at the last chosen tentacle's speed, and at v_k from the start (spec §8's moving
    // start). Only Method::dwa's window looks at it.
    input.measured_speed = speed;
    SessionUpdate update = session.update(input);
    if (update.step) result.steps.push_back(std::move(*update.step));
    if (update.status == SessionStatus::driving) {
      const Tentacle& tentacle = *update.tentacle;
      result.segments.push_back(
          {tentacle, update.checked_length, update.zoom, static_cast<int>(result.steps.size()) - 1});
      state = tentacle.state_at(update.checked_length);
      time += update.checked_length / tentacle.speed();
      driven = update.checked_length;
      speed = tentacle.speed();
      continue;
    }
    result.message = std::move(update.message);
    switch (update.status) {
      case SessionStatus::arrived:
        result.status = PlanStatus::arrived;
        return result;
      case SessionStatus::blocked:
        result.status = PlanStatus::all_blocked;
        return result;
      case SessionStatus::no_progress:
        result.status = PlanStatus::no_progress;
        return result;
      case SessionStatus::iteration_limit:
        result.status = PlanStatus::iteration_limit;
        return result;
      case SessionStatus::destination_invalid:
        result.status = PlanStatus::destination_invalid;
        return result;
      case SessionStatus::unusable_measurement:
        // A chosen tentacle's end that is out of the core's range: as Planner::step refuses it.
        throw InvalidArgument(result.message);
      case SessionStatus::driving:
      case SessionStatus::committed:
      case SessionStatus::recovering:  // online only
      case SessionStatus::turning:
        break;
    }
    // Offline each update starts at the last chosen tentacle's checked end: nothing is left to commit to.
    throw std::logic_error("Planner::plan: the offline session drove on along a commitment");
  }
}

}  // namespace tentacles
