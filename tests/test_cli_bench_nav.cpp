// `tentacles bench-nav` end to end on a tiny suite (tests/data/nav_suite: a 6 x 3 m room, two short tasks and
// one whose start lies inside a block), closed loop on the realistic model: the outputs, the invalid task,
// the same runs for any --jobs, and bad task files refused in one line with nothing written.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace tentacles {
namespace {

using test::read_json;
using test::read_text;
using test::run_tentacles;

const std::filesystem::path kSuite = std::filesystem::path(TENTACLES_SOURCE_DIR) / "tests/data/nav_suite";

// The runs without their wall-clock figures, which alone may differ from one run to the next.
nlohmann::json without_wall_time(nlohmann::json runs) {
  for (auto& run : runs) {
    run.erase("planning_ms_mean");
    run.erase("planning_ms_max");
  }
  return runs;
}

TEST(CliBenchNav, WritesRunsSummaryAndFigureTheSameForAnyNumberOfJobs) {
  const auto dir = test::fresh_directory("bench-nav");
  const auto r =
      run_tentacles({"bench-nav", "--suite", kSuite.string(), "--jobs", "2", "--out", (dir / "a").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("bench-nav: 3/3 tasks"), std::string::npos) << r.err;
  const auto json = read_json(dir / "a" / "summary.json");
  EXPECT_EQ(json["tasks"], 3);
  EXPECT_EQ(json["invalid"], 1);
  EXPECT_EQ(json["valid"], 2);
  ASSERT_EQ(json["runs"].size(), 3u);
  const auto& runs = json["runs"];
  EXPECT_EQ(runs[0]["task"], "room:1");
  EXPECT_EQ(runs[1]["task"], "room:2");
  EXPECT_EQ(runs[1]["status"], "invalid");
  EXPECT_NE(runs[1]["reason"].get<std::string>().find("start"), std::string::npos) << runs[1];
  // Two short drives across an empty room: both arrive, without touching anything.
  int successes = 0;
  for (const int k : {0, 2}) {
    const auto& run = runs[k];
    EXPECT_EQ(run["status"], "success") << run;
    EXPECT_EQ(run["collided"], false);
    successes += run["success"].get<bool>();
    EXPECT_LE(run["time_to_goal"].get<double>(), run["time"].get<double>());
    // The driven path is no shorter than the straight line to the 1 m circle.
    EXPECT_GT(run["path_length"].get<double>(), run["shortest_length"].get<double>() / 1.09 - 1.0);
    EXPECT_GT(run["score"].get<double>(), 0.0);
    EXPECT_LE(run["score"].get<double>(), 0.5);
    EXPECT_GT(run["planning_cycles"].get<int>(), 0);
    EXPECT_GE(run["unsafe_share"].get<double>(), 0.0);
    EXPECT_LE(run["unsafe_share"].get<double>(), 1.0);
  }
  EXPECT_DOUBLE_EQ(json["success_rate"].get<double>(), successes / 2.0);
  EXPECT_DOUBLE_EQ(json["collision_rate"].get<double>() + json["timeout_rate"].get<double>() +
                       json["success_rate"].get<double>(),
                   1.0);
  EXPECT_EQ(json["settings"]["robot"]["name"], "norma");
  EXPECT_EQ(json["settings"]["planner"]["arrival_tolerance"], 1.0);
  EXPECT_EQ(json["settings"]["planner"]["heuristic"], "route");
  const std::string csv = read_text(dir / "a" / "runs.csv");
  EXPECT_EQ(test::count_lines(csv), 4);
  EXPECT_EQ(csv.rfind("task,status,success,collided,timeout,time,", 0), 0u) << csv;
  EXPECT_EQ(read_text(dir / "a" / "failures.png").substr(1, 3), "PNG");

  const auto again =
      run_tentacles({"bench-nav", "--suite", kSuite.string(), "--jobs", "1", "--out", (dir / "b").string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(without_wall_time(read_json(dir / "b" / "summary.json")["runs"]), without_wall_time(runs));
  // A selection of tasks, and the classic method through the generic parser.
  const auto some = run_tentacles({"bench-nav", "--suite", kSuite.string(), "--tasks", "1-2", "--method",
                                   "classic", "--heuristic", "euclidean", "--out", (dir / "c").string()});
  ASSERT_EQ(some.exit_code, 0) << some.err;
  const auto chosen = read_json(dir / "c" / "summary.json");
  ASSERT_EQ(chosen["runs"].size(), 2u);
  EXPECT_EQ(chosen["runs"][0]["task"], "room:2");
  EXPECT_EQ(chosen["settings"]["planner"]["method"], "classic");
  EXPECT_EQ(chosen["settings"]["planner"]["heuristic"], "euclidean");
  // A planner setting by its scenario name, after the suite's defaults.
  const auto set = run_tentacles({"bench-nav", "--suite", kSuite.string(), "--tasks", "1", "--set",
                                  "pivot_recovery=false", "time_weight=0.5", "--out", (dir / "d").string()});
  ASSERT_EQ(set.exit_code, 0) << set.err;
  const auto planner = read_json(dir / "d" / "summary.json")["settings"]["planner"];
  EXPECT_EQ(planner["pivot_recovery"], false);
  EXPECT_EQ(planner["time_weight"], 0.5);
  std::filesystem::remove_all(dir);
}

// Issue 13 point 7: an L-corner between corridors 0.70 m wide (0.05 m cells), which the inscribed disc's
// route passes but Norma's 0.635 x 0.915 m rectangle cannot turn (it needs 0.7725 m: L <= 2 (a √2 - w)):
// with --reachability on, the task beyond the corner is proven unreachable (on a 2 cm, 2° lattice), not
// driven, and counted apart; the short one before the corner is proven reachable and driven.
TEST(CliBenchNav, ATaskTheFootprintCannotReachIsUnreachable) {
  const auto dir = test::fresh_directory("bench-nav-unreachable");
  const int cells = 70;  // 3.5 m
  std::string pixels(cells * cells, static_cast<char>(0));
  auto carve = [&](double x0, double y0, double x1, double y1) {
    for (int j = static_cast<int>(std::lround(y0 / 0.05)); j < std::lround(y1 / 0.05); ++j)
      for (int i = static_cast<int>(std::lround(x0 / 0.05)); i < std::lround(x1 / 0.05); ++i)
        pixels[static_cast<std::size_t>((cells - 1 - j) * cells + i)] = static_cast<char>(254);
  };
  carve(0.25, 0.5, 2.7, 1.2);  // the horizontal leg
  carve(2.0, 0.5, 2.7, 3.4);   // the vertical leg
  std::ofstream(dir / "corner.pgm", std::ios::binary) << "P5\n" << cells << " " << cells << "\n255\n" << pixels;
  std::ofstream(dir / "corner.yaml") << "image: corner.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                                        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir / "tasks.csv") << "map,start_x,start_y,start_yaw,goal_x,goal_y\n"
                                      "corner,0.9,0.85,0,2.35,3.0\ncorner,0.9,0.85,0,2.0,0.85\n";
  const auto r = run_tentacles({"bench-nav", "--suite", dir.string(), "--reachability", "on",
                                "--reachability-step", "0.02", "--reachability-headings", "180", "--out",
                                (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(0 invalid, 1 unreachable)"), std::string::npos) << r.out;
  const auto json = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(json["unreachable"], 1);
  EXPECT_EQ(json["invalid"], 0);
  EXPECT_EQ(json["valid"], 1);
  const auto& runs = json["runs"];
  EXPECT_EQ(runs[0]["status"], "unreachable") << runs[0];
  EXPECT_EQ(runs[0]["reachability"]["verdict"], "unreachable");
  EXPECT_EQ(runs[0]["time"], nullptr);
  EXPECT_NE(runs[0]["reason"].get<std::string>().find("the footprint cannot reach the goal"), std::string::npos);
  EXPECT_EQ(runs[1]["reachability"]["verdict"], "reachable") << runs[1];
  EXPECT_NE(runs[1]["status"], "unreachable");
  EXPECT_GT(runs[1]["planning_cycles"].get<int>(), 0);
  EXPECT_EQ(json["settings"]["reachability"]["headings"], 180);
  const std::string csv = read_text(dir / "out" / "runs.csv");
  EXPECT_NE(csv.find(",reachability\n"), std::string::npos);
  EXPECT_NE(csv.find("corner:1,unreachable,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",reachable\n"), std::string::npos) << csv;
  // Off, the default for a folder: nothing says reachability.
  const auto off = run_tentacles({"bench-nav", "--suite", dir.string(), "--tasks", "1", "--out", (dir / "off").string()});
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const auto plain = read_json(dir / "off" / "summary.json");
  EXPECT_FALSE(plain.contains("unreachable"));
  EXPECT_FALSE(plain["runs"][0].contains("reachability"));
  std::filesystem::remove_all(dir);
}

TEST(CliBenchNav, RejectsBadTaskFilesInOneLineAndWritesNothing) {
  const auto dir = test::fresh_directory("bench-nav-bad");
  const auto out = dir / "out";
  std::filesystem::copy_file(kSuite / "room.yaml", dir / "room.yaml");
  std::filesystem::copy_file(kSuite / "room.pgm", dir / "room.pgm");
  struct Case {
    std::string tasks, expected;
  };
  const std::vector<Case> cases = {
      {"map,start_x,start_y,start_yaw,goal_x\nroom,1,1,0,2\n",
       "tasks.csv: header: must have the columns map, "
       "start_x, start_y, start_yaw, goal_x, goal_y "
       "(missing goal_y)"},
      {"map,start_x,start_y,start_yaw,goal_x,goal_y\nroom,nan,1,0,2,2\n",
       "tasks.csv:2: start_x = nan: must be a "
       "finite number"},
      {"map,start_x,start_y,start_yaw,goal_x,goal_y\nroom,1,1,0,2,2\nhall,1,1,0,2,2\n",
       "tasks.csv:3: map = hall: " + (dir / "hall.yaml").string() + " does not exist"},
      {"map,start_x,start_y,start_yaw,goal_x,goal_y\nroom,1,1,0,2\n",
       "tasks.csv:2: has 5 columns: must have the "
       "header's 6"},
      {"map,start_x,start_y,start_yaw,goal_x,goal_y\n", "tasks.csv: has no tasks"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "tasks.csv") << c.tasks;
    const auto r = run_tentacles({"bench-nav", "--suite", dir.string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << c.tasks;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.tasks;
  }
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"bench-nav", "--suite", "barn", "--benchmarks", (dir / "none").string(),
                                 "--out", out.string()},
        std::vector<std::string>{"bench-nav", "--suite", kSuite.string(), "--method", "dwb", "--out",
                                 out.string()},
        std::vector<std::string>{"bench-nav", "--suite", kSuite.string(), "--tasks", "2-7", "--out",
                                 out.string()},
        std::vector<std::string>{"bench-nav", "--suite", kSuite.string(), "--limit", "0", "--out",
                                 out.string()},
        std::vector<std::string>{"bench-nav", "--suite", kSuite.string(), "--set", "no_such_setting=1",
                                 "--out", out.string()},
        std::vector<std::string>{"bench-nav", "--suite", kSuite.string(), "--set", "pivot_recovery=yes",
                                 "--out", out.string()},
        std::vector<std::string>{"bench-nav", "--suite", kSuite.string(), "--set", "speed_set=nan", "--out",
                                 out.string()},
        std::vector<std::string>{"bench-nav", "--suite", kSuite.string(), "--set", "pivot_yaw_rate=-1",
                                 "--out", out.string()}}) {
    const auto r = run_tentacles(args);
    EXPECT_EQ(r.exit_code, 2) << args[2];
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tentacles
