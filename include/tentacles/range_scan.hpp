#pragma once

#include <vector>

#include "tentacles/state.hpp"

namespace tentacles {

/// One laser scan, as sensor_msgs/LaserScan holds it, with the laser's pose in the map frame.
struct RangeScan {
  Pose sensor;                               // laser pose in the map frame at `time`
  double time = 0.0;                         // [s]
  double angle_min = 0.0;                    // first beam, from the sensor heading [rad]
  double angle_increment = 0.0;              // [rad]
  double range_min = 0.0, range_max = 30.0;  // [m]
  // [m], as sensor_msgs/LaserScan: a value below range_min, NaN or -inf is no reading (ignored); above
  // range_max or +inf is "nothing within range_max" (clears along the beam up to range_max, marks nothing)
  std::vector<float> ranges;
};

void validate(const RangeScan& scan);

}  // namespace tentacles
