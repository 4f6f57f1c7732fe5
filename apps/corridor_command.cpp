#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "loop_options.hpp"
#include "model_options.hpp"
#include "tentacles/io/loop_io.hpp"
#include "tentacles/io/run_io.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/plot/loop_plot.hpp"
#include "tentacles/plot/simulation_plot.hpp"
#include "thesis_experiments.hpp"
#include "work_bounds.hpp"

namespace tentacles::cli {

namespace {

struct CorridorOptions {
  std::string scenario;
  int runs = 4;
  RobotModelParams model = corridor_model();  // its noise seed is each run's
  std::uint64_t seed = 1;
  std::string out;
  LoopOptions loop;
};

constexpr int kMaxRuns = 100;

std::vector<std::string> corridor_files(int runs) {
  std::vector<std::string> names;
  for (Method method : {Method::modified, Method::classic})
    for (int test = 1; test <= runs; ++test)
      names.push_back(fmt::format("{}-test{}.png", to_string(method), test));
  names.push_back("corridor.md");
  names.push_back("corridor.json");
  return names;
}

// --loop receding or replan-on-deviation: each run driven in that loop; a run that does not arrive is
// reported, not an error, since arriving is what a loop is measured on.
void run_corridor_in_loop(const CorridorOptions& o, const LoopParams& loop, const io::Scenario& scenario,
                          const std::shared_ptr<const World>& world, RobotModelParams model,
                          io::OutputSet& out, Context& context) {
  const auto map = std::make_shared<const CollisionMap>(world);
  nlohmann::json runs = nlohmann::json::array();
  std::string table =
      "| method | test | seed | outcome | re-plans | for deviation | biggest path error [m] | footprint "
      "collided |\n|---|---|---|---|---|---|---|---|\n";
  int collided = 0, short_of_goal = 0;
  for (Method method : {Method::modified, Method::classic}) {
    PlannerConfig config = scenario.planner;
    config.method = method;
    const Planner planner(map, scenario.robot, config);
    for (int test = 1; test <= o.runs; ++test) {
      model.noise_seed = o.seed + static_cast<std::uint64_t>(test) - 1;
      const LoopRun run =
          run_loop(planner, planner.checker(), scenario.start, scenario.destination, model, loop);
      collided += run.collision.has_value();
      short_of_goal += run.outcome != DriveOutcome::arrived;
      plot::LoopPicture picture;
      picture.title =
          fmt::format("{}: {} tentacles, test {} (realistic model, seed {}), --loop {}", scenario.name,
                      to_string(method), test, model.noise_seed, loop_option_name(loop.mode));
      picture.world = world.get();
      picture.run = &run;
      picture.start = scenario.start;
      picture.destination = scenario.destination;
      picture.arrival_tolerance = config.arrival_tolerance;
      out.add(fmt::format("{}-test{}.png", to_string(method), test),
              plot::draw_loop_run(picture, plot::ImageFormat::png));
      runs.push_back({{"method", std::string(to_string(method))},
                      {"test", test},
                      {"seed", model.noise_seed},
                      {"metrics", io::loop_metrics_to_json(run)},
                      {"replans", io::loop_run_to_json(run, planner, scenario.start, scenario.destination,
                                                       model, loop)["replans"]}});
      const std::string error =
          run.max_deviation ? fmt::format("{:.3f}", *run.max_deviation) : std::string("-");
      table += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", to_string(method), test,
                           model.noise_seed, to_string(run.outcome), run.replans.size(),
                           run.replans_for(ReplanReason::deviation), error, run.collision ? "yes" : "no");
      context.err << fmt::format("corridor: {} test {}: {}, {} re-plans{}\n", to_string(method), test,
                                 to_string(run.outcome), run.replans.size(),
                                 run.collision ? " (the footprint collides)" : "");
    }
  }
  out.add("corridor.md",
          fmt::format("# The corridor experiment, --loop {}\n\n{}: {} runs per method at {:.2f} m/s, driven "
                      "by the realistic model (latency {} s, motor lag {} s, wheel speed noise {} m/s, seeds "
                      "{}..{}).\n\n{}",
                      loop_option_name(loop.mode), scenario.name, o.runs,
                      SpeedSet(scenario.planner.pattern, scenario.planner.speed_set).speed(),
                      model.command_latency, model.motor_time_constant, model.wheel_speed_noise, o.seed,
                      o.seed + o.runs - 1, table));
  out.add("corridor.json",
          json_text(nlohmann::json{{"loop", io::loop_params_to_json(loop)}, {"runs", runs}}, 1) + "\n");
  out.commit();
  context.out << table;
  print_line(context.out,
             fmt::format("corridor: figures (<method>-test<N>.png), corridor.md and corridor.json are in {}/",
                         out.directory().string()));
  context.exit_code = collided > 0 ? kExitTruePathCollided : short_of_goal > 0 ? kExitNotArrived : kExitOk;
}

void run_corridor(const CorridorOptions& o, Context& context) {
  // Run N uses seed + N - 1, which must not wrap.
  if (o.seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(o.runs - 1))
    throw UsageError(fmt::format(
        "--seed = {}: must be <= {} for {} runs (run N uses seed + N - 1)", o.seed,
        std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(o.runs - 1), o.runs));
  const io::Scenario scenario = corridor_scenario(o.scenario);
  RobotModelParams model = o.model;
  validate_model(model);
  io::OutputSet out = output_directory(o.out, corridor_files(o.runs));
  const auto world = io::build_world(scenario);
  const ExecutionParams execution = execution_params(
      kDefaultControlRate, SpeedSet(scenario.planner.pattern, scenario.planner.speed_set).speed(),
      world->grid.resolution(), scenario.path.string() + ": map resolution");
  check_run_size(scenario.planner, execution);
  const LoopParams loop = loop_params(o.loop, execution.control_rate);
  if (context.check_only()) return;
  if (loop.mode != LoopMode::open) return run_corridor_in_loop(o, loop, scenario, world, model, out, context);

  const auto map = std::make_shared<const CollisionMap>(world);

  std::vector<std::vector<double>> deviations(2);
  nlohmann::json runs = nlohmann::json::array();
  int collisions = 0;
  for (Method method : {Method::modified, Method::classic}) {
    PlannerConfig config = scenario.planner;
    config.method = method;
    config.candidate_checks = CandidateChecks::all;  // the pictures show every candidate
    const Planner planner(map, scenario.robot, config);
    for (int test = 1; test <= o.runs; ++test) {
      model.noise_seed = o.seed + static_cast<std::uint64_t>(test) - 1;
      const Run run = drive_corridor_open_loop(planner, scenario, model, o.seed, test, execution);
      collisions += run.collision.has_value();
      deviations[method == Method::classic].push_back(run.deviation.max_time_aligned);
      plot::SimulationPicture picture;
      picture.title =
          fmt::format("{}: {} tentacles, test {} (realistic model, seed {}): X(t), Y(t) planned against true",
                      scenario.name, to_string(method), test, model.noise_seed);
      picture.world = world.get();
      picture.run = &run;
      picture.start = scenario.start;
      picture.destination = scenario.destination;
      picture.arrival_tolerance = config.arrival_tolerance;
      const std::string stem = fmt::format("{}-test{}", to_string(method), test);
      out.add(stem + ".png", plot::draw_simulation(picture, plot::ImageFormat::png));
      runs.push_back({{"method", std::string(to_string(method))},
                      {"test", test},
                      {"seed", model.noise_seed},
                      {"metrics", io::metrics_to_json(run)}});
      context.err << fmt::format("corridor: {} test {}: biggest deviation {:.3f} m{}\n", to_string(method),
                                 test, run.deviation.max_time_aligned,
                                 run.collision ? " (the true path collides)" : "");
    }
  }
  std::string header = "| biggest deviation [m] |", rule = "|---|";
  for (int test = 1; test <= o.runs; ++test) header += fmt::format(" test {} |", test), rule += "---|";
  std::string table = header + "\n" + rule + "\n";
  for (int m = 1; m >= 0; --m) {
    table += fmt::format("| {} (here) |", m == 1 ? "classic" : "modified");
    for (double d : deviations[m]) table += fmt::format(" {:.3f} |", d);
    table += "\n";
  }
  for (int m = 1; m >= 0; --m) {
    table += fmt::format("| {} (thesis, Table 7.1) |", m == 1 ? "classic" : "modified");
    for (int test = 0; test < o.runs; ++test)
      table += test < 4 ? fmt::format(" {:.2f} |",
                                      m == 1 ? kThesisCorridorClassic[test] : kThesisCorridorModified[test])
                        : " |";
    table += "\n";
  }
  const std::string markdown = fmt::format(
      "# The corridor experiment (thesis Table 7.1)\n\n{}: {} runs per method between the same start and "
      "goal at "
      "{:.2f} m/s, planned once and driven open loop by the realistic model (latency {} s, motor lag {} s, "
      "wheel "
      "speed noise {} m/s, seeds {}..{}).\n\n{}",
      scenario.name, o.runs, SpeedSet(scenario.planner.pattern, scenario.planner.speed_set).speed(),
      model.command_latency, model.motor_time_constant, model.wheel_speed_noise, o.seed, o.seed + o.runs - 1,
      table);
  out.add("corridor.md", markdown);
  out.add("corridor.json", json_text(nlohmann::json{{"runs", runs}}, 1) + "\n");
  out.commit();
  context.out << table;
  print_line(context.out,
             fmt::format("corridor: figures (<method>-test<N>.png), corridor.md and corridor.json are in {}/",
                         out.directory().string()));
  context.exit_code = collisions > 0 ? kExitTruePathCollided : kExitOk;
}

}  // namespace

void add_corridor_command(CLI::App& app, Context& context) {
  auto o = std::make_shared<CorridorOptions>();
  CLI::App* cmd = app.add_subcommand("corridor",
                                     "The thesis's corridor experiment (Table 7.1): 4 runs per method with "
                                     "the realistic robot model");
  cmd->add_option("--scenario", o->scenario, "The corridor scenario (scenarios/corridor.yaml)")->required();
  cmd->add_option("--runs", o->runs, "Runs per method")
      ->transform(whole_number_in("--runs", 1, kMaxRuns))
      ->capture_default_str();
  add_model_effect_options(*cmd, o->model);
  add_seed_option(*cmd, o->seed, "Seed of the first run; run N uses seed + N - 1");
  add_loop_options(*cmd, o->loop);
  cmd->add_option("--out", o->out,
                  "Output directory (created if missing); its files are written all together or not at all")
      ->required();
  cmd->callback([o, &context] { run_corridor(*o, context); });
}

}  // namespace tentacles::cli
