#include <fmt/format.h>

#include <functional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "progress.hpp"
#include "tentacles/io/run_io.hpp"
#include "tentacles/io/safety_io.hpp"
#include "tentacles/limits.hpp"
#include "work_bounds.hpp"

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

void run_safety_command(const SafetyOptions& o, Context& context) {
  SafetyParams params;
  params.cases = o.cases;
  params.seed = o.seed;
  check_speed_sets(params.planner.pattern, o.speed_sets);
  params.speed_sets = o.speed_sets;
  check_each_once("--methods", o.methods, "method");
  check_each_once("--models", o.models, "model");
  check_each_once("--robots", o.robots, "robot");
  params.methods.clear();
  for (const std::string& name : o.methods) params.methods.push_back(parse_method(name));
  const std::vector<SafetyModel> known = params.models;
  params.models.clear();
  for (const std::string& name : o.models)
    for (const SafetyModel& model : known)
      if (model.name == name) params.models.push_back(model);
  params.robots.clear();
  for (const std::string& name : o.robots) params.robots.push_back(name == "point" ? point_robot() : norma());
  params.jobs = worker_threads(o.jobs);
  naming_options({{"cases", "--cases"}, {"jobs", "--jobs"}}, [&] { validate(params); });
  io::OutputSet out = output_directory(o.out, {"safety.csv", "summary.json", "summary.md"});
  if (context.check_only()) return;

  ProgressLine progress(context.err, "safety", "cases", o.cases);
  // Ctrl-C ends the tool at once, with nothing written (main.cpp).
  const std::vector<SafetyRow> rows = run_safety(params, std::ref(progress));
  const double seconds = progress.finish();

  const std::vector<SafetySummary> summary = summarize_safety(rows, params);
  int claimed = 0, before_first_command = 0;
  long unusable = 0;
  for (const SafetySummary& s : summary) {
    claimed += s.claimed;
    before_first_command += s.collided[static_cast<std::size_t>(Claim::none)];
    unusable += s.unusable_measurements;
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
  out.add("safety.csv", io::safety_to_csv(rows));
  out.add("summary.json", json_text(json, 1) + "\n");
  out.add("summary.md",
          fmt::format("# Safety: {} random cases, seed {}, closed loop\n\n{}\nTook {:.1f} s on {} threads.\n",
                      o.cases, o.seed, table, seconds, params.jobs));
  out.commit();
  context.out << table;
  if (before_first_command > 0)
    print_line(context.out,
               fmt::format("{} runs collided before their first command took effect", before_first_command));
  if (unusable > 0)
    print_line(context.out, fmt::format("{} planning steps skipped for a measured state out of the core's "
                                        "range (the loop stopped instead; safety.csv has each run's count)",
                                        unusable));
  print_line(
      context.out,
      fmt::format("safety: {} runs in {:.1f} s on {} threads, {} collided while the planner claimed the "
                  "way safe; wrote safety.csv, summary.json and summary.md in {}/",
                  rows.size(), seconds, params.jobs, claimed, out.directory().string()));
  context.exit_code = claimed > 0 ? kExitTruePathCollided : kExitOk;
}

}  // namespace

void add_safety_command(CLI::App& app, Context& context) {
  auto o = std::make_shared<SafetyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "safety",
      "Closed loop over random chair-sized maps: both methods, every robot model; counts collisions");
  cmd->add_option("--cases", o->cases, "Number of random cases (map, start, destination)")
      ->transform(whole_number_in("--cases", 1, kMaxSafetyCases))
      ->capture_default_str();
  add_seed_option(*cmd, o->seed, "Seed of the experiment");
  add_speed_sets_option(*cmd, o->speed_sets);
  cmd->add_option("--methods", o->methods, "Methods, comma-separated, each once: modified, classic")
      ->delimiter(',')
      ->check(CLI::IsMember({"modified", "classic"}));
  cmd->add_option(
         "--models", o->models,
         "Robot models, comma-separated, each once: thesis (the yaw rate slews at α), realistic (a chair's: "
         "from rest, 0.5 m/s² acceleration, 1 m/s² braking, 1.02 m/s² wheel limit, 0.05 s latency, 0.1 s "
         "motor lag, 0.005 m/s wheel noise)")
      ->delimiter(',')
      ->check(CLI::IsMember({"thesis", "realistic"}));
  cmd->add_option("--robots", o->robots, "Robots, comma-separated, each once: norma, point")
      ->delimiter(',')
      ->check(CLI::IsMember({"norma", "point"}));
  add_jobs_option(*cmd, o->jobs);
  cmd->add_option("--out", o->out,
                  "Output directory (created if missing); its files are written all together or not at all")
      ->required();
  cmd->callback([o, &context] { run_safety_command(*o, context); });
}

}  // namespace tentacles::cli
