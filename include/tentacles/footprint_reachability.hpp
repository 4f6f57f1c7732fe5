#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/state.hpp"

namespace tentacles {

// Issue 13 point 7 (MRPB): whether a rigid footprint can get from a start pose to a goal at all, whatever a
// planner does. The motions allowed are those of a differential drive that may reverse: driving forward and
// backward, along straight lines and arcs, and turning on the spot. Two searches over poses (x, y, θ) on a
// lattice answer it, each sound for its own verdict:
//  - reachable: a path of such motions, each swept with the whole footprint (no gap between checks), found
//    by a best-first search guided by a route's cost-to-go (a hybrid-A* search: poses exact, one kept a
//    cell of position_step along its heading and a quarter of it across, and heading_step);
//  - unreachable: a relaxation that holds every real motion. Each pose maps to its nearest lattice pose, no
//    footprint point moving more than δ = step·√2/2 + 2R·sin(heading_step/4) (R the footprint's
//    circumscribed radius); so wherever the footprint is free, the footprint shrunk by δ is free at the
//    nearest lattice pose, and a continuous free motion maps to a chain of 26-connected lattice neighbours,
//    each free for the shrunk footprint. When no such chain from the start's lattice pose reaches a lattice
//    pose near the goal, no motion of any kind (not even a holonomic one) does.
// Neither proves: `unknown`. A finer lattice narrows the gap, at a cost in states.

enum class Reachability : std::uint8_t { reachable, unreachable, unknown };
std::string_view to_string(Reachability verdict);

struct ReachabilityParams {
  double position_step = 0.05;  // the lattice's step in x and y [m], in [0.005, 1]
  int headings = 72;            // the lattice's headings over a turn (5° apart), in 8..1440
  // The goal is reached when the axle midpoint is within goal_radius of it [m], in [0, 100]; BARN's rule,
  // as bench-nav judges a run, is 1 m.
  double goal_radius = 1.0;
  std::optional<double> goal_heading;  // and, when set, the heading within heading_tolerance of it [rad]
  double heading_tolerance = 0.1;      // [rad], in [0, π]
  // The path search checks each motion on samples so close that no footprint point moves more than twice
  // this between two, each with the footprint grown by it [m], in [0.0005, 0.05].
  double sweep_margin = 0.002;
  // Each search gives up (unknown) after this many states, in 1..4e9 (the path search keeps about 120 bytes
  // a state, the relaxed one 9); the relaxed search's lattice (a byte a state) must have at most
  // kMaxReachabilityStates states.
  std::int64_t max_states = 10'000'000;
};

/// The most lattice states (cells x cells x headings) a search is built on: 1e9 (a byte each).
inline constexpr double kMaxReachabilityStates = 1e9;

/// Throws InvalidArgument naming the field and the value.
void validate(const ReachabilityParams& params);

/// The footprint shrunk by `margin` [m] (>= 0) on every side: the points whose `margin`-disc the footprint
/// holds (every edge pushed in by it). Empty (no vertices) when nothing is left. A point footprint stays
/// empty.
Footprint shrink(const Footprint& footprint, double margin);

/// δ of the relaxation: the most a footprint point of circumscribed radius `circumscribed_radius` moves
/// between a pose and its nearest lattice pose [m].
double relaxation_margin(const ReachabilityParams& params, double circumscribed_radius);

/// The path search's result.
struct FootprintPath {
  bool found = false;
  // Start ... a pose at the goal. Consecutive poses are joined by one motion: a straight drive (the same
  // heading, forward or backward), a turn on the spot (the same position) or an arc of constant curvature
  // (forward or backward), each swept free.
  std::vector<Pose> poses;
  std::int64_t states = 0;  // lattice cells the search kept a pose in
  bool exhausted = false;   // every pose that its motions reach was searched (the search is not complete)
  // The kept pose whose axle midpoint came nearest to the goal, and that distance [m]: where a search that
  // found nothing got stuck.
  Pose closest;
  double closest_distance = 0.0;
};

/// The relaxed search's result.
struct RelaxedSearch {
  bool goal_reached = false;  // a lattice pose near the goal is free and connected: not proven unreachable
  bool exhausted = false;     // every connected lattice pose was visited
  std::int64_t states = 0;    // free lattice poses visited
  double margin = 0.0;        // δ, by which the footprint was shrunk [m]
  // The visited lattice pose nearest to the goal, and its axle midpoint's distance to it [m]: where the
  // footprint gets stuck when the goal is unreachable.
  Pose closest;
  double closest_distance = 0.0;
};

/// The two searches, and what they found.
struct ReachabilityResult {
  Reachability verdict = Reachability::unknown;
  std::string reason;  // in words
  FootprintPath path;
  RelaxedSearch relaxed;  // run first
  // Reachable: the pose along the path where the footprint comes nearest to an obstacle cell or the map's
  // edge, and that distance (footprint_clearance(), closed_loop.hpp, up to 1 m) [m].
  Pose tightest;
  double tightest_clearance = 0.0;
};

/// The path search alone: from `start` (its footprint free) toward the goal.
FootprintPath find_footprint_path(std::shared_ptr<const CollisionMap> map, const Footprint& footprint,
                                  const Pose& start, Vec2 goal, const ReachabilityParams& params);

/// The relaxed search alone, from the lattice pose nearest to `start`.
RelaxedSearch relaxed_reachability(std::shared_ptr<const CollisionMap> map, const Footprint& footprint,
                                   const Pose& start, Vec2 goal, const ReachabilityParams& params);

/// Both: the relaxed search first; when it reaches the goal, the path search. The start's footprint must be
/// free (else the verdict is unknown, with the reason). Coordinates within 1e8 m, the goal on the map. Cost:
/// each search visits at most params.max_states states of the lattice over the map; each visit costs a
/// footprint clearance (a few distance-field lookups along the outline) and, within about two cells of an
/// obstacle, exact checks of its neighbours or of samples along its motions.
ReachabilityResult footprint_reachability(std::shared_ptr<const CollisionMap> map, const Footprint& footprint,
                                          const Pose& start, Vec2 goal, const ReachabilityParams& params);

}  // namespace tentacles
