// Every error is one line, with the bytes that could break it or drive the terminal escaped, and names the
// file or option and the field.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "run_command.hpp"

namespace tentacles {
namespace {

using cli::printable;
using test::count_lines;

const std::string kScenarios = TENTACLES_SOURCE_DIR "/scenarios/";

// What a terminal must never receive from an echoed value: a byte below 0x20 or 0x7f (ESC starts a control
// sequence, \n and \r break or rewrite the line).
bool has_control_byte(const std::string& text) {
  for (char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  return false;
}

TEST(CliErrors, PrintableEscapesEveryControlByteAndKeepsTheRest) {
  for (int byte = 0; byte < 0x80; ++byte) {
    const std::string one(1, static_cast<char>(byte));
    const std::string escaped = printable(one);
    if (byte >= 0x20 && byte < 0x7f) {
      EXPECT_EQ(escaped, one) << byte;
    } else {
      EXPECT_FALSE(has_control_byte(escaped)) << byte;
      EXPECT_EQ(escaped[0], '\\') << byte;
    }
  }
  EXPECT_EQ(printable("a\nb"), "a\\nb");
  EXPECT_EQ(printable("\r\t"), "\\r\\t");
  EXPECT_EQ(printable("\x1b[31mred"), "\\x1b[31mred");
  EXPECT_EQ(printable(std::string("nul\0", 4)), "nul\\x00");
  EXPECT_EQ(printable("\x7f"), "\\x7f");
  // Valid UTF-8 stays: 2, 3 and 4 bytes.
  EXPECT_EQ(printable("α = 0.2 rad/s², ω0 → 😀"), "α = 0.2 rad/s², ω0 → 😀");
  // The C1 controls (U+0080..U+009F; U+009B is a one-byte CSI on some terminals) are escaped, U+00A0 is not.
  EXPECT_EQ(printable("\xc2\x9b"
                      "2J"),
            "\\xc2\\x9b2J");
  EXPECT_EQ(printable("\xc2\xa0"), "\xc2\xa0");
  // Invalid UTF-8, byte by byte: a lone continuation, a truncated sequence, an overlong form, a surrogate,
  // beyond U+10FFFF, and bytes that never occur.
  EXPECT_EQ(printable("\x80"), "\\x80");
  EXPECT_EQ(printable("\xe2\x82"), "\\xe2\\x82");
  EXPECT_EQ(printable("\xc0\x80"), "\\xc0\\x80");
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");
  EXPECT_EQ(printable("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(printable("ok\xe2\x82"
                      "ok"),
            "ok\\xe2\\x82ok");
}

// A name or value with a newline and an ESC, as an attacker would craft it.
const std::string kHostile = "evil\n\x1b[2Jname\r\x7f";

void expect_one_clean_line(const test::CommandResult& r, const std::string& must_mention) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_FALSE(has_control_byte(r.err.substr(0, r.err.size() - 1))) << r.err;
  EXPECT_NE(r.err.find("evil\\n\\x1b[2Jname\\r\\x7f"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(must_mention), std::string::npos) << r.err;
}

TEST(CliErrors, AFileNameWithControlBytesIsEscaped) {
  const auto dir = test::fresh_directory("errors-file");
  expect_one_clean_line(
      test::run_tentacles({"plan", "--scenario", (dir / kHostile).string(), "--out", (dir / "out").string()}),
      "cannot read");
  // An output directory that cannot be made.
  std::ofstream(dir / "file") << "x";
  expect_one_clean_line(test::run_tentacles({"plan", "--scenario", kScenarios + "corridor.yaml", "--out",
                                             (dir / "file" / kHostile).string()}),
                        "not a directory");
  expect_one_clean_line(test::run_tentacles({"pattern", "-o", (dir / kHostile / "p.json").string()}),
                        "no such directory");
  std::filesystem::remove_all(dir);
}

TEST(CliErrors, AnOptionValueWithControlBytesIsEscaped) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"pattern", "--yaw-rate", kHostile},
                                             {"pattern", "--speed-set", kHostile},
                                             {"pattern", "--method", kHostile},
                                             {"pattern", "--format", kHostile},
                                             {"sweep", "--seed", kHostile, "--out", "x"},
                                             {"sweep", "--speed-sets", "0," + kHostile, "--out", "x"},
                                             {"pattern", "--" + kHostile}}) {
    SCOPED_TRACE(args[1]);
    expect_one_clean_line(test::run_tentacles(args), args[1] == "--" + kHostile ? "" : args[1]);
  }
}

TEST(CliErrors, AYamlValueWithControlBytesIsEscapedAndTheFileNamed) {
  const auto dir = test::fresh_directory("errors-yaml");
  const auto scenario = dir / "hostile.yaml";
  // The hostile text as a YAML double-quoted scalar.
  std::ofstream(scenario) << "map: {source: geometry, width: 40, height: 40, resolution: 0.05}\n"
                             "start: {x: 5, y: 5, theta: 0}\ndestination: {x: 30, y: 30}\n"
                             "planner: {method: \"evil\\n\\e[2Jname\\r\\x7f\"}\n";
  const auto r =
      test::run_tentacles({"plan", "--scenario", scenario.string(), "--out", (dir / "out").string()});
  expect_one_clean_line(r, scenario.string());
  EXPECT_NE(r.err.find("method"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

TEST(CliErrors, ProgressLinesEscapeTheOutputDirectory) {
  const auto dir = test::fresh_directory("errors-progress");
  const auto out = dir / kHostile;
  const auto r =
      test::run_tentacles({"plan", "--scenario", kScenarios + "corridor.yaml", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.err);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    EXPECT_FALSE(has_control_byte(line)) << line;
    ++count;
  }
  EXPECT_EQ(count, 2) << r.err;
  EXPECT_NE(r.err.find("wrote " + dir.string() + "/evil\\n\\x1b[2Jname\\r\\x7f/plan.json"), std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::exists(out / "plan.json"));
  std::filesystem::remove_all(dir);
}

TEST(CliErrors, InProcessErrorsAreOneEscapedLineToo) {
  std::ostringstream out, err;
  EXPECT_EQ(cli::run_cli({"pattern", "--zoom", kHostile}, out, err), 2);
  EXPECT_EQ(err.str(), "tentacles: error: --zoom = evil\\n\\x1b[2Jname\\r\\x7f: must be a number\n");
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace tentacles
