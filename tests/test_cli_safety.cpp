#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace tentacles {
namespace {

using test::read_json;
using test::read_text;
using test::run_tentacles;

TEST(CliSafety, WritesTheRunsAndTheSummaryTheSameForAnyNumberOfJobs) {
  const auto dir = test::fresh_directory("safety");
  const auto r =
      run_tentacles({"safety", "--cases", "3", "--seed", "5", "--jobs", "2", "--out", (dir / "a").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| modified | thesis | norma | 3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 collided while the planner claimed the way safe"), std::string::npos) << r.out;
  const std::string csv = read_text(dir / "a" / "safety.csv");
  EXPECT_EQ(test::count_lines(csv), 1 + 3 * 2 * 2);  // a header, then cases x methods x models
  const auto json = read_json(dir / "a" / "summary.json");
  EXPECT_EQ(json["cases"], 3);
  EXPECT_EQ(json["collided_while_claimed_safe"], 0);
  ASSERT_EQ(json["summary"].size(), 4u);
  for (const auto& row : json["summary"]) {
    EXPECT_EQ(row["runs"], 3);
    EXPECT_EQ(row["arrived"].get<int>() + row["blocked"].get<int>() + row["no_progress"].get<int>() +
                  row["time_limit"].get<int>(),
              3);
  }
  EXPECT_NE(read_text(dir / "a" / "summary.md").find("| method | model | robot |"), std::string::npos);
  const auto again =
      run_tentacles({"safety", "--cases", "3", "--seed", "5", "--jobs", "1", "--out", (dir / "b").string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_text(dir / "b" / "safety.csv"), csv);
  std::filesystem::remove_all(dir);
}

TEST(CliSafety, ChoosesMethodsModelsAndRobots) {
  const auto dir = test::fresh_directory("safety-choice");
  const auto r = run_tentacles({"safety", "--cases", "2", "--methods", "classic", "--models", "realistic",
                                "--robots", "point,norma", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = read_json(dir / "summary.json");
  ASSERT_EQ(json["summary"].size(), 2u);
  EXPECT_EQ(json["summary"][0]["method"], "classic");
  EXPECT_EQ(json["summary"][0]["model"], "realistic");
  EXPECT_EQ(json["summary"][0]["robot"], "point");
  EXPECT_EQ(json["summary"][1]["robot"], "norma");
  std::filesystem::remove_all(dir);
}

// The options' ranges are in test_cli_limits.cpp; here the real binary, which must write nothing.
TEST(CliSafety, RejectsBadInputInOneLineAndWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "tentacles-safety-never";
  std::filesystem::remove_all(dir);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"safety", "--cases", "0", "--out", dir.string()},
        std::vector<std::string>{"safety", "--cases", "2", "--speed-sets", "16", "--out", dir.string()},
        std::vector<std::string>{"safety", "--cases", "2", "--models", "perfect", "--out", dir.string()},
        std::vector<std::string>{"safety", "--cases", "2", "--methods", "classic,classic", "--out",
                                 dir.string()},
        std::vector<std::string>{"safety", "--cases", "2", "--jobs", "-1", "--out", dir.string()}}) {
    const auto r = run_tentacles(args);
    EXPECT_EQ(r.exit_code, 2) << args[3] << ": " << r.err;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << args[3];
  }
}

}  // namespace
}  // namespace tentacles
