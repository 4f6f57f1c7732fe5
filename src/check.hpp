#pragma once

// Validation helpers shared by the core's sources. Messages follow one shape: "<field> = <value>: must be
// <rule>".

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tentacles/error.hpp"

namespace tentacles::detail {

inline std::string format_number(double value) {
  char buffer[64];
  if (std::isfinite(value) && value == std::floor(value) && std::abs(value) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  // Prefer the shortest text that reads back to the same value.
  for (int precision = 1; precision <= 17; ++precision) {
    char shorter[64];
    std::snprintf(shorter, sizeof shorter, "%.*g", precision, value);
    if (std::strtod(shorter, nullptr) == value || std::isnan(value)) return shorter;
  }
  return buffer;
}

[[noreturn]] inline void fail(std::string_view field, double value, std::string_view rule) {
  throw InvalidArgument(std::string(field) + " = " + format_number(value) + ": must be " + std::string(rule));
}

inline void require_finite(std::string_view field, double value) {
  if (!std::isfinite(value)) fail(field, value, "a finite number");
}

inline void require_positive(std::string_view field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) fail(field, value, "a finite number > 0");
}

inline void require_non_negative(std::string_view field, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) fail(field, value, "a finite number >= 0");
}

}  // namespace tentacles::detail
