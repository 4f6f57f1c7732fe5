#pragma once

// What `plan` and `simulate` share so that, on the same scenario, they plan the same chain from the same
// checked start, and say which: the quantisation of tentacle lengths to whole control periods (spec §8) and
// the start check. Also --no-figures, which `sweep` takes too.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tentacles/io/scenario.hpp"
#include "tentacles/planner.hpp"

namespace tentacles::cli {

/// The controller's rate when neither the command line nor the scenario names one [Hz]: the ROS node's.
inline constexpr double kDefaultControlRate = 30.0;

/// Which control period plan and simulate round tentacle lengths to, and why.
struct Quantisation {
  enum class Source { default_rate, control_rate_option, scenario, no_quantize };
  Source source = Source::default_rate;
  double control_rate = kDefaultControlRate;          // the controller's rate, simulate's ticks [Hz]
  double control_period = 1.0 / kDefaultControlRate;  // its period [s]
  bool rounded = true;  // tentacle lengths in whole periods; false with --no-quantize
  /// PlannerConfig::control_period: the period, or 0 when the lengths are not rounded [s].
  double planner_period() const { return rounded ? control_period : 0.0; }
};

/// The one rule of both commands. The controller's period: 1 / --control-rate when given; else the scenario's
/// planner.control_period when it is > 0; else 1 / kDefaultControlRate. Tentacle lengths are rounded to whole
/// periods of it unless --no-quantize.
Quantisation choose_quantisation(const io::Scenario& scenario, bool no_quantize,
                                 std::optional<double> control_rate_option);

/// Sets config.control_period to q.planner_period() and checks the config, naming --control-rate when it set
/// the period.
void apply_quantisation(const Quantisation& q, PlannerConfig& config);

/// Registers --no-quantize.
CLI::Option* add_no_quantize_option(CLI::App& command, bool& no_quantize);

/// In words, for the commands' summary line: "tentacle lengths in whole control periods of 0.03333 s (30 Hz,
/// the default)", "... (--control-rate 50)", "... (the scenario's planner.control_period)", or "tentacle
/// lengths as the pattern's, not rounded (--no-quantize)".
std::string quantisation_text(const Quantisation& q);

/// For plan.json and run.json: {"control_period": s (0 when not rounded), "control_rate": Hz, "source":
/// "default" | "--control-rate" | "scenario" | "--no-quantize"}.
nlohmann::json quantisation_json(const Quantisation& q);

/// Throws UsageError with exit code kExitStartInvalid (3), "<scenario>: <why>", when the planner cannot start
/// from the scenario's start (Planner::check_start: off the map, or the footprint collides there); with
/// kExitBadInput when the start is outside the core's range (a yaw rate above kMaxYawRate).
void check_scenario_start(const Planner& planner, const io::Scenario& scenario);

/// Fills the fields that a plan's and a run's picture share: the world, the start, the destination and its
/// arrival circle.
template <class Picture>
void show_scenario(Picture& picture, const io::Scenario& scenario, const World& world) {
  picture.world = &world;
  picture.start = scenario.start;
  picture.destination = scenario.destination;
  picture.arrival_tolerance = scenario.planner.arrival_tolerance;
}

/// Registers --no-figures: no PNG or SVG is drawn or written, everything else is written as before.
CLI::Option* add_no_figures_option(CLI::App& command, bool& no_figures);

/// The files a command writes: `data`, then `figures` unless `no_figures`.
std::vector<std::string> output_names(std::vector<std::string> data, const std::vector<std::string>& figures,
                                      bool no_figures);

/// "a, b and c": the names as a list in words.
std::string names_text(const std::vector<std::string>& names);

}  // namespace tentacles::cli
