#pragma once

// What the YAML readers (scenarios, map_server metadata) share: a strict parse, values for messages, and
// whole numbers read without wrapping.

#include <yaml-cpp/yaml.h>

#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tentacles::io::detail {

/// A YAML syntax error at a 1-based line and column; each reader words it its own way.
class YamlSyntaxError : public std::runtime_error {
 public:
  YamlSyntaxError(int line, int column, const std::string& problem)
      : std::runtime_error(problem), line(line), column(column) {}
  int line;
  int column;
};

/// Parses a YAML text that must hold at most one document. Throws YamlSyntaxError for bad syntax (nesting
/// deeper than yaml-cpp's limit included), and std::runtime_error "<file>: <key path>: ..." for a key that
/// appears twice in a mapping, at any depth (both lines named), for a key that is not plain text (a list or a
/// mapping as a key), and for a second document. An empty text gives a null node.
YAML::Node parse_yaml(std::string_view text, const std::string& file);

/// A node as a message shows it: a scalar as written ('' when empty), a list or a mapping in flow style, as
/// shown_text shows text: an aliased "YAML bomb" costs no more to show than its start.
std::string yaml_text(const YAML::Node& node);

/// Text from a file as a message shows it: cut to about 100 characters ("..." at the end), and a NUL byte
/// written \0, since it would end the message (a C string) there. Other control characters are left to the
/// place that prints the message.
std::string shown_text(std::string_view text);

/// A whole number written in decimal: an optional sign, then digits without leading zeros.
struct WholeNumber {
  bool negative = false;
  std::uint64_t magnitude = 0;  // 2^64 - 1 when beyond_64_bits
  bool beyond_64_bits = false;
};

/// nullopt for anything but a decimal whole number: 1.5, 1e3, 0x10, 0o17, "ten", and 010 (octal in YAML 1.1,
/// ten in YAML 1.2: neither is guessed).
std::optional<WholeNumber> parse_whole_number(std::string_view text);

/// The number as a T, or the T nearest to it (`clamped`) when it lies outside T's range.
template <std::integral T>
struct Fitted {
  T value;
  bool clamped;
};

template <std::integral T>
Fitted<T> fit(const WholeNumber& number) {
  using Limits = std::numeric_limits<T>;
  if (number.negative && number.magnitude > 0) {
    if constexpr (std::is_unsigned_v<T>) {
      return {T{0}, true};
    } else {
      // |min| of a two's complement T, computed without overflow.
      const std::uint64_t largest = static_cast<std::uint64_t>(-(Limits::min() + 1)) + 1;
      if (number.beyond_64_bits || number.magnitude > largest) return {Limits::min(), true};
      // 0 - magnitude wraps to the two's complement of -magnitude, which C++20 converts exactly.
      return {static_cast<T>(static_cast<std::int64_t>(std::uint64_t{0} - number.magnitude)), false};
    }
  }
  if (number.beyond_64_bits || number.magnitude > static_cast<std::uint64_t>(Limits::max()))
    return {Limits::max(), true};
  return {static_cast<T>(number.magnitude), false};
}

}  // namespace tentacles::io::detail
