// The loop options of simulate, demo, sweep and corridor (--loop, --replan-rate, --replan-deviation): their
// ranges, and what run.json and the sweep's files record of each re-plan.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "run_command.hpp"

namespace tentacles {
namespace {

using test::count_lines;
using test::read_json;
using test::run_tentacles;

const std::string kScenarios = TENTACLES_SOURCE_DIR "/scenarios/";
const std::string kOut = "/nonexistent-tentacles-dir/out";  // never written: check-only stops before
const std::vector<std::string> kRealistic = {
    "--robot-model",         "realistic", "--command-latency",   "0.05",
    "--motor-time-constant", "0.1",       "--wheel-speed-noise", "0.005"};

struct Refusal {
  std::vector<std::string> args;
  std::string message;
};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& extra) {
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(CliLoop, RefusesBadLoopOptionsWithOneLineNamingTheValue) {
  const std::vector<std::vector<std::string>> commands = {
      {"simulate", "--scenario", kScenarios + "corridor.yaml", "--out", kOut},
      {"demo", "--out", kOut},
      {"sweep", "--out", kOut},
      {"corridor", "--scenario", kScenarios + "corridor.yaml", "--out", kOut}};
  const std::vector<Refusal> refusals = {
      {{"--loop", "closed"}, "--loop: closed not in {open,receding,replan-on-deviation}"},
      {{"--loop", "receding", "--replan-rate", "0"}, "--replan-rate = 0: must be in (0, 1000] Hz"},
      {{"--loop", "receding", "--replan-rate", "1e9"}, "--replan-rate = 1e9: must be in (0, 1000] Hz"},
      {{"--loop", "receding", "--replan-rate", "7"},
       "--replan-rate = 7: must be the control rate (30 Hz) divided by a whole number of ticks in 1..1000"},
      {{"--loop", "receding", "--replan-rate", "40"}, "--replan-rate = 40: must be the control rate (30 Hz)"},
      {{"--loop", "replan-on-deviation", "--replan-deviation", "0"},
       "--replan-deviation = 0: must be in (0, 10] m"},
      {{"--loop", "replan-on-deviation", "--replan-deviation", "10.5"}, "--replan-deviation = 10.5"},
      {{"--loop", "replan-on-deviation", "--replan-deviation", "nan"}, "--replan-deviation = nan"},
      {{"--replan-rate", "10"}, "--replan-rate needs --loop receding"},
      {{"--loop", "receding", "--replan-deviation", "0.1"},
       "--replan-deviation needs --loop replan-on-deviation"}};
  for (const auto& command : commands)
    for (const Refusal& refusal : refusals) {
      std::ostringstream out, err;
      const int code = cli::run_cli(with(command, refusal.args), out, err, cli::RunMode::check_only);
      EXPECT_EQ(code, 2) << command[0] << " " << refusal.message << ": " << err.str();
      EXPECT_EQ(count_lines(err.str()), 1) << err.str();
      EXPECT_NE(err.str().find(refusal.message), std::string::npos) << command[0] << ": " << err.str();
    }
  // The defaults, and a whole divisor of the control rate, pass.
  for (const auto& command : commands)
    for (const std::vector<std::string>& good :
         {std::vector<std::string>{},
          {"--loop", "receding", "--replan-rate", "15"},
          {"--loop", "replan-on-deviation", "--replan-deviation", "0.1"}}) {
      std::ostringstream out, err;
      EXPECT_EQ(cli::run_cli(with(command, good), out, err, cli::RunMode::check_only), 0)
          << command[0] << ": " << err.str();
    }
}

// run.json records each re-plan: its time, its reason, the deviation that triggered it (beyond D) and the
// measured state it planned from, which lies on the true path at that time.
TEST(CliLoop, RunJsonRecordsEachReplan) {
  const auto dir = test::fresh_directory("simulate-loop");
  const auto r = run_tentacles(
      with({"simulate", "--scenario", kScenarios + "corridor.yaml", "--method", "classic", "--loop",
            "replan-on-deviation", "--replan-deviation", "0.05", "--out", dir.string()},
           kRealistic));
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 4 || r.exit_code == 5 || r.exit_code == 6) << r.err;
  const auto json = read_json(dir / "run.json");
  EXPECT_EQ(json["loop"]["mode"], "replan_on_deviation");
  EXPECT_EQ(json["loop"]["replan_deviation"], 0.05);
  const auto& replans = json["replans"];
  ASSERT_GE(replans.size(), 1u);
  EXPECT_EQ(json["metrics"]["replans"], replans.size());
  EXPECT_EQ(json["plans"].size(), replans.size() + 1);
  const auto& path = json["true_path"];
  for (const auto& replan : replans) {
    if (replan["reason"] == "deviation") EXPECT_GT(replan["deviation"].get<double>(), 0.05);
    bool on_path = false;
    for (const auto& row : path)
      on_path = on_path || (row[0] == replan["time"] && row[1] == replan["state"]["x"] &&
                            row[2] == replan["state"]["y"]);
    EXPECT_TRUE(on_path) << replan.dump();
  }
  EXPECT_GT(std::filesystem::file_size(dir / "simulation.png"), 10000u);
  EXPECT_TRUE(std::filesystem::exists(dir / "simulation.svg"));
  std::filesystem::remove_all(dir);
}

TEST(CliLoop, SweepReportsReplansPer100mArrivalAndCollisions) {
  const auto dir = test::fresh_directory("sweep-loop");
  const auto r = run_tentacles(
      with({"sweep", "--maps", "2", "--seed", "3", "--speed-sets", "8", "--resolution", "0.1", "--loop",
            "replan-on-deviation", "--replan-deviation", "0.1", "--out", dir.string()},
           kRealistic));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(dir / "sweep.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "map,map_seed,speed_set,method,loop,outcome,replans,deviation_replans,driven_length,"
            "replans_per_100m,deviation_replans_per_100m,time,max_path_error,collided");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2 * 2);
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["loop"]["mode"], "replan_on_deviation");
  ASSERT_EQ(summary["summary"].size(), 2u);
  for (const auto& row : summary["summary"])
    for (const char* key : {"arrived", "collided", "replans_per_100m", "deviation_replans_per_100m",
                            "path_error_max", "blocked", "no_progress", "time_limit"})
      EXPECT_TRUE(row.contains(key)) << key;
  EXPECT_GT(std::filesystem::file_size(dir / "sweep.png"), 5000u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tentacles
