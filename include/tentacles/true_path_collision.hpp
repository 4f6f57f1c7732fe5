#pragma once

#include <optional>

#include "tentacles/collision.hpp"
#include "tentacles/execution.hpp"

namespace tentacles {

/// Where the footprint, swept along the true path, first collides; empty when it never does.
struct TruePathCollision {
  Elimination reason = Elimination::none;
  double time = 0.0;  // [s]
  Pose pose;
};
std::optional<TruePathCollision> find_collision(const Execution& execution, const CollisionChecker& checker,
                                                const ExecutionParams& params);

}  // namespace tentacles
