#pragma once

// Issue 14 points 2-3: --people N --unmapped N (and --slow-distance M, --yield-distance M, --predict,
// --people-react, --turn-seen-within S), which the closed-loop runs (simulate --loop receding) and
// bench-nav share; --seed seeds the crowd.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <vector>

#include "tentacles/closed_loop.hpp"

namespace tentacles::cli {

struct CrowdOptions {
  std::optional<int> people;
  std::optional<int> unmapped;
  std::optional<double> slow_distance;   // [m]
  std::optional<double> yield_distance;  // [m]
  bool predict = false;                  // CrowdLoopParams::predict
  bool react = false;                    // --people-react: PedestrianReaction::social_force
  std::optional<double> turn_seen_within;  // --turn-seen-within [s]
  bool wanted() const { return people.has_value() || unmapped.has_value(); }
  /// The first option given that needs --people or --unmapped, or nullptr.
  const char* needs_crowd() const;
};

/// Throws UsageError naming --slow-distance, --yield-distance or --predict when one is given without a crowd
/// (--people or --unmapped).
void require_crowd_for_options(const CrowdOptions& options);

/// The chair's way from `start` to `goal` for placing the crowd: the route's path on `map` for the robot's
/// inscribed radius (route_path), every tenth point of it, or the straight segment where no route reaches
/// the start.
std::vector<Vec2> crowd_route(const std::shared_ptr<const CollisionMap>& map, const Robot& robot, Vec2 start,
                              Vec2 goal);

/// --people N, --unmapped N (each 0..1000), --slow-distance M, --yield-distance M, --people-react,
/// --turn-seen-within S.
void add_crowd_options(CLI::App& command, CrowdOptions& options);

/// The loop among people for one run on `map` along `route` (start first, goal last): make_crowd() with
/// the simulator's pedestrians (0.3 m, 0.5-1.4 m/s, 6 in 10 across the route), its unmapped obstacles
/// (0.3-0.6 m, within 0.6 m of the route, a way kept for a disc of the footprint's half width), nothing
/// within 1.5 m of the route's ends; a 270-degree laser of 541 beams, 10 m, 1 cm noise, seeded with `seed`;
/// the live layer's defaults. Throws UsageError naming --people or --unmapped when the crowd cannot be
/// placed.
CrowdLoopParams crowd_loop_params(const CrowdOptions& options, const CollisionMap& map,
                                  const std::vector<Vec2>& route, std::uint64_t seed, const Robot& robot);

}  // namespace tentacles::cli
