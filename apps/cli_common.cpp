#include "cli_common.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <limits>

#include "tentacles/error.hpp"
#include "tentacles/params.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles::cli {

namespace {

// The length of the valid UTF-8 sequence at the start of `text`, or 0 when it does not start with one.
std::size_t utf8_sequence_length(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(0);
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xbf;  // the second byte's range, narrower after some leads
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3;
    if (lead == 0xe0) low = 0xa0;   // no overlong forms
    if (lead == 0xed) high = 0x9f;  // no surrogates
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4;
    if (lead == 0xf0) low = 0x90;
    if (lead == 0xf4) high = 0x8f;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (text.size() < length || byte(1) < low || byte(1) > high) return 0;
  for (std::size_t i = 2; i < length; ++i)
    if (byte(i) < 0x80 || byte(i) > 0xbf) return 0;
  return length;
}

std::string hex_escape(unsigned char byte) {
  return fmt::format("\\x{:02x}", byte);
}

[[noreturn]] void reject(std::string_view option, std::string_view text, std::string_view rule) {
  throw UsageError(fmt::format("{} = {}: must be {}", option, text, rule));
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    if (c == '\n' || c == '\r' || c == '\t') {
      out += c == '\n' ? "\\n" : c == '\r' ? "\\r" : "\\t";
      ++i;
      continue;
    }
    const std::size_t length = c >= 0x80 ? utf8_sequence_length(text.substr(i)) : 0;
    // U+0080..U+009F (C2 80..C2 9F) are controls too: 0x9b starts an escape sequence on some terminals.
    const bool c1_control = length == 2 && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0;
    if (length == 0 || c1_control) {
      const std::size_t bytes = c1_control ? 2 : 1;
      for (std::size_t k = 0; k < bytes; ++k) out += hex_escape(static_cast<unsigned char>(text[i + k]));
      i += bytes;
      continue;
    }
    out.append(text.substr(i, length));
    i += length;
  }
  return out;
}

void print_line(std::ostream& stream, std::string_view line) {
  stream << printable(line) << '\n';
}

bool Range::contains(double value) const {
  const bool above = min_open ? value > min : value >= min;
  const bool below = max_open ? value < max : value <= max;
  return above && below;
}

std::string Range::text() const {
  return fmt::format("{}{}, {}{}{}{}", min_open ? '(' : '[', min, max, max_open ? ')' : ']',
                     unit.empty() ? "" : " ", unit);
}

CLI::Validator number_in(std::string option, std::optional<Range> range) {
  std::string description = range ? "in " + range->text() : "a finite number";
  return CLI::Validator(
      [option, range](std::string& text) -> std::string {
        // from_chars reads plain decimal and exponent notation only: no spaces, no hexadecimal.
        const std::string_view digits =
            !text.empty() && text[0] == '+' ? std::string_view(text).substr(1) : text;
        double value = 0.0;
        const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        const std::string rule = range ? "a finite number in " + range->text() : "a finite number";
        if (error == std::errc::result_out_of_range || (error == std::errc() && !std::isfinite(value)))
          reject(option, text, rule);
        if (error != std::errc() || end != digits.data() + digits.size() || digits.empty())
          reject(option, text, "a number");
        if (range && !range->contains(value)) reject(option, text, "in " + range->text());
        text = std::string(digits);
        return {};
      },
      description);
}

CLI::Validator whole_number_in(std::string option, long long min, long long max) {
  return CLI::Validator(
      [option, min, max](std::string& text) -> std::string {
        long long value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size() || value < min || value > max)
          reject(option, text, fmt::format("a whole number in {}..{}", min, max));
        text = std::to_string(value);
        return {};
      },
      fmt::format("in {}..{}", min, max));
}

CLI::Validator whole_number(std::string option) {
  CLI::Validator validator = whole_number_in(std::move(option), INT_MIN, INT_MAX);
  validator.description("a whole number");
  return validator;
}

CLI::Validator seed_number(std::string option) {
  return CLI::Validator(
      [option](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size())
          reject(option, text,
                 fmt::format("a whole number in 0..{}", std::numeric_limits<std::uint64_t>::max()));
        text = std::to_string(value);
        return {};
      },
      "in 0..2^64-1");
}

void naming_option(std::string_view option, const std::function<void()>& check) {
  try {
    check();
  } catch (const InvalidArgument& e) {
    throw UsageError(fmt::format("{}: {}", option, e.what()));
  }
}

void naming_options(const std::vector<std::pair<std::string_view, std::string_view>>& fields,
                    const std::function<void()>& check) {
  try {
    check();
  } catch (const InvalidArgument& e) {
    const std::string_view message = e.what();
    for (const auto& [field, option] : fields)
      if (message.substr(0, field.size() + 3) == std::string(field) + " = ")
        throw UsageError(fmt::format("{}: {}", option, message));
    throw;
  }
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

io::OutputSet output_directory(const std::string& directory, std::vector<std::string> names) {
  if (directory.empty()) throw UsageError("--out = \"\": must name a directory");
  return io::OutputSet(directory, std::move(names), io::OutputSet::MissingDirectory::create);
}

std::string json_text(const nlohmann::json& json, int indent) {
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void apply_overrides(io::Scenario& scenario, const std::optional<std::string>& method,
                     const std::optional<int>& speed_set, const std::optional<std::uint64_t>& seed) {
  if (method) scenario.planner.method = parse_method(*method);
  if (speed_set) {
    naming_option("--speed-set", [&] { validate_speed_set(scenario.planner.pattern, *speed_set); });
    scenario.planner.speed_set = *speed_set;
  }
  if (seed) {
    if (scenario.map.source != io::MapSpec::Source::random)
      throw UsageError("--seed: scenario " + scenario.path.string() + " has no random map");
    scenario.map.random.seed = *seed;
  }
}

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed, const std::string& description) {
  return command.add_option("--seed", seed, description)
      ->transform(seed_number("--seed"))
      ->capture_default_str();
}

CLI::Option* add_speed_sets_option(CLI::App& command, std::vector<int>& speed_sets) {
  return command.add_option("--speed-sets", speed_sets, "Speed sets, comma-separated, each once (0..15)")
      ->transform(whole_number("--speed-sets"))
      ->delimiter(',');
}

void check_speed_sets(const PatternParams& pattern, const std::vector<int>& speed_sets) {
  std::vector<std::string> names;
  for (int k : speed_sets) {
    naming_option("--speed-sets", [&] { validate_speed_set(pattern, k); });
    names.push_back(std::to_string(k));
  }
  check_each_once("--speed-sets", names, "set");
}

void check_each_once(std::string_view option, const std::vector<std::string>& values, std::string_view what) {
  for (auto i = values.begin(); i != values.end(); ++i)
    if (std::find(values.begin(), i, *i) != i)
      throw UsageError(fmt::format("{} = {}: must name each {} once", option, fmt::join(values, ","), what));
}

double longest_tentacle(const PlannerConfig& config) {
  const SpeedSet set(config.pattern, config.speed_set);
  double longest = 0.0;
  for (int j = 0; j < set.tentacle_count(); ++j) longest = std::max(longest, set.length(j));
  if (config.control_period <= 0.0) return longest;
  // Rounded to whole control periods (at least one), a length grows by at most half a period.
  const double period_length = set.speed() * config.control_period;
  return std::max(longest + 0.5 * period_length, period_length);
}

}  // namespace tentacles::cli
