#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "tentacles/io/scenario.hpp"

namespace tentacles::cli {

/// A user-facing error: printed as one line, exits with kExitBadInput (or the given code).
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message, int exit_code = 2)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// A CLI11 check that rejects NaN and infinities with the value in the message.
CLI::Validator finite_number();

/// The output format asked for, or the one that the output file's extension names, or `fallback`.
std::string resolve_format(const std::optional<std::string>& format, const std::string& output,
                           const std::string& fallback);

/// The exit code that a plan's status stands for (see exit_codes.hpp).
int exit_code_for(PlanStatus status);

/// Creates the directory if needed and checks that it can be written; throws UsageError naming it otherwise.
std::filesystem::path prepare_output_directory(const std::string& directory);

/// Applies the command line's overrides to a scenario, with the scenario's own checks.
void apply_overrides(io::Scenario& scenario, const std::optional<std::string>& method,
                     const std::optional<int>& speed_set, const std::optional<std::uint64_t>& seed);

}  // namespace tentacles::cli
