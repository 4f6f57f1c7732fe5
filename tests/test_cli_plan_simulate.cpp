// `plan` and `simulate` plan the same chain and say which quantisation they used; both refuse a start that
// the robot cannot stand on; --no-figures writes everything but the figures. Each test runs the real binary.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace tentacles {
namespace {

namespace fs = std::filesystem;
using test::read_json;
using test::run_tentacles;

const std::string kScenarios = TENTACLES_SOURCE_DIR "/scenarios/";

struct Outputs {
  test::CommandResult plan, simulate;
  nlohmann::json plan_json, run_json;
};

// Runs plan and simulate on one scenario with the same extra options, into dir/plan and dir/simulate.
Outputs plan_and_simulate(const std::string& scenario, const fs::path& dir,
                          const std::vector<std::string>& extra = {}) {
  Outputs o;
  std::vector<std::string> plan = {"plan",         "--scenario", scenario,
                                   "--no-figures", "--out",      (dir / "plan").string()};
  std::vector<std::string> simulate = {"simulate",     "--scenario", scenario,
                                       "--no-figures", "--out",      (dir / "simulate").string()};
  plan.insert(plan.end(), extra.begin(), extra.end());
  simulate.insert(simulate.end(), extra.begin(), extra.end());
  o.plan = run_tentacles(plan);
  o.simulate = run_tentacles(simulate);
  if (fs::exists(dir / "plan" / "plan.json")) o.plan_json = read_json(dir / "plan" / "plan.json");
  if (fs::exists(dir / "simulate" / "run.json")) o.run_json = read_json(dir / "simulate" / "run.json");
  return o;
}

// The chains of plan.json and run.json, segment by segment: the same tentacle, from the same state, for the
// same length at the same zoom.
void expect_same_chain(const nlohmann::json& plan, const nlohmann::json& run) {
  const auto& a = plan["segments"];
  const auto& b = run["plan"]["segments"];
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (const char* key : {"index", "start", "length", "tentacle_length", "zoom", "yaw_rate", "end"})
      EXPECT_EQ(a[i][key], b[i][key]) << "segment " << i << ", " << key;
  EXPECT_EQ(plan["status"], run["status"]);
  EXPECT_EQ(plan["length"], run["plan"]["length"]);
}

class PlanAndSimulate : public ::testing::TestWithParam<std::string> {};

TEST_P(PlanAndSimulate, PlanTheSameChainByDefaultAndSayWhich) {
  const auto dir = test::fresh_directory("agree-" + GetParam());
  const Outputs o = plan_and_simulate(kScenarios + GetParam() + ".yaml", dir);
  ASSERT_EQ(o.plan.exit_code, 0) << o.plan.err;
  ASSERT_TRUE(o.simulate.exit_code == 0 || o.simulate.exit_code == 6) << o.simulate.err;
  expect_same_chain(o.plan_json, o.run_json);

  // Both name the same quantisation: whole periods of 1/30 s, the default, in the JSON and the summary line.
  const nlohmann::json expected = {
      {"control_period", 1.0 / 30.0}, {"control_rate", 30.0}, {"source", "default"}};
  EXPECT_EQ(o.plan_json["quantisation"], expected);
  EXPECT_EQ(o.run_json["quantisation"], expected);
  EXPECT_EQ(o.run_json["control_rate"], 30.0);
  const std::string words = "tentacle lengths in whole control periods of 0.03333 s (30 Hz, the default)";
  EXPECT_NE(o.plan.err.find(words), std::string::npos) << o.plan.err;
  EXPECT_NE(o.simulate.err.find(words), std::string::npos) << o.simulate.err;

  // And the lengths are what they say: every segment but the last (cut where it enters the arrival circle) is
  // a whole number of periods at the set's speed.
  const double period_length = o.plan_json["speed"].get<double>() / 30.0;
  const auto& segments = o.plan_json["segments"];
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    const double periods = segments[i]["length"].get<double>() / period_length;
    EXPECT_NEAR(periods, std::round(periods), 1e-9) << "segment " << i;
    EXPECT_GE(std::round(periods), 1.0) << "segment " << i;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Shipped, PlanAndSimulate, ::testing::ValuesIn(test::kShippedScenarios));

TEST(PlanAndSimulateAgree, WithoutQuantisationWithAnotherRateAndWithTheScenariosPeriod) {
  const auto dir = test::fresh_directory("agree-options");
  const std::string scenario = kScenarios + "corridor.yaml";
  const Outputs quantised = plan_and_simulate(scenario, dir / "quantised");
  const Outputs raw = plan_and_simulate(scenario, dir / "raw", {"--no-quantize"});
  ASSERT_EQ(raw.plan.exit_code, 0) << raw.plan.err;
  expect_same_chain(raw.plan_json, raw.run_json);
  EXPECT_EQ(raw.plan_json["quantisation"]["source"], "--no-quantize");
  EXPECT_EQ(raw.plan_json["quantisation"]["control_period"], 0.0);
  EXPECT_NE(raw.plan.err.find("tentacle lengths as the pattern's, not rounded (--no-quantize)"),
            std::string::npos)
      << raw.plan.err;
  // The quantisation changes the chain (so the comparison above could fail): the first tentacle's length.
  EXPECT_NE(raw.plan_json["segments"][0]["tentacle_length"],
            quantised.plan_json["segments"][0]["tentacle_length"]);

  const Outputs rate = plan_and_simulate(scenario, dir / "rate", {"--control-rate", "10"});
  ASSERT_EQ(rate.plan.exit_code, 0) << rate.plan.err;
  expect_same_chain(rate.plan_json, rate.run_json);
  EXPECT_EQ(rate.plan_json["quantisation"]["source"], "--control-rate");
  EXPECT_EQ(rate.plan_json["quantisation"]["control_period"], 0.1);
  EXPECT_EQ(rate.run_json["control_rate"], 10.0);
  EXPECT_NE(rate.simulate.err.find("whole control periods of 0.1 s (--control-rate 10)"), std::string::npos)
      << rate.simulate.err;

  // A scenario's own control_period: both round to it, and simulate ticks at its rate.
  std::ifstream in(scenario);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("planner:");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + std::string("planner:").size(), "\n  control_period: 0.05");
  const fs::path own = dir / "own.yaml";
  std::ofstream(own) << text;
  const Outputs scenario_period = plan_and_simulate(own.string(), dir / "own");
  ASSERT_EQ(scenario_period.plan.exit_code, 0) << scenario_period.plan.err;
  expect_same_chain(scenario_period.plan_json, scenario_period.run_json);
  EXPECT_EQ(scenario_period.plan_json["quantisation"]["source"], "scenario");
  EXPECT_EQ(scenario_period.plan_json["quantisation"]["control_period"], 0.05);
  EXPECT_EQ(scenario_period.run_json["control_rate"], 20.0);
  // --control-rate outranks the scenario in both.
  const Outputs outranked = plan_and_simulate(own.string(), dir / "outranked", {"--control-rate", "10"});
  EXPECT_EQ(outranked.plan_json["quantisation"], rate.plan_json["quantisation"]);
  expect_same_chain(outranked.plan_json, rate.run_json);
  fs::remove_all(dir);
}

// A 40 x 40 m geometry map at 5 cm with a circle of radius 3 at (20, 20) and a boundary y = 2 (drive above
// it).
std::string start_scenario(const std::string& name, const std::string& start) {
  const auto path = fs::temp_directory_path() / ("tentacles-start-" + name + ".yaml");
  std::ofstream(path) << "map: {source: geometry, width: 40, height: 40, resolution: 0.05, shapes: "
                         "[{circle: {x: 20, y: 20, radius: 3}}]}\n"
                         "boundaries: [{points: [[0, 2], [40, 2]], drivable: left}]\n"
                         "start: "
                      << start << "\ndestination: {x: 30, y: 35}\nrobot: norma\n";
  return path.string();
}

TEST(PlanAndSimulateStart, ABadStartExitsWith3NamingItAndWhyAndWritesNothing) {
  struct Case {
    std::string name, start, words;
  };
  // Norma is 0.915 m long and 0.635 m wide about its axle.
  const std::vector<Case> cases = {
      {"off-map", "{x: 50, y: 5, theta: 0}", "start (50, 5) is off the map, which spans"},
      {"in-obstacle", "{x: 20, y: 20, theta: 1}",
       "start (20, 20) at heading 1 rad: the robot's footprint there "
       "overlaps an obstacle"},
      // The point is free; the nose, 0.4575 m ahead, is 0.0575 m inside the circle.
      {"nose-in-obstacle", "{x: 16.6, y: 20, theta: 0}", "overlaps an obstacle"},
      {"boundary", "{x: 5, y: 2.2, theta: 0}",
       "start (5, 2.2) at heading 0 rad: the robot's footprint there "
       "touches or crosses a boundary"},
      {"beyond-boundary", "{x: 5, y: 1, theta: 0}", "touches or crosses a boundary"},
      {"edge", "{x: 0.2, y: 20, theta: 0}",
       "start (0.2, 20) at heading 0 rad: the robot's footprint there "
       "reaches off the map"},
  };
  for (const std::string command : {"plan", "simulate"}) {
    for (const Case& c : cases) {
      const auto dir = fs::temp_directory_path() / ("tentacles-start-never-" + c.name);
      fs::remove_all(dir);
      const std::string scenario = start_scenario(c.name, c.start);
      const auto r = run_tentacles({command, "--scenario", scenario, "--out", dir.string()});
      EXPECT_EQ(r.exit_code, 3) << command << " " << c.name << ": " << r.err;
      EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
      EXPECT_EQ(r.err.rfind("tentacles: error: " + scenario + ": start (", 0), 0u) << r.err;
      EXPECT_NE(r.err.find(c.words), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(dir)) << command << " " << c.name;
    }
  }
  // A yaw rate outside the core's range is bad input, named with the file.
  const std::string spinning = start_scenario("spinning", "{x: 5, y: 5, theta: 0, yaw_rate: 50}");
  for (const std::string command : {"plan", "simulate"}) {
    const auto r = run_tentacles({command, "--scenario", spinning, "--out",
                                  (fs::temp_directory_path() / "tentacles-spinning-never").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err, "tentacles: error: " + spinning + ": start.yaw_rate = 50: must be in [-10, 10] rad/s\n");
  }
  // The footprint at the start's own heading: turned a quarter, the chair at (16.6, 20) stands 0.0825 m
  // clear, more than a cell's diagonal; at (0.6, 20) facing +x its back is 0.1425 m inside the map.
  for (const std::string start :
       {"{x: 16.6, y: 20, theta: 1.5707963267948966}", "{x: 0.6, y: 20, theta: 0}"}) {
    const auto dir = test::fresh_directory("start-clear");
    const auto r = run_tentacles(
        {"plan", "--scenario", start_scenario("clear", start), "--no-figures", "--out", dir.string()});
    EXPECT_NE(r.exit_code, 3) << start << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir / "plan.json")) << start;
    fs::remove_all(dir);
  }
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

TEST(NoFigures, PlanAndSimulateWriteTheSameJsonAndNoPicture) {
  const auto dir = test::fresh_directory("no-figures");
  const std::string scenario = kScenarios + "corridor.yaml";
  struct Command {
    std::string name, data;
    std::set<std::string> figures;
  };
  for (const auto& [command, data, figures] :
       std::vector<Command>{{"plan", "plan.json", {"plan.png", "plan.svg"}},
                            {"simulate", "run.json", {"simulation.png", "simulation.svg"}}}) {
    const auto with = dir / (command + "-with"), without = dir / (command + "-without");
    const auto drawn = run_tentacles({command, "--scenario", scenario, "--out", with.string()});
    ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
    const auto bare =
        run_tentacles({command, "--scenario", scenario, "--no-figures", "--out", without.string()});
    ASSERT_EQ(bare.exit_code, 0) << bare.err;
    std::set<std::string> all = figures;
    all.insert(data);
    EXPECT_EQ(listing(with), all);
    EXPECT_EQ(listing(without), std::set<std::string>{data});
    EXPECT_EQ(test::read_text(with / data), test::read_text(without / data)) << command;
    EXPECT_NE(bare.err.find("wrote " + without.string() + "/" + data + "\n"), std::string::npos) << bare.err;
    // Figures already there are left as they were, not replaced.
    std::ofstream(without / *figures.begin()) << "old";
    ASSERT_EQ(
        run_tentacles({command, "--scenario", scenario, "--no-figures", "--out", without.string()}).exit_code,
        0);
    EXPECT_EQ(test::read_text(without / *figures.begin()), "old");
  }
  fs::remove_all(dir);
}

TEST(NoFigures, SweepWritesTheSameTablesAndNoPicture) {
  const auto dir = test::fresh_directory("sweep-no-figures");
  const std::vector<std::string> sweep = {"sweep", "--maps", "2", "--seed",       "5",   "--speed-sets",
                                          "0",     "--jobs", "1", "--resolution", "0.25"};
  auto with_out = [&](const fs::path& out, bool no_figures) {
    std::vector<std::string> args = sweep;
    if (no_figures) args.push_back("--no-figures");
    args.insert(args.end(), {"--out", out.string()});
    return run_tentacles(args);
  };
  const auto drawn = with_out(dir / "with", false);
  ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
  const auto bare = with_out(dir / "without", true);
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  EXPECT_EQ(listing(dir / "with"),
            (std::set<std::string>{"sweep.csv", "summary.json", "summary.md", "sweep.png", "sweep.svg"}));
  EXPECT_EQ(listing(dir / "without"), (std::set<std::string>{"sweep.csv", "summary.json", "summary.md"}));
  EXPECT_EQ(test::read_text(dir / "with" / "sweep.csv"), test::read_text(dir / "without" / "sweep.csv"));
  auto summary = [](const fs::path& file) {
    nlohmann::json json = read_json(file);
    json.erase("seconds");  // the wall-clock time, the one thing that may differ
    return json;
  };
  EXPECT_EQ(summary(dir / "with" / "summary.json"), summary(dir / "without" / "summary.json"));
  EXPECT_NE(bare.out.find("wrote sweep.csv, summary.json and summary.md in"), std::string::npos) << bare.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tentacles
