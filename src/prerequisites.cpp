#include "tentacles/prerequisites.hpp"

#include <optional>

#include "tentacles/planner.hpp"

namespace tentacles {

std::vector<EliminationReason> FootprintSweep::reasons() const {
  return {{std::string(to_string(Elimination::obstacle)), "by obstacles"},
          {std::string(to_string(Elimination::boundary)), "by boundaries"},
          {std::string(to_string(Elimination::off_map)), "off the map"}};
}

PrerequisiteVerdict FootprintSweep::check(const StepContext& context, const CandidateView& candidate,
                                          StepWork& work) const {
  const SweepResult sweep =
      context.planner->checker().sweep(*candidate.tentacle, candidate.length, context.sweep_memo);
  ++work.sweeps;
  work.samples_visited += sweep.visited;
  if (sweep.reason == Elimination::none) return {};
  return {to_string(sweep.reason), sweep.arc_length};
}

std::vector<EliminationReason> BrakingDistance::reasons() const {
  return {{std::string(kReason), "too short to brake on"}};
}

PrerequisiteVerdict BrakingDistance::check(const StepContext& context, const CandidateView& candidate,
                                           StepWork& work) const {
  const double needed = stopping_distance(context.planner->config(), context.speed);
  if (candidate.length >= needed) return {};
  const Tentacle& tentacle = *candidate.tentacle;
  if (tentacle.length() < needed) return {kReason, tentacle.length()};
  const SweepResult sweep = context.planner->checker().sweep(tentacle, needed);
  ++work.sweeps;
  work.samples_visited += sweep.visited;
  if (sweep.reason == Elimination::none) return {};
  return {kReason, sweep.arc_length};
}

std::vector<EliminationReason> DeadEndLookAhead::reasons() const {
  return {{std::string(kReason), "lead into dead ends"}};
}

PrerequisiteVerdict DeadEndLookAhead::check(const StepContext& context, const CandidateView& candidate,
                                            StepWork& work) const {
  // One that arrives has arrived; one that does not counts whole, so its way on starts at its end.
  if (candidate.arrives || candidate.partial) return {};
  const Planner& planner = *context.planner;
  const CollisionChecker& checker = planner.checker();
  const MotionState& from = candidate.tentacle->end();
  // Proving a dead end needs every tentacle blocked, but not where first: neighbours tend to be blocked
  // where the last one was, so one sample there usually proves it without a sweep.
  std::optional<double> last_blocked_at;
  auto free = [&](int j) {
    const Tentacle next = planner.tentacle(from, j, context.zoom);
    ++work.look_ahead_tentacles;
    const double up_to =
        first_arrival(next, context.destination, planner.config().arrival_tolerance).value_or(next.length());
    if (last_blocked_at && checker.check_sample(next, up_to, *last_blocked_at) != Elimination::none)
      return false;
    const SweepResult sweep = checker.sweep(next, up_to);
    ++work.sweeps;
    work.samples_visited += sweep.visited;
    if (sweep.reason == Elimination::none) return true;
    last_blocked_at = sweep.arc_length;
    return false;
  };
  const int index = candidate.tentacle->index();
  const int count = planner.speed_set().tentacle_count();
  for (int offset = 0; offset < count; ++offset) {
    const int below = index - offset, above = index + offset;
    if (below >= 0 && free(below)) return {};
    if (offset > 0 && above < count && free(above)) return {};
  }
  return {kReason, candidate.length};
}

}  // namespace tentacles
