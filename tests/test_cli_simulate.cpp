#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace tentacles {
namespace {

using test::read_json;
using test::run_tentacles;

const std::string kScenarios = TENTACLES_SOURCE_DIR "/scenarios/";

TEST(CliSimulate, ModifiedIsDrivenExactlyAndClassicIsNot) {
  const auto dir = test::fresh_directory("simulate");
  double deviation[2];
  for (int i = 0; i < 2; ++i) {
    const auto out = dir / (i == 0 ? "modified" : "classic");
    const auto r =
        run_tentacles({"simulate", "--scenario", kScenarios + "fig5_5_final_selection.yaml", "--method",
                       i == 0 ? "modified" : "classic", "--speed-set", "4", "--out", out.string()});
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 6) << r.err;
    const auto json = read_json(out / "run.json");
    EXPECT_EQ(json["status"], "arrived");
    for (const char* key :
         {"max_deviation", "rms_deviation", "max_cross_track", "rms_cross_track", "collided"})
      EXPECT_TRUE(json["metrics"].contains(key)) << key;
    ASSERT_FALSE(json["true_path"].empty());
    EXPECT_EQ(json["true_path"][0].size(), 6u);
    EXPECT_EQ(json["planned_path"][0].size(), 4u);
    EXPECT_TRUE(json["plan"]["segments"].is_array());
    EXPECT_GT(std::filesystem::file_size(out / "simulation.png"), 10000u);
    EXPECT_TRUE(std::filesystem::exists(out / "simulation.svg"));
    deviation[i] = json["metrics"]["max_deviation"];
  }
  EXPECT_LT(deviation[0], 1e-6);
  EXPECT_GT(deviation[1], 0.05);
  std::filesystem::remove_all(dir);
}

TEST(CliSimulate, RealisticNoiseIsSeeded) {
  const auto dir = test::fresh_directory("simulate-noise");
  auto run = [&](const std::string& seed, const std::string& name) {
    const auto out = dir / name;
    const auto r = run_tentacles({"simulate", "--scenario", kScenarios + "corridor.yaml", "--robot-model",
                                  "realistic", "--wheel-speed-noise", "0.01", "--motor-time-constant", "0.1",
                                  "--noise-seed", seed, "--out", out.string()});
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 6) << r.err;
    return read_json(out / "run.json")["true_path"].back();
  };
  const auto a = run("3", "a"), b = run("3", "b"), c = run("4", "c");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::filesystem::remove_all(dir);
}

TEST(CliSimulate, RejectsRealisticOptionsWithoutTheRealisticModel) {
  const auto dir = std::filesystem::temp_directory_path() / "tentacles-simulate-never";
  std::filesystem::remove_all(dir);
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--latency", "0.1"}, std::vector<std::string>{"--max-deceleration", "1"},
        std::vector<std::string>{"--control-rate", "0"},
        std::vector<std::string>{"--robot-model", "fancy"}}) {
    std::vector<std::string> args = {"simulate", "--scenario", kScenarios + "corridor.yaml", "--out",
                                     dir.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_tentacles(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir));
  }
}

TEST(CliDemo, ReproducesTheChapterSixComparison) {
  const auto dir = test::fresh_directory("demo");
  const auto r = run_tentacles({"demo", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| set | method |"), std::string::npos) << "prints its table";
  EXPECT_NE(r.out.find(dir.string()), std::string::npos) << "says where its files are";
  const auto summary = read_json(dir / "summary.json");
  ASSERT_EQ(summary["rows"].size(), 6u);
  for (int i = 0; i < 6; i += 2) {
    const auto& modified = summary["rows"][i];
    const auto& classic = summary["rows"][i + 1];
    EXPECT_EQ(modified["method"], "modified");
    EXPECT_EQ(classic["method"], "classic");
    EXPECT_EQ(modified["speed_set"], classic["speed_set"]);
    for (const char* key :
         {"speed_set", "method", "status", "max_deviation", "rms_deviation", "max_cross_track", "collided"})
      EXPECT_TRUE(modified.contains(key)) << key;
    EXPECT_LT(modified["max_deviation"].get<double>(), 1e-6);
    EXPECT_GT(classic["max_deviation"].get<double>(), modified["max_deviation"].get<double>());
    EXPECT_FALSE(modified["collided"].get<bool>());
  }
  for (const char* file : {"summary.md", "set0-modified.png", "set4-classic.svg", "set8-modified.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  std::filesystem::remove_all(dir);
}

TEST(CliSweep, WritesCsvJsonAndPlot) {
  const auto dir = test::fresh_directory("sweep");
  const auto r = run_tentacles({"sweep", "--maps", "4", "--seed", "5", "--speed-sets", "0,8", "--jobs", "2",
                                "--resolution", "0.25", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("4/4 maps"), std::string::npos) << "shows progress: " << r.err;
  std::ifstream csv(dir / "sweep.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 4 * 2 * 2);
  const auto summary = read_json(dir / "summary.json");
  ASSERT_EQ(summary["summary"].size(), 4u);
  for (const auto& row : summary["summary"]) {
    EXPECT_EQ(row["runs"], 4);
    for (const char* key :
         {"arrived", "blocked", "collided", "deviation_median", "deviation_p95", "deviation_max"})
      EXPECT_TRUE(row.contains(key)) << key;
  }
  EXPECT_GT(std::filesystem::file_size(dir / "sweep.png"), 5000u);
  // The same seed gives the same sweep, whatever the thread count.
  const auto again = dir / "again";
  ASSERT_EQ(run_tentacles({"sweep", "--maps", "4", "--seed", "5", "--speed-sets", "0,8", "--jobs", "1",
                           "--resolution", "0.25", "--out", again.string()})
                .exit_code,
            0);
  std::ifstream a(dir / "sweep.csv"), b(again / "sweep.csv");
  std::stringstream ta, tb;
  ta << a.rdbuf();
  tb << b.rdbuf();
  EXPECT_EQ(ta.str(), tb.str());
  EXPECT_EQ(run_tentacles({"sweep", "--maps", "0", "--out", (dir / "x").string()}).exit_code, 2);
  EXPECT_EQ(run_tentacles({"sweep", "--speed-sets", "0,99", "--out", (dir / "x").string()}).exit_code, 2);
  std::filesystem::remove_all(dir);
}

// Norma is the C300: a set beyond its 1.944 m/s top speed is refused with one line and nothing written; the
// thesis's faster sets are the simulated chair's.
TEST(CliSweep, NormaRefusesASetAboveItsTopSpeed) {
  const auto dir = test::fresh_directory("top-speed");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"sweep", "--robot", "norma", "--speed-sets", "0,4", "--maps", "1", "--out",
                                 (dir / "sweep").string()},
        std::vector<std::string>{"simulate", "--scenario", kScenarios + "corridor.yaml", "--speed-set", "5",
                                 "--out", (dir / "simulate").string()}}) {
    const auto r = run_tentacles(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("is above norma's top speed of 1.944 m/s"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "sweep"));
    EXPECT_FALSE(std::filesystem::exists(dir / "simulate"));
  }
  EXPECT_NE(run_tentacles({"sweep", "--robot", "norma", "--speed-sets", "0,4", "--maps", "1", "--out",
                           (dir / "sweep").string()})
                .err.find("speed_set = 4: v_k = 2.246 m/s"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tentacles
