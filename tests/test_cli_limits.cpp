// Every numeric option has a range, and the sizes that options imply are checked before any work: the issue's
// hangs, crashes and memory exhaustions end at once with one error line. Most cases run the tool's parsing
// in-process in check-only mode (no work, nothing written); the issue's own cases also run the real binary.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "run_command.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles {
namespace {

using test::count_lines;

const std::string kScenarios = TENTACLES_SOURCE_DIR "/scenarios/";
const std::string kOut = "/nonexistent-tentacles-dir/out";  // never written: check-only stops before

struct Checked {
  int exit_code;
  std::string out, err;
};

Checked check_only(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli::run_cli(args, out, err, cli::RunMode::check_only);
  return {code, out.str(), err.str()};
}

struct Refused {
  std::vector<std::string> args;
  std::string must_mention;
};

void PrintTo(const Refused& refused, std::ostream* os) {
  for (const auto& arg : refused.args) *os << arg << ' ';
}

class CliRefuses : public ::testing::TestWithParam<Refused> {};

TEST_P(CliRefuses, WithOneLineNamingTheOptionAndTheValue) {
  const auto r = check_only(GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().must_mention), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

// A command's arguments, then `extra`.
std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& extra) {
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}
std::vector<std::string> plan(const std::vector<std::string>& extra, const std::string& scenario = "fig6_2") {
  return with({"plan", "--scenario", kScenarios + scenario + ".yaml", "--out", kOut}, extra);
}
std::vector<std::string> simulate(const std::vector<std::string>& extra,
                                  const std::string& scenario = "fig6_2") {
  return with({"simulate", "--scenario", kScenarios + scenario + ".yaml", "--out", kOut}, extra);
}
std::vector<std::string> sweep(const std::vector<std::string>& extra) {
  return with({"sweep", "--out", kOut}, extra);
}
std::vector<std::string> safety(const std::vector<std::string>& extra) {
  return with({"safety", "--out", kOut}, extra);
}
std::vector<std::string> corridor(const std::vector<std::string>& extra) {
  return with({"corridor", "--scenario", kScenarios + "corridor.yaml", "--out", kOut}, extra);
}

INSTANTIATE_TEST_SUITE_P(
    Ranges, CliRefuses,
    ::testing::Values(
        // The issue's hangs, crash and memory exhaustions.
        Refused{{"pattern", "--yaw-rate", "1e4"}, "--yaw-rate = 1e4: must be in [-10, 10] rad/s"},
        Refused{{"pattern", "--spacing", "1e-6"}, "--spacing = 1e-6: must be in [0.0001, 100] m"},
        Refused{plan({"--spacing", "1e-7"}), "--spacing = 1e-7: must be in [0.0001, 100] m"},
        Refused{simulate({"--control-rate", "1e-9"}), "--control-rate = 1e-9: must be in [1, 1000] Hz"},
        Refused{sweep({"--control-rate", "1e-9"}), "--control-rate = 1e-9: must be in [1, 1000] Hz"},
        Refused{plan({"--control-rate", "1e-9"}), "--control-rate = 1e-9: must be in [1, 1000] Hz"},
        Refused{plan({"--control-rate", "1000.5"}), "--control-rate = 1000.5: must be in [1, 1000] Hz"},
        Refused{sweep({"--maps", "2147483647"}), "--maps = 2147483647: must be a whole number in 1..100000"},
        // Ranges of the tool's own options.
        Refused{{"pattern", "--yaw-rate", "-10.000001"}, "--yaw-rate = -10.000001"},
        Refused{{"pattern", "--spacing", "100.5"}, "--spacing = 100.5"},
        Refused{simulate({"--control-rate", "1000.5"}), "--control-rate = 1000.5: must be in [1, 1000] Hz"},
        Refused{simulate({"--control-rate", "0.999"}), "--control-rate = 0.999"},
        Refused{sweep({"--maps", "0"}), "--maps = 0"},
        Refused{sweep({"--maps", "100001"}), "--maps = 100001"},
        Refused{sweep({"--jobs", "-1"}), "--jobs = -1: must be a whole number in 0..64"},
        Refused{sweep({"--jobs", "65"}), "--jobs = 65"},
        Refused{sweep({"--resolution", "0.005"}), "--resolution = 0.005: must be in [0.01, 1] m/cell"},
        Refused{sweep({"--speed-sets", "0,4,0"}), "--speed-sets = 0,4,0: must name each set once"},
        Refused{sweep({"--speed-sets", "16"}), "--speed-sets: speed_set = 16: must be in 0..15"},
        Refused{safety({"--cases", "0"}), "--cases = 0: must be a whole number in 1..100000"},
        Refused{safety({"--cases", "100001"}), "--cases = 100001"},
        Refused{safety({"--cases", "4294967297"}), "--cases = 4294967297"},
        Refused{safety({"--jobs", "65"}), "--jobs = 65: must be a whole number in 0..64"},
        Refused{safety({"--seed", "-1"}), "--seed = -1"},
        Refused{safety({"--speed-sets", "1,16"}), "--speed-sets: speed_set = 16: must be in 0..15"},
        Refused{safety({"--speed-sets", "2,2"}), "--speed-sets = 2,2: must name each set once"},
        Refused{safety({"--methods", "modified,classic,modified"}),
                "--methods = modified,classic,modified: must name each method once"},
        Refused{safety({"--models", "realistic,realistic"}), "--models = realistic,realistic"},
        Refused{safety({"--robots", "point,point"}), "--robots = point,point: must name each robot once"},
        Refused{safety({"--models", "perfect"}), "--models: perfect not in {thesis,realistic}"},
        Refused{corridor({"--runs", "0"}), "--runs = 0: must be a whole number in 1..100"},
        Refused{corridor({"--runs", "101"}), "--runs = 101"},
        // Integers never wrap: not into a smaller int, not from a negative into an unsigned seed.
        Refused{{"pattern", "--speed-set", "4294967296"}, "--speed-set = 4294967296: must be a whole number"},
        Refused{{"pattern", "--previous", "4294967297"}, "--previous = 4294967297"},
        Refused{plan({"--max-iterations", "4294967297"}), "--max-iterations = 4294967297"},
        Refused{plan({"--max-iterations", "0"}), "--max-iterations = 0"},
        Refused{plan({"--seed", "-1"}), "--seed = -1: must be a whole number in 0..18446744073709551615"},
        Refused{plan({"--seed", "18446744073709551616"}), "--seed = 18446744073709551616"},
        Refused{simulate({"--noise-seed", "-3"}), "--noise-seed = -3"},
        Refused{{"demo", "--seed", "0x10"}, "--seed = 0x10"},
        Refused{corridor({"--seed", "18446744073709551614"}),
                "--seed = 18446744073709551614: must be <= 18446744073709551612 for 4 runs"},
        // Numbers are plain decimals, finite.
        Refused{{"pattern", "--zoom", "1e400"}, "--zoom = 1e400: must be a finite number"},
        Refused{{"pattern", "--zoom", "0.5x"}, "--zoom = 0.5x: must be a number"},
        Refused{{"pattern", "--zoom", "inf"}, "--zoom = inf: must be a finite number"},
        Refused{{"pattern", "--length-scale", "0x1p3"}, "--length-scale = 0x1p3: must be a number"},
        // A core parameter's range, reported with the option that set it.
        Refused{{"pattern", "--zoom", "0"}, "--zoom: zoom = 0: must be in [0.01, 1]"},
        Refused{{"pattern", "--rotational-acceleration", "-1"},
                "--rotational-acceleration: robot.rotational_acceleration = -1"},
        Refused{{"pattern", "--length-scale", "0"}, "--length-scale: length_scale = 0"},
        // The options are the library's field names; the old spellings (--motor-lag) still work.
        Refused{simulate({"--robot-model", "realistic", "--command-latency", "-1"}),
                "--command-latency: command_latency = -1"},
        Refused{corridor({"--motor-lag", "-0.5"}), "--motor-time-constant: motor_time_constant = -0.5"},
        Refused{corridor({"--wheel-speed-noise", "-2"}), "--wheel-speed-noise: wheel_speed_noise = -2"},
        // Sizes that options imply.
        Refused{{"pattern", "--spacing", "0.0004"},
                "--spacing = 0.0004: must be >= 0.000429 m for speed set 0"},
        Refused{{"pattern", "-k", "15", "--spacing", "0.001", "--format", "csv"},
                "--spacing = 0.001: must be >= 0.00111 m for speed set 15"},
        Refused{plan({"--spacing", "0.001"}), "--spacing = 0.001: must be >= 0.00701 m for this plan"},
        Refused{plan({"--max-iterations", "2000000"}), "max_iterations = 2000000"},
        Refused{simulate({"--control-rate", "1000"}), "--control-rate = 1000: too high for this plan"},
        Refused{sweep({"--speed-sets", "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15", "--maps", "40000"}),
                "--maps = 40000: must be <= 31250 with 16 speed sets"}),
    [](const ::testing::TestParamInfo<Refused>& info) { return "case" + std::to_string(info.index); });

TEST(CliLimits, TheEdgesOfEachRangeAreAccepted) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"pattern", "--yaw-rate", "10"},
           {"pattern", "--yaw-rate", "-10"},
           {"pattern", "--yaw-rate", "+2.5"},
           {"pattern", "--spacing", "100"},
           {"pattern", "--spacing", "0.0001", "--format",
            "png"},  // a picture draws a few hundred points a curve
           {"pattern", "--zoom", "1", "--previous", "80", "--speed-set", "15"},
           plan({"--spacing", "0.00701"}),
           plan({}),
           simulate({"--control-rate", "1"}),
           simulate({"--control-rate", "1000"}, "corridor"),
           sweep({"--maps", "100000", "--speed-sets", "0"}),
           sweep({"--maps", "31250", "--speed-sets", "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15", "--resolution",
                  "1"}),
           sweep({"--jobs", "64", "--resolution", "0.01", "--speed-sets", "0"}),
           sweep({"--jobs", "0", "--seed", "18446744073709551615"}),
           corridor({"--runs", "100", "--seed", "18446744073709551516"}),
           safety({"--cases", "100000", "--jobs", "64", "--seed", "18446744073709551615"}),
           // Set 15 (10 m/s) is beyond Norma's top speed: the point robot has none.
           safety({"--cases", "1", "--jobs", "0", "--speed-sets", "15,0", "--methods", "classic", "--models",
                   "thesis", "--robots", "point"}),
           {"demo", "--seed", "0", "--speed-sets", "15,0"}}) {
    const auto r = check_only(args);
    EXPECT_EQ(r.exit_code, 0) << args[0] << " " << args.back() << ": " << r.err;
  }
}

// The points of a pattern's output: one every `spacing` along each tentacle (ceil(l / s)) and its end, summed
// over the 81 tentacles, from the set's lengths (spec §3).
double pattern_points(int speed_set, double spacing) {
  const SpeedSet set(PatternParams{}, speed_set);
  double points = 0.0;
  for (int j = 0; j < set.tentacle_count(); ++j) points += std::ceil(set.length(j) / spacing - 1e-9) + 1.0;
  return points;
}

std::string fmt_double(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

TEST(CliLimits, APatternMayHoldFourMillionPointsAndNoMore) {
  for (int k : {0, 7, 15}) {
    // The smallest spacing (to 0.1 %) at which the pattern still fits, by bisection on the point count.
    double fits = 100.0, too_fine = 1e-4;
    while (fits / too_fine > 1.001) {
      const double middle = std::sqrt(fits * too_fine);
      (pattern_points(k, middle) <= 4e6 ? fits : too_fine) = middle;
    }
    const auto accepted = check_only({"pattern", "-k", std::to_string(k), "--spacing", fmt_double(fits)});
    EXPECT_EQ(accepted.exit_code, 0) << k << ": " << accepted.err;
    const auto refused = check_only({"pattern", "-k", std::to_string(k), "--spacing", fmt_double(too_fine)});
    EXPECT_EQ(refused.exit_code, 2) << k;
    EXPECT_NE(refused.err.find("one output holds at most 4000000"), std::string::npos) << refused.err;
  }
}

TEST(CliLimits, TheIssuesHangsAndCrashesEndAtOnceInTheRealTool) {
  const auto dir = test::fresh_directory("limits-real");
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"pattern", "--yaw-rate", "1e4"},
           {"pattern", "--spacing", "1e-6"},
           {"plan", "--scenario", kScenarios + "fig6_2.yaml", "--spacing", "1e-7", "--out", dir.string()},
           {"simulate", "--scenario", kScenarios + "fig6_2.yaml", "--control-rate", "1e-9", "--out",
            dir.string()},
           {"sweep", "--control-rate", "1e-9", "--out", dir.string()},
           {"sweep", "--maps", "2147483647", "--out", dir.string()}}) {
    const auto r = test::run_tentacles(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << args[0];
  }
  std::filesystem::remove_all(dir);
}

TEST(CliLimits, WholeNumbersAreDecimal) {
  // "010" is ten, not octal eight: CLI11 alone would read it with base 0.
  const auto r = test::run_tentacles({"pattern", "--speed-set", "010", "--spacing", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"speed_set\":10"), std::string::npos) << r.out.substr(0, 200);
}

}  // namespace
}  // namespace tentacles
