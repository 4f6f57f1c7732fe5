#include "loop_options.hpp"

#include <fmt/format.h>

#include <cmath>

#include "cli_common.hpp"
#include "exit_codes.hpp"

namespace tentacles::cli {

void add_loop_options(CLI::App& command, LoopOptions& o) {
  command
      .add_option("--loop", o.loop,
                  "open: plan once, drive the chain; receding: a planning step at --replan-rate; "
                  "replan-on-deviation: follow the chain, plan a new one from the measured state when the "
                  "robot strays more than --replan-deviation from it or the chain ends short")
      ->check(CLI::IsMember({"open", "receding", "replan-on-deviation"}))
      ->capture_default_str();
  command
      .add_option("--replan-rate", o.replan_rate,
                  fmt::format("receding: planning steps per second, the control rate over a whole number "
                              "of ticks [Hz] (default {})",
                              kDefaultReplanRate))
      ->transform(number_in("--replan-rate", Range{0.0, kMaxControlRate, true, false, "Hz"}));
  command
      .add_option(
          "--replan-deviation", o.replan_deviation,
          fmt::format("replan-on-deviation: D, the path error that triggers a re-plan [m] (default {})",
                      kDefaultReplanDeviation))
      ->transform(number_in("--replan-deviation", Range{0.0, kMaxReplanDeviation, true, false, "m"}));
}

std::string loop_option_name(LoopMode mode) {
  return mode == LoopMode::replan_on_deviation ? "replan-on-deviation" : std::string(to_string(mode));
}

int exit_code_for(const LoopRun& run) {
  switch (run.outcome) {
    case DriveOutcome::arrived:
      return run.collision ? kExitTruePathCollided : kExitOk;
    case DriveOutcome::invalid_destination:
      return kExitDestinationInvalid;
    case DriveOutcome::blocked:
      return kExitAllBlocked;
    case DriveOutcome::no_progress:
    case DriveOutcome::time_limit:
    case DriveOutcome::plan_ended:
    case DriveOutcome::replan_limit:
      return kExitNotArrived;
  }
  return kExitInternal;
}

LoopParams loop_params(const LoopOptions& o, double control_rate) {
  LoopParams p;
  p.mode = o.loop == "receding"              ? LoopMode::receding
           : o.loop == "replan-on-deviation" ? LoopMode::replan_on_deviation
                                             : LoopMode::open;
  p.closed_loop.control_rate = control_rate;
  if (o.replan_rate && p.mode != LoopMode::receding) throw UsageError("--replan-rate needs --loop receding");
  if (o.replan_deviation && p.mode != LoopMode::replan_on_deviation)
    throw UsageError("--replan-deviation needs --loop replan-on-deviation");
  const double rate = o.replan_rate.value_or(kDefaultReplanRate);
  const double ticks = control_rate / rate;
  if (p.mode == LoopMode::receding &&
      (rate > control_rate || std::abs(ticks - std::round(ticks)) > 1e-9 * ticks ||
       std::round(ticks) > kMaxTicksPerReplan))
    throw UsageError(fmt::format(
        "--replan-rate = {}: must be the control rate ({} Hz) divided by a whole number of ticks in 1..{}",
        rate, control_rate, kMaxTicksPerReplan));
  if (p.mode == LoopMode::receding) p.closed_loop.ticks_per_replan = static_cast<int>(std::round(ticks));
  p.replan_deviation = o.replan_deviation.value_or(kDefaultReplanDeviation);
  naming_options({{"control_rate", "--control-rate"}, {"replan_deviation", "--replan-deviation"}},
                 [&] { validate(p); });
  return p;
}

}  // namespace tentacles::cli
