// Prints where tentacle 68 of speed set 0 ends when the robot still turns at tentacle 0's yaw rate (thesis
// Fig. 2.2).
#include <cstdio>

#include "tentacles/pattern.hpp"
#include "tentacles/robot.hpp"

int main() {
  const tentacles::PatternParams params;
  const tentacles::SpeedSet set(params, 0);
  const tentacles::MotionState start{{0.0, 0.0, 0.0}, set.yaw_rate(0)};
  const auto pattern = tentacles::make_pattern(params, tentacles::Robot{}.rotational_acceleration,
                                               tentacles::Method::modified, start, 0);
  const auto end = pattern[68].end();
  std::printf("tentacle 68 ends at x=%.4f y=%.4f theta=%.4f yaw_rate=%.4f\n", end.pose.x, end.pose.y,
              end.pose.theta, end.yaw_rate);
  return end.pose.x > 0.0 ? 0 : 1;
}
