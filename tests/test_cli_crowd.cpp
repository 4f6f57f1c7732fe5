// Issue 14 point 2: --people, --unmapped and --seed in the closed-loop runs (simulate --loop receding) and
// bench-nav: bad values refused in one line naming the option, the same seed giving the same crowd, and the
// reports saying how collisions are counted among people.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "run_command.hpp"

namespace tentacles {
namespace {

using test::read_json;
using test::read_text;
using test::run_tentacles;

const std::string kCorridor = TENTACLES_SOURCE_DIR "/scenarios/corridor.yaml";
const std::filesystem::path kSuite = std::filesystem::path(TENTACLES_SOURCE_DIR) / "tests/data/nav_suite";
const std::string kOut = "/nonexistent-tentacles-dir/out";  // never written: check-only stops before

TEST(CliCrowd, RefusesBadCrowdOptionsWithOneLineNamingTheValue) {
  const std::vector<std::string> simulate = {"simulate",  "--scenario", kCorridor, "--robot-model",
                                             "realistic", "--out",      kOut};
  const std::vector<std::string> bench = {"bench-nav", "--suite", kSuite.string(), "--out", kOut};
  const std::vector<std::pair<std::vector<std::string>, std::string>> refusals = {
      {{"--loop", "receding", "--people", "-1"}, "--people = -1: must be a whole number in 0..1000"},
      {{"--loop", "receding", "--people", "1001"}, "--people = 1001: must be a whole number in 0..1000"},
      {{"--loop", "receding", "--unmapped", "two"}, "--unmapped = two: must be a whole number in 0..1000"},
      {{"--loop", "receding", "--people", "1", "--slow-distance", "-1"}, "--slow-distance = -1"},
      {{"--loop", "receding", "--slow-distance", "1"}, "--slow-distance needs --people or --unmapped"},
      {{"--people", "2"}, "--people needs --loop receding"},
      {{"--loop", "replan-on-deviation", "--unmapped", "2"}, "--unmapped needs --loop receding"},
      {{"--loop", "receding", "--people", "2", "--seed", "-3"}, "--seed = -3"}};
  for (const auto& [args, message] : refusals) {
    std::vector<std::string> command = simulate;
    command.insert(command.end(), args.begin(), args.end());
    std::ostringstream out, err;
    EXPECT_EQ(cli::run_cli(command, out, err, cli::RunMode::check_only), 2) << message << ": " << err.str();
    EXPECT_NE(err.str().find(message), std::string::npos) << message << ": " << err.str();
    const std::string text = err.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  }
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--people", "1001"}, "--people = 1001: must be a whole number in 0..1000"},
           {{"--unmapped", "1.5"}, "--unmapped = 1.5: must be a whole number in 0..1000"},
           {{"--slow-distance", "0.5"}, "--slow-distance needs --people or --unmapped"},
           {{"--people-react"}, "--people-react needs --people or --unmapped"},
           {{"--turn-seen-within", "2"}, "--turn-seen-within needs --people or --unmapped"},
           {{"--people", "1", "--turn-seen-within", "0"}, "--turn-seen-within = 0"}}) {
    std::vector<std::string> command = bench;
    command.insert(command.end(), args.begin(), args.end());
    std::ostringstream out, err;
    EXPECT_EQ(cli::run_cli(command, out, err, cli::RunMode::check_only), 2) << message << ": " << err.str();
    EXPECT_NE(err.str().find(message), std::string::npos) << err.str();
  }
}

// The crowd section of run.json, and the counts, for one seed.
nlohmann::json crowd_run(const std::filesystem::path& dir, const std::string& seed) {
  const auto r = run_tentacles({"simulate", "--scenario", kCorridor, "--robot-model", "realistic", "--loop",
                                "receding", "--people", "2", "--unmapped", "1", "--seed", seed,
                                "--no-figures", "--out", dir.string()});
  EXPECT_NE(r.err.find("2 people, 1 unmapped obstacles"), std::string::npos) << r.err;
  const nlohmann::json run = read_json(dir / "run.json");
  EXPECT_EQ(run["metrics"]["collisions_counted"], "while moving");
  EXPECT_TRUE(run["metrics"].contains("rest_contacts"));
  EXPECT_GT(run["metrics"]["scans"].get<int>(), 0);
  return {{"crowd", run["loop"]["crowd"]}, {"metrics", run["metrics"]}, {"true_path", run["true_path"]}};
}

TEST(CliCrowd, TheSameSeedGivesTheSameCrowdAndTheSameRun) {
  const auto dir = test::fresh_directory("cli-crowd");
  // Two runs (a third seed's differing crowd is make_crowd's test, tests/test_crowd.cpp).
  const nlohmann::json a = crowd_run(dir / "a", "5"), b = crowd_run(dir / "b", "5");
  ASSERT_EQ(a["crowd"]["people"].size(), 2u);
  ASSERT_EQ(a["crowd"]["unmapped"].size(), 1u);
  EXPECT_EQ(a, b);
}

TEST(CliCrowd, BenchNavCountsContactsAtRestApart) {
  const auto dir = test::fresh_directory("cli-crowd-bench");
  const auto r = run_tentacles({"bench-nav", "--suite", kSuite.string(), "--people", "1", "--unmapped", "1",
                                "--tasks", "0", "--out", dir.string()});
  EXPECT_NE((r.out + r.err).find("(while moving; contact at rest"), std::string::npos) << r.out << r.err;
  const nlohmann::json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["people"], 1);
  EXPECT_EQ(summary["unmapped"], 1);
  EXPECT_NE(summary["collisions_counted"].get<std::string>().find("while the chair moves"),
            std::string::npos);
  EXPECT_TRUE(summary.contains("rest_contact_rate"));
  EXPECT_TRUE(summary["runs"][0].contains("rest_contact"));
  const std::string csv = read_text(dir / "runs.csv");
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",reason,rest_contact"), std::string::npos);
}

// Issue 14: the reacting pedestrians and the rear-aware turn are opt-in, and the summary says when they were
// on: the same run without them has neither key.
TEST(CliCrowd, BenchNavSaysWhenThePeopleReactAndTurnsAreRearAware) {
  const auto dir = test::fresh_directory("cli-crowd-react");
  const auto r = run_tentacles({"bench-nav", "--suite", kSuite.string(), "--people", "2", "--tasks", "0",
                                "--people-react", "--turn-seen-within", "2", "--out", (dir / "on").string()});
  const nlohmann::json on = read_json(dir / "on" / "summary.json");
  EXPECT_EQ(on["people_react"], "social_force");
  EXPECT_EQ(on["turn_seen_within"], 2.0);
  run_tentacles({"bench-nav", "--suite", kSuite.string(), "--people", "2", "--tasks", "0", "--out",
                 (dir / "off").string()});
  const nlohmann::json off = read_json(dir / "off" / "summary.json");
  EXPECT_FALSE(off.contains("people_react"));
  EXPECT_FALSE(off.contains("turn_seen_within"));
}

}  // namespace
}  // namespace tentacles
