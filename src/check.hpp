#pragma once

// Validation helpers shared by the core's sources. Messages follow one shape: "<field> = <value>: must be
// <rule>".

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tentacles/error.hpp"
#include "tentacles/limits.hpp"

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

/// "[lo, hi] unit", or "(lo, hi] unit" when the lower end is open.
inline std::string interval(double lo, double hi, std::string_view unit, bool open_low = false) {
  std::string text(open_low ? "(" : "[");
  text.append(format_number(lo)).append(", ").append(format_number(hi)).append("]");
  if (!unit.empty()) text.append(" ").append(unit);
  return text;
}

/// lo <= value <= hi (so finite); NaN fails.
inline void require_in(std::string_view field, double value, double lo, double hi,
                       std::string_view unit = {}) {
  if (!(value >= lo && value <= hi)) fail(field, value, "in " + interval(lo, hi, unit));
}

/// lo < value <= hi.
inline void require_above(std::string_view field, double value, double lo, double hi,
                          std::string_view unit = {}) {
  if (!(value > lo && value <= hi)) fail(field, value, "in " + interval(lo, hi, unit, true));
}

/// An integer count lo..hi.
inline void require_count(std::string_view field, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) fail(field, value, "in " + format_number(lo) + ".." + format_number(hi));
}

/// A coordinate of a position in the world: |value| <= kMaxCoordinate.
inline void require_coordinate(std::string_view field, double value) {
  require_in(field, value, -kMaxCoordinate, kMaxCoordinate, "m");
}

/// A positive value with three significant digits, rounded up: for a bound in a message that must hold.
inline std::string format_rounded_up(double value) {
  if (!(value > 0.0) || !std::isfinite(value)) return format_number(value);
  const double unit = std::pow(10.0, std::floor(std::log10(value)) - 2.0);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", std::ceil(value / unit) * unit);
  return buffer;
}

/// The steps of sampling `length` every `spacing` metres with the last sample at the end: ceil(length /
/// spacing), less one when the length is a whole number of spacings up to round-off.
inline double sample_steps(double length, double spacing) {
  return std::ceil(length / spacing - 1e-9);
}

/// Checks the points of sampling `pieces` lengths that add up to `total_length` every `spacing` metres (a
/// first point, then sample_steps() per piece) against `max_points`; names the spacing and the least one that
/// fits.
inline void require_points(double spacing, double points, double total_length, double pieces,
                           double max_points, std::string_view what) {
  if (points <= max_points) return;
  // Each piece adds at most length / spacing + 1 points.
  const double least = total_length / std::max(1.0, max_points - 1.0 - pieces);
  fail("spacing", spacing,
       "at least " + format_rounded_up(least) + " m: " + format_number(points) + " points for this " +
           format_number(total_length) + " m " + std::string(what) + ", at most " +
           format_number(max_points));
}

/// A size that inputs imply, against the work bound it must stay under.
inline void require_at_most(std::string_view field, double value, double limit, std::string_view why) {
  if (!(value <= limit))
    fail(field, value, "at most " + format_number(limit) + " (" + std::string(why) + ")");
}

}  // namespace tentacles::detail
