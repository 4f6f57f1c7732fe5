// Fuzzes the scenario reader (parse_scenario, the reader of read_scenario). It reads no file and builds no
// world: a scenario's map file and its world are the map_server targets' and the core's.

#include "tentacles/io/scenario.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io_fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tentacles::fuzz::require;
  namespace io = tentacles::io;
  static const std::filesystem::path kFile = "fuzz/scenario.yaml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  io::Scenario s;
  try {
    s = io::parse_scenario(text, kFile);
  } catch (const std::runtime_error& error) {
    // Values may hold line breaks, which the command line escapes where it prints: not checked here.
    tentacles::fuzz::require_clear_error(error, kFile, false);
    return 0;
  }
  // What was accepted, the core accepts too.
  tentacles::validate(s.planner);
  tentacles::validate(s.robot);
  tentacles::validate(s.map.random);
  require(!s.robot.footprint.is_point() || s.robot.name == tentacles::point_robot().name,
          "a point robot only by name");
  require(std::isfinite(s.start.pose.x) && std::isfinite(s.start.pose.y) &&
              std::isfinite(s.start.pose.theta) && std::isfinite(s.start.yaw_rate) &&
              std::isfinite(s.destination.x) && std::isfinite(s.destination.y),
          "a finite start and destination");
  for (const auto& boundary : s.boundaries)
    require(boundary.points.size() >= 2, "boundaries of 2 points or more");
  return 0;
}
