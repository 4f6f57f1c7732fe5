#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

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

}  // namespace tentacles::cli
