#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "exit_codes.hpp"
#include "tentacles/io/output_files.hpp"
#include "tentacles/io/scenario.hpp"

namespace tentacles::cli {

/// A user-facing error: printed as one line, exits with kExitBadInput (or the given code).
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message, int exit_code = kExitBadInput)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

enum class RunMode {
  run,         // do the work and write the outputs
  check_only,  // parse, check every option, input and derived size, then stop: no work, nothing written
};

/// What a command runs with: where it prints, and where it leaves its exit code.
struct Context {
  std::ostream& out;  // standard output: tables, and data asked for with -o -
  std::ostream& err;  // standard error: progress and messages
  RunMode mode = RunMode::run;
  int exit_code = kExitOk;
  bool check_only() const { return mode == RunMode::check_only; }
};

/// `text` with every byte that could break the line or drive the terminal escaped: \n, \r, \t, \xNN for the
/// other bytes below 0x20, 0x7f, the C1 controls (U+0080..U+009F) and every byte that is not valid UTF-8. The
/// one function through which the tool prints text that it did not write itself.
std::string printable(std::string_view text);

/// Prints printable(line) and a newline.
void print_line(std::ostream& stream, std::string_view line);

/// A closed or half-open interval of real numbers with its unit, as the tool's messages and help show it.
struct Range {
  double min = 0.0, max = 0.0;
  bool min_open = false, max_open = false;
  std::string_view unit;
  bool contains(double value) const;
  std::string text() const;  // "[0.0001, 100] m", "(0, 1000] Hz"
};

/// The distance between the points of an output's curves (pattern, plan) [m].
inline constexpr Range kOutputSpacing{1e-4, 100.0, false, false, "m"};

/// A CLI11 check that `option` is a finite number inside `range`, or (without a range) any finite number that
/// a core struct's validate() then checks; throws UsageError "--option = <text>: must be ..." otherwise.
CLI::Validator number_in(std::string option, std::optional<Range> range = std::nullopt);
/// A CLI11 check that `option` is a whole number in min..max, written in decimal; it hands CLI11 the
/// canonical decimal text, so that "010" is ten and "-1" never wraps into an unsigned option.
CLI::Validator whole_number_in(std::string option, long long min, long long max);
CLI::Validator seed_number(std::string option);  // 0..2^64-1
/// Any int, for an option whose range a core check gives (a speed set, a tentacle index).
CLI::Validator whole_number(std::string option);

/// Runs `check`, turning a core InvalidArgument ("<field> = <value>: must be <rule>") into a UsageError that
/// names the option it came from: "--zoom: zoom = 0: must be in (0, 1]".
void naming_option(std::string_view option, const std::function<void()>& check);
/// The same for a core struct's validate(): `fields` maps its field names to the options that set them.
void naming_options(const std::vector<std::pair<std::string_view, std::string_view>>& fields,
                    const std::function<void()>& check);

/// The output format asked for, or the one that the output file's extension names, or `fallback`.
std::string resolve_format(const std::optional<std::string>& format, const std::string& output,
                           const std::string& fallback);

/// The exit code that a plan's status stands for (see exit_codes.hpp).
int exit_code_for(PlanStatus status);

/// The files a command writes into its --out directory, all of them or none. Checks the directory and every
/// target at once, so that a command fails before its work rather than after it; creates nothing until the
/// first file is added.
io::OutputSet output_directory(const std::string& directory, std::vector<std::string> names);

/// JSON text with invalid UTF-8 (from a file's strings) replaced rather than thrown on.
std::string json_text(const nlohmann::json& json, int indent = -1);

/// Applies the command line's overrides to a scenario, with the scenario's own checks.
void apply_overrides(io::Scenario& scenario, const std::optional<std::string>& method,
                     const std::optional<int>& speed_set, const std::optional<std::uint64_t>& seed);

/// Registers --seed (0..2^64-1) and --speed-sets (a comma-separated list, checked by check_speed_sets).
CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed, const std::string& description);
CLI::Option* add_speed_sets_option(CLI::App& command, std::vector<int>& speed_sets);

/// Checks a --speed-sets list: each a valid set, none twice.
void check_speed_sets(const PatternParams& pattern, const std::vector<int>& speed_sets);

/// Throws UsageError "--option = a,b,a: must name each <what> once" when a value of a list option repeats.
void check_each_once(std::string_view option, const std::vector<std::string>& values, std::string_view what);

/// A bound on the longest tentacle that a planner configuration drives [m]: its speed set's longest, plus
/// what rounding to whole control periods can add.
double longest_tentacle(const PlannerConfig& config);

}  // namespace tentacles::cli
