#include "tentacles/range_scan.hpp"

#include <numbers>

#include "check.hpp"

namespace tentacles {

void validate(const RangeScan& scan) {
  detail::require_coordinate("scan.sensor.x", scan.sensor.x);
  detail::require_coordinate("scan.sensor.y", scan.sensor.y);
  detail::require_finite("scan.sensor.theta", scan.sensor.theta);
  detail::require_finite("scan.time", scan.time);
  constexpr double kTurn = 2.0 * std::numbers::pi;
  detail::require_in("scan.angle_min", scan.angle_min, -kTurn, kTurn, "rad");
  if (!(scan.angle_increment != 0.0 && std::abs(scan.angle_increment) <= kTurn))
    detail::fail("scan.angle_increment", scan.angle_increment,
                 "non-zero and in " + detail::interval(-kTurn, kTurn, "rad"));
  if (!(scan.range_min >= 0.0 && scan.range_min < kMaxScanRange))
    detail::fail("scan.range_min", scan.range_min, "in [0, " + detail::format_number(kMaxScanRange) + ") m");
  if (!(scan.range_max > scan.range_min && scan.range_max <= kMaxScanRange))
    detail::fail("scan.range_max", scan.range_max,
                 "in (" + detail::format_number(scan.range_min) + ", " +
                     detail::format_number(kMaxScanRange) + "] m (above range_min)");
  detail::require_count("scan.ranges.size()", static_cast<double>(scan.ranges.size()), 0, kMaxScanBeams);
}

}  // namespace tentacles
