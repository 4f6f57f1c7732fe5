#include "planning_options.hpp"

#include <fmt/format.h>

#include "cli_common.hpp"
#include "exit_codes.hpp"
#include "tentacles/error.hpp"

namespace tentacles::cli {

Quantisation choose_quantisation(const io::Scenario& scenario, bool no_quantize,
                                 std::optional<double> control_rate_option) {
  Quantisation q;
  if (control_rate_option) {
    q.source = Quantisation::Source::control_rate_option;
    q.control_rate = *control_rate_option;
    q.control_period = 1.0 / *control_rate_option;
  } else if (scenario.planner.control_period > 0.0) {
    q.source = Quantisation::Source::scenario;
    q.control_period = scenario.planner.control_period;
    q.control_rate = 1.0 / scenario.planner.control_period;
  }
  if (no_quantize) {
    q.source = Quantisation::Source::no_quantize;
    q.rounded = false;
  }
  return q;
}

void apply_quantisation(const Quantisation& q, PlannerConfig& config) {
  config.control_period = q.planner_period();
  naming_options({{"control_period", "--control-rate"}}, [&] { validate(config); });
}

CLI::Option* add_no_quantize_option(CLI::App& command, bool& no_quantize) {
  return command.add_flag(
      "--no-quantize", no_quantize,
      "Keep the pattern's tentacle lengths instead of rounding them to whole control periods "
      "(plan and simulate round them alike)");
}

std::string quantisation_text(const Quantisation& q) {
  if (!q.rounded) return "tentacle lengths as the pattern's, not rounded (--no-quantize)";
  std::string why;
  switch (q.source) {
    case Quantisation::Source::default_rate:
      why = fmt::format("{:.4g} Hz, the default", q.control_rate);
      break;
    case Quantisation::Source::control_rate_option:
      why = fmt::format("--control-rate {:.4g}", q.control_rate);
      break;
    case Quantisation::Source::scenario:
      why = fmt::format("{:.4g} Hz, the scenario's planner.control_period", q.control_rate);
      break;
    case Quantisation::Source::no_quantize:
      break;
  }
  return fmt::format("tentacle lengths in whole control periods of {:.4g} s ({})", q.control_period, why);
}

nlohmann::json quantisation_json(const Quantisation& q) {
  std::string source;
  switch (q.source) {
    case Quantisation::Source::default_rate:
      source = "default";
      break;
    case Quantisation::Source::control_rate_option:
      source = "--control-rate";
      break;
    case Quantisation::Source::scenario:
      source = "scenario";
      break;
    case Quantisation::Source::no_quantize:
      source = "--no-quantize";
      break;
  }
  return {{"control_period", q.planner_period()}, {"control_rate", q.control_rate}, {"source", source}};
}

void check_scenario_start(const Planner& planner, const io::Scenario& scenario) {
  StartCheck check;
  try {
    check = planner.check_start(scenario.start);
  } catch (
      const InvalidArgument& e) {  // a state outside the core's range: "start.yaw_rate = 50: must be ..."
    throw UsageError(scenario.path.string() + ": " + e.what());
  }
  if (!check.valid) throw UsageError(scenario.path.string() + ": " + check.reason, kExitStartInvalid);
}

CLI::Option* add_no_figures_option(CLI::App& command, bool& no_figures) {
  return command.add_flag("--no-figures", no_figures,
                          "Draw and write no PNG or SVG (the rest is written as before; figures already in "
                          "--out are left as they were)");
}

std::vector<std::string> output_names(std::vector<std::string> data, const std::vector<std::string>& figures,
                                      bool no_figures) {
  if (!no_figures) data.insert(data.end(), figures.begin(), figures.end());
  return data;
}

std::string names_text(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return text;
}

}  // namespace tentacles::cli
