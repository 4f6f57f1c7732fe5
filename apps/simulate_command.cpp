#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "model_options.hpp"
#include "tentacles/io/files.hpp"
#include "tentacles/io/run_io.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/plot/simulation_plot.hpp"

namespace tentacles::cli {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::optional<std::string> method;
  std::optional<int> speed_set;
  std::optional<std::uint64_t> seed;
  bool no_quantize = false;
  ModelOptions model;
  std::string out;
};

void run_simulate(const SimulateOptions& o, int& exit_code) {
  io::Scenario scenario = io::read_scenario(o.scenario);
  apply_overrides(scenario, o.method, o.speed_set, o.seed);
  const RobotModelParams model =
      robot_model(o.model, scenario.robot.track_width, scenario.planner.pattern.rotational_acceleration);
  // Whole control periods per tentacle, so that the controller's ticks can drive each one exactly (spec §8).
  if (!o.no_quantize) scenario.planner.control_period = 1.0 / o.model.control_rate;

  const auto world = io::build_world(scenario);
  // Only once the inputs have loaded: a bad map must not leave an empty output directory behind.
  const std::filesystem::path out = prepare_output_directory(o.out);
  scenario.planner.candidate_checks = CandidateChecks::all;  // the picture and the JSON show every candidate
  const Planner planner(std::make_shared<const CollisionMap>(world), scenario.robot, scenario.planner);
  const ExecutionParams execution =
      execution_params(o.model, planner.speed_set().speed(), world->grid.resolution());
  const Run run = plan_and_drive(planner, scenario.start, scenario.destination, model, execution);

  const auto json = io::run_to_json(run, planner, scenario.start, scenario.destination, model, execution);
  io::write_file_atomically(out / "run.json", json.dump(1) + "\n");
  plot::SimulationPicture picture;
  picture.title = fmt::format("{}: {} tentacles, speed set {} (v = {:.3f} m/s), {} robot model",
                              scenario.name, to_string(scenario.planner.method), scenario.planner.speed_set,
                              planner.speed_set().speed(), to_string(model.kind));
  picture.world = world.get();
  picture.run = &run;
  picture.start = scenario.start;
  picture.destination = scenario.destination;
  picture.arrival_tolerance = scenario.planner.arrival_tolerance;
  plot::draw_simulation(picture, out / "simulation.png", plot::ImageFormat::png);
  plot::draw_simulation(picture, out / "simulation.svg", plot::ImageFormat::svg);

  std::cerr << fmt::format("tentacles simulate: {}: {}\n", to_string(run.plan.status), run.plan.message);
  std::cerr << fmt::format(
      "tentacles simulate: biggest deviation {:.4g} m (rms {:.4g} m), cross-track {:.4g} m{}\n",
      run.deviation.max_time_aligned, run.deviation.rms_time_aligned, run.deviation.max_cross_track,
      run.collision ? fmt::format(", warning: the true path collides at t = {:.2f} s ({})",
                                  run.collision->time, to_string(run.collision->reason))
                    : std::string(", the true path is collision-free"));
  std::cerr << "tentacles simulate: wrote " << (out / "run.json").string()
            << ", simulation.png and simulation.svg\n";
  exit_code = run.plan.status == PlanStatus::arrived && run.collision ? kExitTruePathCollided
                                                                      : exit_code_for(run.plan.status);
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd =
      app.add_subcommand("simulate", "Plan once, drive the chain without re-planning, measure the deviation");
  cmd->add_option("--scenario", o->scenario, "Scenario YAML file")->required();
  cmd->add_option("--method", o->method, "Override the scenario's method")
      ->check(CLI::IsMember({"modified", "classic"}));
  cmd->add_option("--speed-set,-k", o->speed_set, "Override the scenario's speed set (0..15)");
  cmd->add_option("--seed", o->seed, "Override the random map's seed");
  cmd->add_flag("--no-quantize", o->no_quantize,
                "Keep the pattern's lengths instead of rounding them to whole control periods");
  add_model_options(*cmd, o->model);
  cmd->add_option("--out", o->out, "Output directory (created if missing)")->required();
  cmd->callback([o, &exit_code] { run_simulate(*o, exit_code); });
}

}  // namespace tentacles::cli
