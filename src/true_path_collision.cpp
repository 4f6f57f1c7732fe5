#include "tentacles/true_path_collision.hpp"

namespace tentacles {

std::optional<TruePathCollision> find_collision(const Execution& execution, const CollisionChecker& checker,
                                                const ExecutionParams& params) {
  validate(params);
  const double dt = 1.0 / params.control_rate / params.substeps;
  for (std::size_t i = 0; i < execution.fine.size(); ++i) {
    const Pose& pose = execution.fine[i];
    if (checker.free_arc_length(pose, 0.0) > 0.0) continue;
    const Elimination reason = checker.check_pose(pose);
    if (reason != Elimination::none) return TruePathCollision{reason, static_cast<double>(i) * dt, pose};
  }
  return std::nullopt;
}

}  // namespace tentacles
