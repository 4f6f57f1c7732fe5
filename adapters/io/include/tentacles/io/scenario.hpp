#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/world.hpp"

namespace tentacles::io {

/// Where a scenario's map comes from.
struct MapSpec {
  enum class Source { random, file, geometry } source = Source::random;
  RandomMapParams random;      // source random (its width, height, resolution also size a geometry map)
  std::filesystem::path file;  // source file: a map_server YAML, resolved against the scenario's folder
  std::vector<Shape> shapes;   // source geometry, and extra shapes on any map
  bool unknown_is_free = false;
};

/// A scenario file (YAML), as read: everything needed to build the world and run the planner.
struct Scenario {
  std::filesystem::path path;
  std::string name;
  std::string description;
  MapSpec map;
  std::vector<Boundary> boundaries;
  MotionState start;
  Vec2 destination;
  Robot robot;
  PlannerConfig planner;
};

/// Reads and checks a scenario. Throws std::runtime_error with one line that names the file, the key and the
/// value, e.g. "scenarios/road.yaml: planner.speed_set = 16: must be in 0..15". Unknown keys are errors too:
/// a typo must not silently fall back to a default; so are duplicate keys at any depth, whole numbers that
/// are not whole or do not fit (never wrapped), and a robot without an outline (a point robot only by name,
/// `robot: point`). The file is read by read_file, at most kMaxYamlFileBytes.
Scenario read_scenario(const std::filesystem::path& path);

/// read_scenario on a text already in memory; `path` names it in messages and is the folder against which a
/// relative map file is resolved. Reads no file.
Scenario parse_scenario(std::string_view text, const std::filesystem::path& path);

/// Builds the scenario's world: loads or generates the map, adds shapes and boundaries. Random maps keep the
/// start and the destination clear.
std::shared_ptr<World> build_world(const Scenario& scenario);

}  // namespace tentacles::io
