#include "tentacles/critics.hpp"

#include <cmath>

namespace tentacles {

double GoalDistanceCritic::score(const StepContext& context, const CandidateView& candidate) const {
  return std::hypot(candidate.end.pose.x - context.destination.x,
                    candidate.end.pose.y - context.destination.y);
}

double PathTimeCritic::score(const StepContext& context, const CandidateView& candidate) const {
  return (context.travelled_length + candidate.length) / context.speed;
}

std::vector<WeightedCritic> thesis_critics(double goal_weight, double time_weight) {
  return {{std::make_shared<GoalDistanceCritic>(), goal_weight},
          {std::make_shared<PathTimeCritic>(), time_weight}};
}

}  // namespace tentacles
