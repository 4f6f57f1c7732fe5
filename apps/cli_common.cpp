#include "cli_common.hpp"

#include <cmath>

#include "exit_codes.hpp"
#include "tentacles/params.hpp"

namespace tentacles::cli {

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::size_t used = 0;
        double value = 0.0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return "value = \"" + text + "\": must be a number";
        }
        if (used != text.size()) return "value = \"" + text + "\": must be a number";
        if (!std::isfinite(value)) return "value = " + text + ": must be a finite number";
        return {};
      },
      "FINITE");
}

std::string resolve_format(const std::optional<std::string>& format, const std::string& output,
                           const std::string& fallback) {
  if (format) return *format;
  const std::string extension = std::filesystem::path(output).extension().string();
  for (const char* known : {"json", "csv", "svg", "png"})
    if (extension == std::string(".") + known) return known;
  return fallback;
}

int exit_code_for(PlanStatus status) {
  switch (status) {
    case PlanStatus::arrived:
      return kExitOk;
    case PlanStatus::destination_invalid:
      return kExitDestinationInvalid;
    case PlanStatus::all_blocked:
      return kExitAllBlocked;
    case PlanStatus::iteration_limit:
    case PlanStatus::no_progress:
      return kExitNotArrived;
  }
  return kExitInternal;
}

std::filesystem::path prepare_output_directory(const std::string& directory) {
  if (directory.empty()) throw UsageError("--out: must name a directory");
  const std::filesystem::path path(directory);
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw UsageError("--out = " + directory + ": cannot create the directory: " + error.message());
  if (!std::filesystem::is_directory(path, error))
    throw UsageError("--out = " + directory + ": not a directory");
  return path;
}

void apply_overrides(io::Scenario& scenario, const std::optional<std::string>& method,
                     const std::optional<int>& speed_set, const std::optional<std::uint64_t>& seed) {
  if (method) scenario.planner.method = parse_method(*method);
  if (speed_set) {
    validate_speed_set(scenario.planner.pattern, *speed_set);
    scenario.planner.speed_set = *speed_set;
  }
  if (seed) {
    if (scenario.map.source != io::MapSpec::Source::random)
      throw UsageError("--seed: scenario " + scenario.path.string() + " has no random map");
    scenario.map.random.seed = *seed;
  }
}

}  // namespace tentacles::cli
