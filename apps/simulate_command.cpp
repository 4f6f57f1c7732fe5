#include <fmt/format.h>

#include <optional>
#include <string>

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
#include "work_bounds.hpp"

namespace tentacles::cli {

namespace {

// The spacing of the plan inside run.json, and of the path drawn in simulation.png/.svg [m].
constexpr double kRunPlanSpacing = 0.1, kDrawnPathSpacing = 0.05;

struct SimulateOptions {
  std::string scenario;
  std::optional<std::string> method;
  std::optional<int> speed_set;
  std::optional<std::uint64_t> seed;
  bool no_quantize = false;
  ModelOptions model;
  std::string out;
  LoopOptions loop;
};

// --loop receding or replan-on-deviation: the session's loop instead of the open-loop drive.
void simulate_in_loop(const io::Scenario& scenario, const std::shared_ptr<const World>& world,
                      const RobotModelParams& model, const LoopParams& loop, io::OutputSet& out,
                      Context& context) {
  const Planner planner(std::make_shared<const CollisionMap>(world), scenario.robot, scenario.planner);
  const LoopRun run = run_loop(planner, planner.checker(), scenario.start, scenario.destination, model, loop);
  out.add(
      "run.json",
      json_text(io::loop_run_to_json(run, planner, scenario.start, scenario.destination, model, loop), 1) +
          "\n");
  plot::LoopPicture picture;
  picture.title =
      fmt::format("{}: {} tentacles, speed set {} (v = {:.3f} m/s), {} robot model, --loop {}", scenario.name,
                  to_string(scenario.planner.method), scenario.planner.speed_set, planner.speed_set().speed(),
                  to_string(model.kind), loop_option_name(loop.mode));
  picture.world = world.get();
  picture.run = &run;
  picture.start = scenario.start;
  picture.destination = scenario.destination;
  picture.arrival_tolerance = scenario.planner.arrival_tolerance;
  out.add("simulation.png", plot::draw_loop_run(picture, plot::ImageFormat::png));
  out.add("simulation.svg", plot::draw_loop_run(picture, plot::ImageFormat::svg));
  out.commit();
  print_line(context.err, fmt::format("tentacles simulate: --loop {}: {}{}", loop_option_name(loop.mode),
                                      to_string(run.outcome), run.message.empty() ? "" : ": " + run.message));
  print_line(
      context.err,
      fmt::format("tentacles simulate: {} re-plans ({} for deviation) over {:.2f} m in {:.1f} s{}{}",
                  run.replans.size(), run.replans_for(ReplanReason::deviation), run.driven_length, run.time,
                  run.max_deviation ? fmt::format(", biggest path error {:.4g} m", *run.max_deviation)
                                    : std::string(),
                  run.collision ? fmt::format(", warning: the footprint collides at t = {:.2f} s ({})",
                                              run.collision->time, to_string(run.collision->reason))
                                : std::string(", the footprint is collision-free")));
  print_line(context.err, "tentacles simulate: wrote " + out.path_of("run.json").string() +
                              ", simulation.png and simulation.svg");
  context.exit_code = exit_code_for(run);
}

void run_simulate(const SimulateOptions& o, Context& context) {
  io::Scenario scenario = io::read_scenario(o.scenario);
  apply_overrides(scenario, o.method, o.speed_set, o.seed);
  const RobotModelParams model =
      robot_model(o.model, scenario.robot.track_width, scenario.planner.pattern.rotational_acceleration);
  // Whole control periods per tentacle, so that the controller's ticks can drive each one exactly (spec §8).
  if (!o.no_quantize) {
    scenario.planner.control_period = 1.0 / o.model.control_rate;
    naming_options({{"control_period", "--control-rate"}}, [&] { validate(scenario.planner); });
  }
  check_plan_points(scenario.planner, std::min(kRunPlanSpacing, kDrawnPathSpacing), "");
  io::OutputSet out = output_directory(o.out, {"run.json", "simulation.png", "simulation.svg"});
  const auto world = io::build_world(scenario);
  const ExecutionParams execution =
      execution_params(o.model, SpeedSet(scenario.planner.pattern, scenario.planner.speed_set).speed(),
                       world->grid.resolution(), scenario.path.string() + ": map resolution");
  check_run_size(scenario.planner, execution);
  const LoopParams loop = loop_params(o.loop, o.model.control_rate);
  if (context.check_only()) return;
  if (loop.mode != LoopMode::open) return simulate_in_loop(scenario, world, model, loop, out, context);

  scenario.planner.candidate_checks = CandidateChecks::all;  // the picture and the JSON show every candidate
  const Planner planner(std::make_shared<const CollisionMap>(world), scenario.robot, scenario.planner);
  const Run run = plan_and_drive(planner, scenario.start, scenario.destination, model, execution);

  out.add(
      "run.json",
      json_text(io::run_to_json(run, planner, scenario.start, scenario.destination, model, execution), 1) +
          "\n");
  plot::SimulationPicture picture;
  picture.title = fmt::format("{}: {} tentacles, speed set {} (v = {:.3f} m/s), {} robot model",
                              scenario.name, to_string(scenario.planner.method), scenario.planner.speed_set,
                              planner.speed_set().speed(), to_string(model.kind));
  picture.world = world.get();
  picture.run = &run;
  picture.start = scenario.start;
  picture.destination = scenario.destination;
  picture.arrival_tolerance = scenario.planner.arrival_tolerance;
  out.add("simulation.png", plot::draw_simulation(picture, plot::ImageFormat::png));
  out.add("simulation.svg", plot::draw_simulation(picture, plot::ImageFormat::svg));
  out.commit();

  print_line(context.err,
             fmt::format("tentacles simulate: {}: {}", to_string(run.plan.status), run.plan.message));
  print_line(
      context.err,
      fmt::format("tentacles simulate: biggest deviation {:.4g} m (rms {:.4g} m), cross-track {:.4g} m{}",
                  run.deviation.max_time_aligned, run.deviation.rms_time_aligned,
                  run.deviation.max_cross_track,
                  run.collision ? fmt::format(", warning: the true path collides at t = {:.2f} s ({})",
                                              run.collision->time, to_string(run.collision->reason))
                                : std::string(", the true path is collision-free")));
  print_line(context.err, "tentacles simulate: wrote " + out.path_of("run.json").string() +
                              ", simulation.png and simulation.svg");
  context.exit_code = run.plan.status == PlanStatus::arrived && run.collision
                          ? kExitTruePathCollided
                          : exit_code_for(run.plan.status);
}

}  // namespace

void add_simulate_command(CLI::App& app, Context& context) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd =
      app.add_subcommand("simulate", "Plan once, drive the chain without re-planning, measure the deviation");
  cmd->add_option("--scenario", o->scenario, "Scenario YAML file")->required();
  cmd->add_option("--method", o->method, "Override the scenario's method")
      ->check(CLI::IsMember({"modified", "classic"}));
  cmd->add_option("--speed-set,-k", o->speed_set, "Override the scenario's speed set (0..15)")
      ->transform(whole_number("--speed-set"));
  cmd->add_option("--seed", o->seed, "Override the random map's seed")->transform(seed_number("--seed"));
  cmd->add_flag("--no-quantize", o->no_quantize,
                "Keep the pattern's lengths instead of rounding them to whole control periods");
  add_model_options(*cmd, o->model);
  add_loop_options(*cmd, o->loop);
  cmd->add_option("--out", o->out,
                  "Output directory (created if missing); run.json, simulation.png and "
                  "simulation.svg are written all together or not at all")
      ->required();
  cmd->callback([o, &context] { run_simulate(*o, context); });
}

}  // namespace tentacles::cli
