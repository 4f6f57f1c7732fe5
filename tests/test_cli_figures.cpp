// `tentacles figures` (issue 15): the committed gallery (docs/figures/) is what the command makes now, and
// every file that its index and docs/figures.md show exists.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace tentacles::test {
namespace {

const std::filesystem::path kSource = TENTACLES_SOURCE_DIR;
const std::filesystem::path kGallery = kSource / "docs" / "figures";

// The link targets of a markdown text: ](target) and src="target".
std::vector<std::string> link_targets(const std::string& text) {
  std::vector<std::string> targets;
  const std::regex link(R"(\]\(([^)\s]+)\)|src="([^"]+)\")");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it)
    targets.push_back((*it)[1].matched ? (*it)[1].str() : (*it)[2].str());
  return targets;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The tables and a cheap figure, made now, against the committed ones. Table 7.1 drives the corridor's 16
// runs and the thesis model's 2 (a few seconds).
TEST(CliFigures, TheCommittedTablesAreWhatTheCommandMakesNow) {
  const auto dir = fresh_directory("figures");
  const auto result = run_tentacles({"figures", "--only", "table3_1,table7_1,fig4_1", "--scenarios",
                                     (kSource / "scenarios").string(), "--out", dir.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // Progress: one line per item, in the order of the thesis, then the summary.
  EXPECT_EQ(count_lines(result.err), 4) << result.err;
  EXPECT_NE(result.err.find("figures: [3/3] table7_1"), std::string::npos) << result.err;
  for (const char* table : {"table3_1.md", "table3_1.csv", "table7_1.md", "table7_1.csv"}) {
    const std::string made = read_text(dir / table);
    ASSERT_FALSE(made.empty()) << table;
    EXPECT_EQ(made, read_text(kGallery / table))
        << table << " differs from docs/figures/" << table
        << ": regenerate the gallery with tentacles figures --out docs/figures --gallery docs/figures.md";
  }
  const std::string png = read_text(dir / "fig4_1.png");
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(read_text(dir / "fig4_1.svg").find("<svg"), std::string::npos);
  // The index lists what was made, and only that.
  const std::string index = read_text(dir / "index.md");
  EXPECT_NE(index.find("## Table 3.1"), std::string::npos);
  EXPECT_NE(index.find("## Fig. 4.1"), std::string::npos);
  EXPECT_EQ(index.find("## Fig. 4.2"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// Table 3.1 against the closed form of spec §2, v_k = 0.25 + (k/15)^1.2 (10 - 0.25), and the two misprints
// that the spec names (k = 6 printed 3.467, k = 11 printed 6.670), on the committed table.
TEST(CliFigures, Table3_1IsTheFormulaAndMarksTheThesissTwoMisprints) {
  const auto rows = csv_rows(read_text(kGallery / "table3_1.csv"));
  ASSERT_EQ(rows.size(), 17u);
  EXPECT_EQ(rows[0][0], "k");
  std::set<int> misprints;
  for (int k = 0; k < 16; ++k) {
    const auto& row = rows[k + 1];
    ASSERT_EQ(row.size(), 7u);
    EXPECT_EQ(std::stoi(row[0]), k);
    EXPECT_NEAR(std::stod(row[2]), 0.25 + std::pow(k / 15.0, 1.2) * 9.75, 1e-6) << "k = " << k;
    EXPECT_NEAR(std::stod(row[5]), 8.0 + 33.5 * std::pow(k / 15.0, 1.2), 1e-6) << "k = " << k;
    if (row[4] == "yes") misprints.insert(k);
  }
  EXPECT_EQ(misprints, (std::set<int>{6, 11}));
  EXPECT_EQ(rows[7][3], "3.467");
  EXPECT_EQ(rows[12][3], "6.670");
  EXPECT_EQ(rows[16][6], "inf");  // set 15: every tentacle straight
  // R_0 = l_0 / (Δφ (1 - 0)) with Δφ = 1.2 π/2 (spec §3: 4.2441 m).
  EXPECT_NEAR(std::stod(rows[1][6]), 8.0 / (1.2 * M_PI / 2.0), 1e-5);
}

// Every figure and table that the committed index and gallery show is there, each PNG below 300 kB, and every
// PNG there is shown.
TEST(CliFigures, EveryFileTheCommittedIndexListsExists) {
  const std::string index = read_text(kGallery / "index.md");
  ASSERT_FALSE(index.empty());
  std::set<std::string> listed;
  for (const auto& target : link_targets(index)) {
    listed.insert(target);
    EXPECT_TRUE(std::filesystem::is_regular_file(kGallery / target)) << target;
    if (target.ends_with(".png")) {
      EXPECT_LT(std::filesystem::file_size(kGallery / target), 300u * 1024u) << target;
    }
  }
  // Every figure of the command is listed: tables 3.1 and 7.1, Figs. 4.1-4.2, 4.4-4.6, 5.1-5.5, 6.2-6.7 and
  // 7.3-7.4, the closed-loop runs beside 6.x and 7.x.
  for (const char* file : {"table3_1.md", "table3_1.csv", "table7_1.md", "fig4_1.png", "fig4_2.png",
                           "fig4_6.png", "fig5_5.png", "fig6_2.png", "fig6_2_closed_loop.png",
                           "fig6_7_closed_loop.png", "fig7_3.png", "fig7_4_closed_loop.png"})
    EXPECT_EQ(listed.count(file), 1u) << file;
  for (const auto& entry : std::filesystem::directory_iterator(kGallery))
    if (entry.path().extension() == ".png")
      EXPECT_EQ(listed.count(entry.path().filename().string()), 1u) << entry.path() << " is not in the index";
  const std::string gallery = read_text(kSource / "docs" / "figures.md");
  ASSERT_FALSE(gallery.empty());
  int shown = 0;
  for (const auto& target : link_targets(gallery)) {
    EXPECT_TRUE(std::filesystem::is_regular_file(kSource / "docs" / target)) << target;
    shown += target.ends_with(".png");
  }
  EXPECT_GE(shown, 26);
}

TEST(CliFigures, AnUnknownNameIsOneLineNamingIt) {
  const auto dir = fresh_directory("figures-bad");
  const auto result = run_tentacles({"figures", "--only", "fig4_1,fig9_9", "--out", (dir / "out").string()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("--only = fig9_9: must be one of table3_1, fig4_1"), std::string::npos)
      << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tentacles::test
