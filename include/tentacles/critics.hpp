#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "tentacles/geometry.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

/// What the critics know about the step being planned; set once a step through prepare().
struct StepContext {
  Vec2 destination;
  double travelled_length = 0.0;  // length of the tentacles chosen so far [m]
  double speed = 0.0;             // v_k of the speed set [m/s]
};

/// One surviving candidate: the tentacle and the part of it that counts (cut where it enters the arrival
/// circle).
struct CandidateView {
  const Tentacle* tentacle = nullptr;
  double length = 0.0;  // [m]
  MotionState end;      // the state at `length`
};

/// A term of the final-selection heuristic (spec §6). Lower is better; weights are applied outside. Critics
/// hold no per-step state (the step's context comes with every call), so one planner can serve several
/// threads.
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
