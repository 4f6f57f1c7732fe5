#pragma once

#include <cstdint>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/geometry.hpp"
#include "tentacles/range_scan.hpp"
#include "tentacles/world.hpp"

namespace tentacles {

// Issue 14 point 2: what no map holds, for the simulator. Seeded pedestrians walking back and forth along
// straight paths on the map's free space (some across the chair's route), unmapped static obstacles on or
// near the route, and a simulated LIDAR that sees the map, the obstacles and the pedestrians. By default the
// people walk blind: they do not avoid the chair, so a chair at rest can be walked into (drive_closed_loop
// counts that apart from a collision while the chair moves); with PedestrianReaction::social_force they avoid
// it as people do, late (crowd_simulation.hpp).

/// A pedestrian: a disc walking from `from` to `to` and back, forever, at a constant speed, standing still
/// for `pause` at each end.
struct Pedestrian {
  Vec2 from, to;               // the path's ends, distinct [m]
  double speed = 1.0;          // [m/s]
  double phase = 0.0;          // how far it has walked along the back-and-forth at time 0 [m]
  double radius = 0.3;         // [m]
  bool crosses_route = false;  // its path was drawn across the route
  double pause = 0.0;          // standing at `to`, then at `from`, before turning back [s]
  // With PedestrianReaction::social_force: how long after the chair comes into view it starts avoiding
  // it [s]; the blind pedestrians of position() ignore it.
  double reaction_time = 0.0;
};

/// Where the pedestrian's centre is at `time` [s] (any finite time, negative too): at time phase / speed
/// (without its pauses) it has walked from `from` to `to` and back, the cycle 2 |to - from| / speed + 2 pause
/// long.
Vec2 position(const Pedestrian& pedestrian, double time);

/// How the pedestrians walk.
enum class PedestrianReaction : std::uint8_t {
  none,          // blind: each walks its path as position() says, through the chair and the others
  social_force,  // they avoid the chair, each other, the walls and the unmapped obstacles (CrowdSimulation)
};

/// Helbing & Molnár's social force model (Phys. Rev. E 51, 4282, 1995), per unit mass: a pedestrian relaxes
/// toward its desired velocity (its own speed toward the end of its path it walks to) with time constant τ,
/// and is pushed from each other pedestrian, the chair, the walls and the unmapped obstacles by A exp(-gap /
/// B), the gap between the bodies' edges, each with its own A and B. H&M's potentials V⁰ exp(-b / σ) give
/// A = V⁰ / σ and B = σ; here they act on the gap rather than on the distance between centres, so that two
/// discs of 0.3 m feel H&M's push at contact rather than 0.6 m apart. The walls' short-range push is Helbing,
/// Farkas & Vicsek's (Nature 407, 487, 2000), so that a pedestrian may walk or stand near a wall rather than
/// being held a metre off it. What lies outside a pedestrian's field of view (2φ about the direction it wants
/// to walk) pushes it c times as hard; the chair not at all: a pedestrian avoids the chair only reaction_time
/// (drawn per pedestrian) after it comes into view within chair_notice_range, so that some step in late.
/// Beyond H&M, a push from something in front of the pedestrian gets a part `side_step` of it across, to the
/// pedestrian's right, so that it walks round what stands in its way rather than halting in front of it (the
/// purely repulsive model deadlocks there; H&M's elliptical potentials do the like).
struct SocialForceParams {
  double relaxation_time = 0.5;  // τ (H&M: 0.5 s) [s], in (0, 100]
  double person_strength = 7.0;  // A between people: H&M's V⁰_ab / σ = 2.1 m²/s² / 0.3 m [m/s²], in [0, 1000]
  double person_range = 0.3;     // B: H&M's σ [m], in (0, 10]
  double chair_strength = 50.0;  // from the chair: H&M's U⁰_aB / R = 10 m²/s² / 0.2 m [m/s²], in [0, 1000]
  double chair_range = 0.2;      // H&M's R [m], in (0, 10]
  double wall_strength = 25.0;  // walls and unmapped obstacles: HFV's A = 2000 N / 80 kg [m/s²], in [0, 1000]
  double wall_range = 0.08;     // HFV's B [m], in (0, 10]
  double side_step = 0.5;       // the part of a push from in front turned to the right [-], in [0, 10]
  double view_angle = 3.490658503988659;  // 2φ (H&M: 200 degrees) [rad], in (0, 2π]
  double out_of_view_weight = 0.5;        // c (H&M: 0.5) [-], in [0, 1]
  double max_speed_factor = 1.3;          // the speed is capped at this times the desired one (H&M) [-], in
                                          // [1, 10]
  double chair_notice_range = 8.0;        // [m], in [0, 1000]
  // Each pedestrian's reaction time to the chair is drawn in [min, max]: an assumption, the 0.5-1.5 s of
  // people's perception-reaction times to an unexpected object (Green 2000, for drivers) [s], in [0, 60].
  double min_reaction_time = 0.5;
  double max_reaction_time = 1.5;
  double arrival_distance = 0.2;  // a pedestrian turns back this near its path's end [m], in (0, 10]
  // A pedestrian that has walked slower than a fifth of its speed for this long (held up by the chair or
  // others, not standing at its path's end) turns back, as people give up a way that stays blocked: an
  // assumption [s], in (0, 3600]; without it the model's people wait in front of the chair for good.
  double give_up_time = 3.0;
  // Pushes from farther than this are left out (exp(-10) of A at B = 0.3 m), and the walls' from farther
  // than the radius plus ten wall_range [m], in (0, 100].
  double interaction_range = 3.0;
  double time_step = 0.01;  // the integration's longest step (semi-implicit Euler) [s], in (0, 1]
};

/// Throws InvalidArgument naming the field and the value (`social.relaxation_time = 0: ...`).
void validate(const SocialForceParams& params);

struct Crowd {
  std::vector<Pedestrian> people;
  std::vector<Shape> unmapped;  // static obstacles that the map does not hold
  PedestrianReaction reaction = PedestrianReaction::none;
  SocialForceParams social;  // with PedestrianReaction::social_force
};

/// The seeded crowd's settings. Ranges beside each field; the same params, map and route give the same crowd
/// on every machine (std::mt19937_64, uniforms drawn by hand as random_obstacle_world draws them).
struct CrowdParams {
  int people = 0;                 // pedestrians, in 0..1000
  int unmapped = 0;               // unmapped static obstacles, in 0..1000
  std::uint64_t seed = 1;         // any
  double person_radius = 0.3;     // [m], in (0, 5]
  double min_person_speed = 0.5;  // [m/s], in (0, 10]
  double max_person_speed = 1.4;  // [m/s], in [min_person_speed, 10]
  double crossing_share = 0.6;    // probability that a pedestrian's path crosses the route [-], in [0, 1]
  double min_path_length = 2.0;   // of a pedestrian's path [m], in (0, 1000]
  double max_path_length = 8.0;   // [m], in [min_path_length, 1000]
  double max_pause = 0.0;  // each pedestrian stands at its path's ends for a time drawn in [0, this] [s], in
                           // [0, 3600]; 0 draws nothing, so that the other draws stay as they were
  double min_obstacle_size = 0.3;  // smallest disc diameter and box side [m], in (0, 100]
  double max_obstacle_size = 0.6;  // largest [m], in [min_obstacle_size, 100]
  double route_offset = 0.6;  // an unmapped obstacle's centre lies at most this far from the route [m], in
                              // [0, 100]
  // Nothing of the crowd comes nearer than this to the route's start and end: no unmapped obstacle, no point
  // of a pedestrian's disc along its whole path [m], in [0, 1000].
  double keep_clear = 1.5;
  // With a positive radius, each unmapped obstacle is kept only if a disc of this radius can still go from
  // the route's start to its end among the map's obstacles and the unmapped ones placed so far: a path of
  // 8-connected cells whose centres lie at least this far from every obstacle cell's centre (and from the
  // map's edge) links the start's cell and the end's cell [m], in [0, 100]. 0: no such guarantee.
  double keep_passable = 0.0;
  // How the pedestrians walk; with social_force each one's reaction time is drawn from a generator of its
  // own (seeded from `seed`), so that the paths and obstacles stay those drawn without it.
  PedestrianReaction reaction = PedestrianReaction::none;
  SocialForceParams social;
};

/// Throws InvalidArgument naming the field and the value.
void validate(const CrowdParams& params);

/// A seeded crowd on `map`'s free space about `route` (a polyline from the chair's start to its goal, at
/// least one point, each on the map; the straight segment from start to goal will do, or the route's path).
/// What it guarantees, by rejecting draws (up to 10,000 per pedestrian and per obstacle, of which at most 100
/// an obstacle's passage is searched for, each search a distance field and a breadth-first search over the
/// map's cells; throws InvalidArgument naming the count when one cannot be placed):
///  - a pedestrian's disc stays clear of every map obstacle cell (and on the map) along its whole path, so
///    it walks on free space, at a speed in [min_person_speed, max_person_speed]; a crossing one's path
///    crosses the route polyline (at a point drawn along it), the others' lie anywhere on the map;
///  - an unmapped obstacle (a disc or a rotated box, half each) does not overlap a map obstacle cell, lies
///    on the map, and its centre lies within route_offset of the route;
///  - nothing of the crowd within keep_clear of the route's start and end; and with keep_passable, the
///    passage above. Pedestrians may walk through unmapped obstacles and each other (they are ghosts to one
///    another); the goal may still be blocked at times by a pedestrian passing near it.
Crowd make_crowd(const CrowdParams& params, const CollisionMap& map, const std::vector<Vec2>& route);

/// The crowd at `time`: the unmapped obstacles and every pedestrian as a Circle at its position.
std::vector<Shape> crowd_shapes(const Crowd& crowd, double time);

/// The least distance from a convex polygon (counter-clockwise, or a single point) to any of the shapes [m]:
/// 0 when they touch or overlap; `limit` when none is nearer.
double polygon_clearance(const std::vector<Vec2>& polygon, const std::vector<Shape>& shapes, double limit);

/// A simulated planar LIDAR mounted on the robot.
struct LidarParams {
  int beams = 541;                          // in 1..100000; the first and last at the field of view's ends
  double field_of_view = 4.71238898038469;  // 270 degrees [rad], in (0, 2π]
  double range_min = 0.05;                  // [m], in [0, range_max)
  double range_max = 10.0;                  // [m], in (0, 1000]
  double range_noise = 0.01;                // standard deviation of a range, Gaussian [m], in [0, 10]
  std::uint64_t seed = 1;                   // of the noise, any
  Pose mount;  // the laser in the robot's body frame (x forward) [m, rad]; |x|, |y| <= 50 m
};

/// Throws InvalidArgument naming the field and the value.
void validate(const LidarParams& params);

/// One scan from the robot at `robot` (map frame) at `time`: beam i at angle_min + i angle_increment from the
/// laser's heading, angle_min = -field_of_view / 2 (one beam: 0). Each range is the exact distance along the
/// beam to the first thing it meets: an obstacle cell of `map` (is_obstacle, the grid traversed cell by cell,
/// the distance to where the beam enters the cell's square), an unmapped obstacle or a pedestrian at `time`
/// (ray against disc and box, exactly); the map's boundary lines are painted, not seen. Then Gaussian noise
/// (Box-Muller from std::mt19937_64 seeded by params.seed and `scan_index`: the same seed and index give the
/// same scan on every machine). Nothing within range_max, or a beam leaving the map: +inf; a true range below
/// range_min is reported as it is (no reading, as a real laser's); a noisy one below range_min is raised to
/// range_min, above range_max becomes +inf. A laser off the map sees only the
/// crowd. Cost: per beam, at most range_max / resolution x 2 + 2 cells, and one test per shape.
RangeScan simulate_scan(const World& map, const Crowd& crowd, const Pose& robot, double time,
                        const LidarParams& params, std::uint64_t scan_index = 0);
/// The same among `shapes` (the crowd's at that time, as a CrowdSimulation has them) instead of a crowd.
RangeScan simulate_scan_among(const World& map, const std::vector<Shape>& shapes, const Pose& robot,
                              double time, const LidarParams& params, std::uint64_t scan_index = 0);

/// The noiseless range along one ray from `origin` at heading `angle` [rad], as simulate_scan() finds it,
/// up to `range_max` (infinity when nothing is within it) [m].
double cast_ray(const World& map, const std::vector<Shape>& shapes, Vec2 origin, double angle,
                double range_max);

}  // namespace tentacles
