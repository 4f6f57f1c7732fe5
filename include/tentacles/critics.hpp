#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "tentacles/step_context.hpp"

namespace tentacles {

/// A term of the final-selection heuristic (spec §6). Lower is better; weights are applied outside. Critics
/// hold no per-step state (the step's context comes with every call), so one planner can serve several
/// threads. A step scores every candidate before any is checked, so that the checks can go in order of cost.
class Critic {
 public:
  virtual ~Critic() = default;
  virtual std::string_view name() const = 0;
  virtual double score(const StepContext& context, const CandidateView& candidate) const = 0;
};

/// d_g [3.11]: the Euclidean distance from the candidate's end to the destination [m].
class GoalDistanceCritic final : public Critic {
 public:
  std::string_view name() const override { return "goal_distance"; }
  double score(const StepContext& context, const CandidateView& candidate) const override;
};

/// t_path [3.12]: the chosen tentacles' lengths, this candidate's included, over v_k [s].
class PathTimeCritic final : public Critic {
 public:
  std::string_view name() const override { return "path_time"; }
  double score(const StepContext& context, const CandidateView& candidate) const override;
};

struct WeightedCritic {
  std::shared_ptr<Critic> critic;
  double weight = 1.0;
};

/// The thesis's heuristic h = α1 d_g + α2 t_path [5.1].
std::vector<WeightedCritic> thesis_critics(double goal_weight, double time_weight);

}  // namespace tentacles
