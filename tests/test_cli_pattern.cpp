#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles {
namespace {

using test::count_lines;
using test::run_tentacles;

TEST(CliPattern, JsonHasTheDocumentedShape) {
  const auto r = run_tentacles({"pattern", "--speed-set", "5", "--previous", "0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["speed_set"], 5);
  EXPECT_NEAR(json["speed"].get<double>(), 2.859, 5e-4);
  EXPECT_EQ(json["method"], "modified");
  const SpeedSet set(PatternParams{}, 5);
  EXPECT_NEAR(json["initial_yaw_rate"].get<double>(), set.yaw_rate(0), 1e-12);
  EXPECT_EQ(json["rotational_acceleration"], 0.2);
  EXPECT_EQ(json["zoom"], 1.0);
  ASSERT_EQ(json["tentacles"].size(), 81u);
  for (int j = 0; j <= 80; ++j) {
    const auto& t = json["tentacles"][j];
    EXPECT_EQ(t["index"], j);
    for (const char* key : {"curvature", "length", "yaw_rate", "transient_time", "transient_length"})
      EXPECT_TRUE(t[key].is_number()) << key;
    EXPECT_EQ(t["radius"].is_null(), j == 40);
    EXPECT_TRUE(t["end"]["x"].is_number() && t["end"]["y"].is_number() && t["end"]["theta"].is_number());
    // Points every 0.02 m: ceil(L / 0.02) + 1 of them, starting at the origin.
    const double length = t["length"];
    EXPECT_EQ(t["points"].size(), static_cast<std::size_t>(std::ceil(length / 0.02 - 1e-9)) + 1);
    EXPECT_EQ(t["points"][0][0], 0.0);
    EXPECT_EQ(t["points"][0][1], 0.0);
  }
  // Tentacle 0 is where the robot already turns: no transient.
  EXPECT_EQ(json["tentacles"][0]["transient_length"], 0.0);
  EXPECT_GT(json["tentacles"][80]["transient_length"].get<double>(), 0.0);
}

TEST(CliPattern, TopSetHasNoNaNOrInfinity) {
  const auto r = run_tentacles({"pattern", "--speed-set", "15", "--spacing", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
  EXPECT_EQ(r.out.find("inf"), std::string::npos);
  const auto json = nlohmann::json::parse(r.out);
  for (const auto& t : json["tentacles"]) {
    EXPECT_TRUE(t["radius"].is_null());
    EXPECT_EQ(t["curvature"], 0.0);
    EXPECT_EQ(t["end"]["y"], 0.0);
  }
}

TEST(CliPattern, CsvHasOneRowPerSample) {
  const auto r = run_tentacles({"pattern", "--format", "csv", "--spacing", "1", "--method", "classic"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("index,arc_length,time,x,y,theta,yaw_rate\n", 0), 0u);
  const SpeedSet set(PatternParams{}, 0);
  int expected = 1;
  for (int j = 0; j <= 80; ++j) expected += static_cast<int>(std::ceil(set.length(j) / 1.0 - 1e-9)) + 1;
  EXPECT_EQ(count_lines(r.out), expected);
}

TEST(CliPattern, WritesPngAndSvgPictures) {
  const auto dir = test::fresh_directory("pattern-pictures");
  const auto png = dir / "p.png", svg = dir / "p.svg";
  auto r = run_tentacles({"pattern", "--speed-set", "4", "--previous", "0", "--compare", "-o", png.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(png, std::ios::binary);
  char signature[8] = {};
  in.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  r = run_tentacles({"pattern", "--format", "svg", "--output", svg.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream svg_in(svg);
  std::string head(200, '\0');
  svg_in.read(head.data(), 200);
  EXPECT_NE(head.find("<svg"), std::string::npos);
  std::filesystem::remove_all(dir);
}

struct BadInvocation {
  std::vector<std::string> args;
  std::string must_mention;
};

class CliPatternRejects : public ::testing::TestWithParam<BadInvocation> {};

TEST_P(CliPatternRejects, WithOneErrorLineAndExitCode2) {
  const auto& bad = GetParam();
  std::vector<std::string> args = {"pattern"};
  args.insert(args.end(), bad.args.begin(), bad.args.end());
  const auto r = run_tentacles(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(bad.must_mention), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    BadOptions, CliPatternRejects,
    ::testing::Values(BadInvocation{{"--speed-set", "16"}, "speed_set = 16"},
                      BadInvocation{{"--speed-set", "-1"}, "speed_set = -1"},
                      BadInvocation{{"--previous", "81"}, "tentacle index = 81"},
                      BadInvocation{{"--zoom", "0"}, "zoom = 0"},
                      BadInvocation{{"--zoom", "1.5"}, "zoom = 1.5"},
                      BadInvocation{{"--rotational-acceleration", "0"}, "rotational_acceleration = 0"},
                      BadInvocation{{"--rotational-acceleration", "-0.2"}, "rotational_acceleration = -0.2"},
                      BadInvocation{{"--yaw-rate", "nan"}, "nan"},
                      BadInvocation{{"--yaw-rate", "abc"}, "abc"},
                      BadInvocation{{"--spacing", "0"}, "--spacing = 0"},
                      BadInvocation{{"--method", "fancy"}, "fancy"}, BadInvocation{{"--bogus"}, "--bogus"},
                      BadInvocation{{"--yaw-rate", "0.1", "--previous", "3"}, "excludes"},
                      BadInvocation{{"--format", "bmp"}, "bmp"},
                      BadInvocation{{"--compare", "--format", "json"}, "--compare"},
                      BadInvocation{{"-o", "/nonexistent-dir/x.json"}, "/nonexistent-dir/x.json"}),
    [](const ::testing::TestParamInfo<BadInvocation>& info) { return "case" + std::to_string(info.index); });

TEST(CliPattern, FailedWriteLeavesNothingBehind) {
  const auto dir = test::fresh_directory("pattern-nowrite");
  const auto target = dir / "missing" / "p.png";
  const auto r = run_tentacles({"pattern", "-o", target.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(Cli, UnknownSubcommandAndNoSubcommandFail) {
  EXPECT_EQ(run_tentacles({"fly"}).exit_code, 2);
  EXPECT_EQ(run_tentacles({}).exit_code, 2);
  EXPECT_EQ(run_tentacles({"--help"}).exit_code, 0);
}

}  // namespace
}  // namespace tentacles
