#include "tentacles/clearance_critic.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace tentacles {

ClearanceCritic::ClearanceCritic(CollisionChecker checker, double wanted)
    : checker_(std::move(checker)), wanted_(wanted) {
  detail::require_above("wanted_clearance", wanted, 0.0, kMaxWantedClearance, "m");
}

double ClearanceCritic::score(const StepContext&, const CandidateView& candidate) const {
  const Tentacle& tentacle = *candidate.tentacle;
  const double length = std::clamp(candidate.length, 0.0, tentacle.length());
  double total = 0.0;
  const std::vector<TentacleSample> samples = tentacle.sample(kClearanceSpacing, length);
  for (const TentacleSample& sample : samples)
    total += wanted_ - std::min(wanted_, checker_.clearance(sample.state.pose));
  return total / static_cast<double>(samples.size());
}

}  // namespace tentacles
