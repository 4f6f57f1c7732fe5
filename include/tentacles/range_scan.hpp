#pragma once

#include <vector>

#include "tentacles/state.hpp"

namespace tentacles {

/// Issue 14 point 1: one sweep of a planar range sensor (a LIDAR), as sensor_msgs/LaserScan carries it, with
/// the sensor's pose in the map frame at the time of the sweep (the ROS node looks it up in tf).
///
/// Beam i leaves the sensor at heading sensor.theta + angle_min + i * angle_increment and reads ranges[i]:
/// - a value in [range_min, range_max] is a return: an obstacle at that range;
/// - a value below range_min, NaN or -inf is no reading: the beam is ignored;
/// - a value above range_max or +inf is "nothing within range_max": the beam clears up to range_max and marks
///   nothing.
/// Every beam is taken from the one pose (no motion during the sweep is modelled).
struct RangeScan {
  Pose sensor;                   // the laser's pose in the map frame at `time`
  double time = 0.0;             // [s]
  double angle_min = 0.0;        // first beam, from the sensor's heading [rad], in [-2π, 2π]
  double angle_increment = 0.0;  // between beams [rad], finite, non-zero, |.| <= 2π
  double range_min = 0.0;        // [m], in [0, kMaxScanRange)
  double range_max = 30.0;       // [m], in (range_min, kMaxScanRange]
  std::vector<float> ranges;     // [m], at most kMaxScanBeams of them; any float (see above)
};

/// Throws InvalidArgument naming the field (`scan.angle_increment = 0: must be ...`) unless: the sensor's x
/// and y within kMaxCoordinate, its heading and the time finite; angle_min in [-2π, 2π]; angle_increment
/// finite, non-zero and at most 2π in magnitude; 0 <= range_min < range_max <= kMaxScanRange; at most
/// kMaxScanBeams ranges. The ranges themselves may be anything (NaN and infinities have their meaning above).
void validate(const RangeScan& scan);

}  // namespace tentacles
