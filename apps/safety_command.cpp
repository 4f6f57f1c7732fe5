#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "progress.hpp"
#include "tentacles/io/files.hpp"
#include "tentacles/io/run_io.hpp"
#include "tentacles/io/safety_io.hpp"

namespace tentacles::cli {

namespace {

struct SafetyOptions {
  int cases = 1000;
  std::uint64_t seed = 1;
  std::vector<int> speed_sets = {0, 1, 2};
  std::vector<std::string> methods = {"modified", "classic"};
  std::vector<std::string> models = {"thesis", "realistic"};
  std::vector<std::string> robots = {"norma"};
  int jobs = 0;
  std::string out;
};

void run_safety_command(const SafetyOptions& o, int& exit_code) {
  SafetyParams params;
  if (o.cases < 1 || o.cases > 10'000'000)
    throw UsageError(fmt::format("--cases = {}: must be in 1..10000000", o.cases));
  params.cases = o.cases;
  params.seed = o.seed;
  params.speed_sets = o.speed_sets;
  if (o.jobs < 0 || o.jobs > 1024)
    throw UsageError(fmt::format("--jobs = {}: must be in 1..1024, or 0 for one per core", o.jobs));
  params.jobs = o.jobs == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : o.jobs;
  params.methods.clear();
  for (const std::string& name : o.methods) params.methods.push_back(parse_method(name));
  const std::vector<SafetyModel> known = params.models;
  params.models.clear();
  for (const std::string& name : o.models)
    for (const SafetyModel& model : known)
      if (model.name == name) params.models.push_back(model);
  params.robots.clear();
  for (const std::string& name : o.robots) params.robots.push_back(name == "point" ? point_robot() : norma());
  validate(params);
  const std::filesystem::path out = prepare_output_directory(o.out);

  const auto started = std::chrono::steady_clock::now();
  ProgressLine progress("safety", "cases", o.cases);
  std::vector<SafetyRow> rows;
  {
    const InterruptGuard guard;
    rows = run_safety(params, std::ref(progress), guard.flag());
    progress.finish();
    if (guard.interrupted()) {
      std::cerr << "safety: interrupted; nothing written\n";
      exit_code = kExitInterrupted;
      return;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const std::vector<SafetySummary> summary = summarize_safety(rows, params);
  int claimed = 0, before_first_command = 0;
  for (const SafetySummary& s : summary) {
    claimed += s.claimed;
    before_first_command += s.collided[static_cast<std::size_t>(Claim::none)];
  }
  nlohmann::json models = nlohmann::json::array();
  for (const SafetyModel& m : params.models)
    models.push_back({{"name", m.name}, {"params", io::robot_model_to_json(m.params)}});
  std::vector<std::string> methods;
  for (Method m : params.methods) methods.emplace_back(to_string(m));
  const nlohmann::json json = {{"cases", o.cases},
                               {"seed", o.seed},
                               {"speed_sets", o.speed_sets},
                               {"methods", methods},
                               {"models", models},
                               {"robots", o.robots},
                               {"resolution", params.map.resolution},
                               {"control_rate", params.loop.control_rate},
                               {"ticks_per_replan", params.loop.ticks_per_replan},
                               {"jobs", params.jobs},
                               {"seconds", seconds},
                               {"collided_while_claimed_safe", claimed},
                               {"summary", io::safety_summary_to_json(summary)}};
  const std::string table = io::safety_summary_to_markdown(summary);
  io::write_file_atomically(out / "safety.csv", io::safety_to_csv(rows));
  io::write_file_atomically(out / "summary.json", json.dump(1) + "\n");
  io::write_file_atomically(
      out / "summary.md",
      fmt::format("# Safety: {} random cases, seed {}, closed loop\n\n{}\nTook {:.1f} s on {} threads.\n",
                  o.cases, o.seed, table, seconds, params.jobs));
  std::cout << table;
  if (before_first_command > 0)
    std::cout << fmt::format("{} runs collided before their first command took effect\n",
                             before_first_command);
  std::cout << fmt::format(
      "safety: {} runs in {:.1f} s on {} threads, {} collided while the planner claimed the way safe; wrote "
      "safety.csv, summary.json and summary.md in {}/\n",
      rows.size(), seconds, params.jobs, claimed, out.string());
  exit_code = claimed > 0 ? kExitTruePathCollided : kExitOk;
}

}  // namespace

void add_safety_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SafetyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "safety",
      "Closed loop over random chair-sized maps: both methods, every robot model; counts collisions");
  cmd->add_option("--cases", o->cases, "Number of random cases (map, start, destination)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the experiment")->capture_default_str();
  cmd->add_option("--speed-sets", o->speed_sets, "Speed sets that the cases draw from, comma-separated")
      ->delimiter(',');
  cmd->add_option("--methods", o->methods, "Methods, comma-separated: modified, classic")
      ->delimiter(',')
      ->check(CLI::IsMember({"modified", "classic"}));
  cmd->add_option(
         "--models", o->models,
         "Robot models, comma-separated: thesis (the yaw rate slews at α), realistic (0.05 s latency, "
         "0.1 s motor lag, 1 m/s² wheel acceleration limit, 0.005 m/s wheel noise)")
      ->delimiter(',')
      ->check(CLI::IsMember({"thesis", "realistic"}));
  cmd->add_option("--robots", o->robots, "Robots, comma-separated: norma, point")
      ->delimiter(',')
      ->check(CLI::IsMember({"norma", "point"}));
  cmd->add_option("--jobs,-j", o->jobs, "Worker threads (0: one per core)")->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory (created if missing)")->required();
  cmd->callback([o, &exit_code] { run_safety_command(*o, exit_code); });
}

}  // namespace tentacles::cli
