#include "tentacles/follower.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "angles.hpp"
#include "check.hpp"
#include "tentacles/limits.hpp"

namespace tentacles {

namespace {

constexpr double kSearchBehind = 0.2;  // the projection looks this far back along the path ... [m]
constexpr double kSearchAhead = 0.6;   // ... and this far ahead of the last progress [m]

}  // namespace

PlanFollower::PlanFollower(const PlanResult& plan, const MotionState& start, FollowerGains gains,
                           double sample_spacing)
    : segments_(plan.segments), gains_(gains) {
  if (segments_.empty()) throw InvalidArgument("plan: has no segments to follow");
  detail::require_above("sample_spacing", sample_spacing, 0.0, 10.0, "m");
  detail::require_at_most("follower samples", std::ceil(plan.length() / sample_spacing), kMaxPathPoints,
                          "the plan's length / sample_spacing");
  samples_.push_back({0.0, start.pose.x, start.pose.y});
  double s0 = 0.0;
  for (const Segment& segment : segments_) {
    segment_start_.push_back(s0);
    const Tentacle& t = segment.tentacle;
    const std::vector<TentacleSample> along = t.sample(sample_spacing, segment.length, SampleSpacing::even);
    // The first is the previous segment's end, already in.
    for (std::size_t n = 1; n < along.size(); ++n)
      samples_.push_back({s0 + along[n].arc_length, along[n].state.pose.x, along[n].state.pose.y});
    s0 += segment.length;
    segment_end_.push_back(s0);
  }
}

int PlanFollower::segment_at(double s) const {
  const auto it = std::upper_bound(segment_end_.begin(), segment_end_.end(), s);
  return static_cast<int>(std::min<std::ptrdiff_t>(it - segment_end_.begin(), segment_end_.size() - 1));
}

MotionState PlanFollower::planned_at(double s) const {
  const int k = segment_at(s);
  const Segment& segment = segments_[k];
  // Beyond the chain's end the last tentacle goes on, as the robot does on its last command.
  const double local = std::clamp(s - segment_start_[k], 0.0, segment.tentacle.length());
  return segment.tentacle.state_at(local);
}

PlanFollower::Output PlanFollower::update(const Pose& measured, double control_period) {
  // Project the measured position onto the sampled path near the last progress, never backward.
  std::size_t lo = cursor_, hi = cursor_;
  while (lo > 0 && samples_[lo - 1].s >= progress_ - kSearchBehind) --lo;
  while (hi + 1 < samples_.size() && samples_[hi + 1].s <= progress_ + kSearchAhead) ++hi;
  double best_distance = INFINITY, best_s = progress_;
  std::size_t best_index = cursor_;
  const std::size_t last = hi > lo ? hi - 1 : lo;
  for (std::size_t i = lo; i <= last; ++i) {
    const Sample& a = samples_[i];
    const Sample& b = samples_[std::min(i + 1, samples_.size() - 1)];
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double length2 = ex * ex + ey * ey;
    double u = length2 > 0.0 ? ((measured.x - a.x) * ex + (measured.y - a.y) * ey) / length2 : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    const double px = a.x + u * ex, py = a.y + u * ey;
    const double d = std::hypot(measured.x - px, measured.y - py);
    if (d < best_distance) {
      best_distance = d;
      best_s = a.s + u * (b.s - a.s);
      best_index = i;
    }
  }
  // Past the end, progress goes on along the last tentacle: measure it along its heading there.
  const MotionState end = planned_at(length());
  const double beyond = std::cos(end.pose.theta) * (measured.x - end.pose.x) +
                        std::sin(end.pose.theta) * (measured.y - end.pose.y);
  if (best_index + 2 >= samples_.size() && beyond > 0.0) best_s = std::max(best_s, length() + beyond);
  progress_ = std::max(progress_, best_s);
  cursor_ = best_index;

  Output out;
  out.progress = progress_;
  const MotionState planned = planned_at(progress_);
  const double dx = measured.x - planned.pose.x, dy = measured.y - planned.pose.y;
  out.lateral_error = -std::sin(planned.pose.theta) * dx + std::cos(planned.pose.theta) * dy;
  out.heading_error = wrap_angle(measured.theta - planned.pose.theta);
  out.path_error = std::hypot(dx, dy);
  out.off_path = out.path_error > gains_.max_path_error;
  out.finished = progress_ >= length();
  // The command switches on the tick nearest to the robot reaching the next segment's start.
  const Tentacle& here = segments_[segment_at(progress_)].tentacle;
  const double lead = 0.5 * here.speed() * std::max(control_period, 0.0);
  out.segment = out.finished ? static_cast<int>(segments_.size()) - 1 : segment_at(progress_ + lead);
  const Tentacle& tentacle = segments_[out.segment].tentacle;
  const double v = tentacle.speed();
  out.command.speed = v;
  out.command.yaw_rate = tentacle.yaw_rate() - v * (gains_.lateral * out.lateral_error +
                                                    gains_.heading * std::sin(out.heading_error));
  return out;
}

}  // namespace tentacles
