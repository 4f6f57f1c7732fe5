#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tentacles/io/scenario.hpp"

namespace tentacles {
namespace {

const std::filesystem::path kScenarios = TENTACLES_SOURCE_DIR "/scenarios";

std::filesystem::path write_scenario(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("tentacles-scenario-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

const char* kValid = R"(
name: tiny
map: {source: geometry, width: 20, height: 10, resolution: 0.05,
      shapes: [{circle: {x: 10, y: 5, radius: 1}}, {rectangle: {x: 15, y: 2, length: 2, width: 1, yaw: 0.3}}]}
boundaries:
  - {points: [[0, 1], [20, 1]], drivable: left}
start: {x: 1, y: 5, theta: 0.1, yaw_rate: 0.02}
destination: {x: 18, y: 5}
robot: {footprint: [[-0.3, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.3, 0.2]], track_width: 0.4}
planner: {method: classic, speed_set: 3, goal_weight: 2, time_weight: 0.5, arrival_tolerance: 1.5, max_iterations: 40}
)";

TEST(Scenario, ReadsEveryKey) {
  const io::Scenario s = io::read_scenario(write_scenario("valid.yaml", kValid));
  EXPECT_EQ(s.name, "tiny");
  EXPECT_EQ(s.map.source, io::MapSpec::Source::geometry);
  ASSERT_EQ(s.map.shapes.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<Rectangle>(s.map.shapes[1]).yaw, 0.3);
  ASSERT_EQ(s.boundaries.size(), 1u);
  EXPECT_EQ(s.boundaries[0].drivable, DrivableSide::left);
  EXPECT_DOUBLE_EQ(s.start.pose.theta, 0.1);
  EXPECT_DOUBLE_EQ(s.start.yaw_rate, 0.02);
  EXPECT_DOUBLE_EQ(s.destination.x, 18.0);
  EXPECT_EQ(s.robot.footprint.vertices.size(), 4u);
  EXPECT_DOUBLE_EQ(s.robot.track_width, 0.4);
  EXPECT_EQ(s.planner.method, Method::classic);
  EXPECT_EQ(s.planner.speed_set, 3);
  EXPECT_DOUBLE_EQ(s.planner.goal_weight, 2.0);
  EXPECT_DOUBLE_EQ(s.planner.time_weight, 0.5);
  EXPECT_DOUBLE_EQ(s.planner.arrival_tolerance, 1.5);
  EXPECT_EQ(s.planner.max_iterations, 40);
  const auto world = io::build_world(s);
  EXPECT_EQ(world->grid.width(), 400);
  EXPECT_EQ(world->grid.height(), 200);
  EXPECT_EQ(world->grid.at(200, 100), OccupancyGrid::kOccupied);  // the circle's centre
  EXPECT_EQ(world->grid.at(20, 100), OccupancyGrid::kFree);
}

TEST(Scenario, ShippedScenariosAllLoad) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    io::Scenario s;
    ASSERT_NO_THROW(s = io::read_scenario(entry.path())) << entry.path();
    EXPECT_FALSE(s.name.empty());
  }
  EXPECT_GE(count, 7);
}

struct Malformed {
  std::string label;
  std::string from;  // text in kValid to replace
  std::string to;
  std::string must_mention;
};

class ScenarioRejects : public ::testing::TestWithParam<Malformed> {};

TEST_P(ScenarioRejects, WithOneLineNamingFileKeyAndValue) {
  const Malformed& m = GetParam();
  std::string text = kValid;
  const auto at = text.find(m.from);
  ASSERT_NE(at, std::string::npos) << m.from;
  text.replace(at, m.from.size(), m.to);
  const auto path = write_scenario(m.label + ".yaml", text);
  try {
    io::read_scenario(path);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(m.must_mention), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, ScenarioRejects,
    ::testing::Values(
        Malformed{"speed_set", "speed_set: 3", "speed_set: 16", "planner.speed_set = 16: must be in 0..15"},
        Malformed{"method", "method: classic", "method: fancy", "fancy"},
        Malformed{"nan", "resolution: 0.05", "resolution: .nan", "resolution"},
        Malformed{"negative_resolution", "resolution: 0.05", "resolution: -1", "resolution = -1"},
        Malformed{"text_number", "x: 18", "x: eighteen", "destination.x = \"eighteen\""},
        Malformed{"missing_start", "start: {x: 1, y: 5, theta: 0.1, yaw_rate: 0.02}", "", "start.x: missing"},
        Malformed{"typo", "goal_weight: 2", "goal_wieght: 2", "unknown key 'goal_wieght'"},
        Malformed{"side", "drivable: left", "drivable: up", "drivable = \"up\""},
        Malformed{"radius", "radius: 1", "radius: 0", "radius"},
        Malformed{
            "robot",
            "robot: {footprint: [[-0.3, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.3, 0.2]], track_width: 0.4}",
            "robot: wheelchair", "robot = \"wheelchair\""},
        Malformed{"clockwise", "[[-0.3, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.3, 0.2]]",
                  "[[-0.3, 0.2], [0.3, 0.2], [0.3, -0.2], [-0.3, -0.2]]", "convex"},
        Malformed{"alpha", "goal_weight: 2", "rotational_acceleration: 0", "rotational_acceleration = 0"},
        Malformed{"tolerance", "arrival_tolerance: 1.5", "arrival_tolerance: -2", "arrival_tolerance = -2"},
        Malformed{"source", "source: geometry", "source: magic", "source = \"magic\""},
        Malformed{"yaml_syntax", "name: tiny", "name: [tiny", "not valid YAML"},
        Malformed{"missing_map_file", "source: geometry, width: 20, height: 10, resolution: 0.05,",
                  "source: file, file: nowhere.yaml, width: 20,", "unknown key 'width'"}),
    [](const ::testing::TestParamInfo<Malformed>& info) { return info.param.label; });

TEST(Scenario, MissingFileIsOneClearLine) {
  try {
    io::read_scenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml: cannot read"), std::string::npos)
        << e.what();
  }
}

TEST(Scenario, MissingMapFileNamesIt) {
  const auto path = write_scenario("missing_map.yaml", R"(
map: {source: file, file: nowhere.yaml}
start: {x: 1, y: 1}
destination: {x: 2, y: 2}
)");
  const io::Scenario s = io::read_scenario(path);
  try {
    io::build_world(s);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tentacles
