#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace tentacles {
namespace {

using test::read_json;
using test::run_tentacles;

const std::string kScenarios = TENTACLES_SOURCE_DIR "/scenarios/";

class CliPlanScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(CliPlanScenario, ArrivesAndWritesJsonAndPictures) {
  const auto dir = test::fresh_directory("plan-" + GetParam());
  const auto r =
      run_tentacles({"plan", "--scenario", kScenarios + GetParam() + ".yaml", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = read_json(dir / "plan.json");
  EXPECT_EQ(json["status"], "arrived");
  EXPECT_FALSE(json["message"].get<std::string>().empty());
  for (const char* key :
       {"method", "speed_set", "speed", "destination", "arrival_tolerance", "segments", "path"})
    EXPECT_TRUE(json.contains(key)) << key;
  const double tolerance = json["arrival_tolerance"];
  const double dx = json["destination"]["x"], dy = json["destination"]["y"];
  ASSERT_FALSE(json["segments"].empty());
  double previous_t = -1.0;
  for (const auto& row : json["path"]) {
    ASSERT_EQ(row.size(), 4u);
    EXPECT_GE(row[3].get<double>(), previous_t);
    previous_t = row[3];
  }
  const auto& last = json["path"].back();
  EXPECT_LE(std::hypot(last[0].get<double>() - dx, last[1].get<double>() - dy), tolerance + 1e-6);
  for (const auto& segment : json["segments"]) {
    for (const char* key :
         {"index", "start", "length", "zoom", "points", "feasible", "eliminated", "unchecked"})
      EXPECT_TRUE(segment.contains(key)) << key;
    for (const char* key : {"x", "y", "theta", "yaw_rate"})
      EXPECT_TRUE(segment["start"].contains(key)) << key;
    const auto& e = segment["eliminated"];
    EXPECT_EQ(segment["feasible"].get<int>() + e["obstacle"].get<int>() + e["boundary"].get<int>() +
                  e["off_map"].get<int>(),
              81);
    EXPECT_GE(segment["feasible"].get<int>(), 1);
    EXPECT_EQ(segment["unchecked"].get<int>(), 0) << "the plan command checks every candidate";
  }
  EXPECT_GT(std::filesystem::file_size(dir / "plan.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir / "plan.svg"), 1000u);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Shipped, CliPlanScenario, ::testing::ValuesIn(test::kShippedScenarios));

TEST(CliPlan, OverridesMethodSpeedSetAndSeed) {
  const auto dir = test::fresh_directory("plan-overrides");
  const auto r = run_tentacles({"plan", "--scenario", kScenarios + "fig6_2.yaml", "--method", "classic",
                                "--speed-set", "4", "--seed", "9", "--out", dir.string()});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 4 || r.exit_code == 5) << r.err;
  const auto json = read_json(dir / "plan.json");
  EXPECT_EQ(json["method"], "classic");
  EXPECT_EQ(json["speed_set"], 4);
  EXPECT_NEAR(json["speed"].get<double>(), 2.246, 5e-4);
  std::filesystem::remove_all(dir);
}

std::string scenario_with(const std::string& name, const std::string& start, const std::string& destination,
                          const std::string& shapes = "[]") {
  const auto path = std::filesystem::temp_directory_path() / ("tentacles-cli-" + name + ".yaml");
  std::ofstream(path) << "map: {source: geometry, width: 40, height: 40, resolution: 0.05, shapes: " << shapes
                      << "}\nstart: " << start << "\ndestination: " << destination << "\nrobot: norma\n";
  return path.string();
}

TEST(CliPlan, InvalidDestinationExitsWith3AndSaysWhy) {
  const auto dir = test::fresh_directory("plan-bad-destination");
  const auto r =
      run_tentacles({"plan", "--scenario", scenario_with("offmap", "{x: 5, y: 5, theta: 0}", "{x: 50, y: 5}"),
                     "--out", dir.string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("off the map"), std::string::npos) << r.err;
  EXPECT_EQ(read_json(dir / "plan.json")["status"], "destination_invalid");
  const auto inside = run_tentacles({"plan", "--scenario",
                                     scenario_with("inside", "{x: 5, y: 5, theta: 0}", "{x: 30, y: 30}",
                                                   "[{circle: {x: 30, y: 30, radius: 3}}]"),
                                     "--out", dir.string()});
  EXPECT_EQ(inside.exit_code, 3) << inside.err;
  EXPECT_NE(inside.err.find("inside an obstacle"), std::string::npos) << inside.err;
  std::filesystem::remove_all(dir);
}

TEST(CliPlan, AllBlockedExitsWith4AndCountsReasons) {
  const auto dir = test::fresh_directory("plan-blocked");
  const auto r = run_tentacles({"plan", "--scenario",
                                scenario_with("blocked", "{x: 20, y: 20, theta: 0}", "{x: 5, y: 35}",
                                              "[{rectangle: {x: 23, y: 20, length: 1, width: 30}}]"),
                                "--out", dir.string()});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("81 by obstacles"), std::string::npos) << r.err;
  const auto json = read_json(dir / "plan.json");
  EXPECT_EQ(json["status"], "all_blocked");
  EXPECT_EQ(json["blocked"]["eliminated"]["obstacle"], 81);
  std::filesystem::remove_all(dir);
}

TEST(CliPlan, BadInputExitsWith2AndWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "tentacles-plan-never-created";
  std::filesystem::remove_all(dir);
  // A scenario whose map_server picture is cut short.
  const auto tmp = std::filesystem::temp_directory_path();
  std::ofstream(tmp / "tentacles-truncated.pgm") << "P5\n4 4\n255\nab";
  std::ofstream(tmp / "tentacles-truncated.yaml") << "image: tentacles-truncated.pgm\nresolution: 0.05\n"
                                                     "origin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                                                     "free_thresh: 0.196\n";
  std::ofstream(tmp / "tentacles-truncated-scenario.yaml")
      << "map: {source: file, file: tentacles-truncated.yaml}\nstart: {x: 0.1, y: 0.1, theta: 0}\n"
         "destination: {x: 0.15, y: 0.15}\n";
  const auto truncated = run_tentacles(
      {"plan", "--scenario", (tmp / "tentacles-truncated-scenario.yaml").string(), "--out", dir.string()});
  EXPECT_EQ(truncated.exit_code, 2) << truncated.err;
  EXPECT_NE(truncated.err.find("truncated"), std::string::npos) << truncated.err;
  EXPECT_FALSE(std::filesystem::exists(dir));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"plan", "--scenario", "/nonexistent.yaml", "--out", dir.string()},
        std::vector<std::string>{"plan", "--scenario", kScenarios + "fig6_2.yaml"},
        std::vector<std::string>{"plan", "--scenario", kScenarios + "fig6_2.yaml", "--speed-set", "99",
                                 "--out", dir.string()},
        std::vector<std::string>{"plan", "--scenario", kScenarios + "corridor.yaml", "--seed", "3", "--out",
                                 dir.string()},
        std::vector<std::string>{"plan", "--scenario", kScenarios + "fig6_2.yaml", "--method", "x", "--out",
                                 dir.string()},
        std::vector<std::string>{"plan", "--scenario", kScenarios + "fig6_2.yaml", "--wat", "--out",
                                 dir.string()}}) {
    const auto r = run_tentacles(args);
    EXPECT_EQ(r.exit_code, 2) << args[2] << ": " << r.err;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << args[2];
  }
}

}  // namespace
}  // namespace tentacles
