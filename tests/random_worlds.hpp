#pragma once

#include <memory>
#include <random>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/state.hpp"
#include "tentacles/world.hpp"

namespace tentacles::test {

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// The world prepared for collision checks.
inline std::shared_ptr<const CollisionMap> prepare(World world) {
  return std::make_shared<const CollisionMap>(std::make_shared<const World>(std::move(world)));
}

/// The world with these shapes added and rasterised.
inline World with_shapes(World world, const std::vector<Shape>& shapes) {
  for (const Shape& shape : shapes) {
    world.obstacles.push_back(shape);
    rasterize(world.grid, shape);
  }
  return world;
}

/// A square world with `shapes` random circles and rotated rectangles, rasterised.
inline World random_small_world(std::mt19937_64& rng, double size, double resolution, int shapes) {
  World world = empty_world(size, size, resolution);
  for (int i = 0; i < shapes; ++i) {
    const Vec2 centre{uniform(rng, 0.0, size), uniform(rng, 0.0, size)};
    Shape shape = uniform(rng, 0.0, 1.0) < 0.5
                      ? Shape{Circle{centre, uniform(rng, 0.05, 1.5)}}
                      : Shape{Rectangle{centre, uniform(rng, 0.05, 2.0), uniform(rng, 0.05, 2.0),
                                        uniform(rng, -3.0, 3.0)}};
    world.obstacles.push_back(shape);
    rasterize(world.grid, shape);
  }
  return world;
}

/// A state inside a 40 x 40 m world, 5 m from its edges, at any heading and a yaw rate up to 0.2 rad/s.
inline MotionState random_state_in_40m_world(std::mt19937_64& rng) {
  // Braced initialisers evaluate left to right, so the draws come in this order.
  return {{uniform(rng, 5, 35), uniform(rng, 5, 35), uniform(rng, -3.2, 3.2)}, uniform(rng, -0.2, 0.2)};
}

}  // namespace tentacles::test
