#include <fmt/format.h>

#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "crowd_options.hpp"
#include "exit_codes.hpp"
#include "loop_options.hpp"
#include "model_options.hpp"
#include "planning_options.hpp"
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
  ModelOptions model;
  std::string out;
  // Shared with plan (planning_options.hpp), so that both plan the same chain.
  bool no_quantize = false;
  bool control_rate_given = false;  // --control-rate on the command line, not its default
  bool no_figures = false;
  LoopOptions loop;
  CrowdOptions crowd;  // issue 14 point 2, with --loop receding
};

void add_simulation_figures(const io::Scenario& scenario, const World& world, const Planner& planner,
                            const Run& run, const RobotModelParams& model, io::OutputSet& out) {
  plot::SimulationPicture picture;
  picture.title = fmt::format("{}: {} tentacles, speed set {} (v = {:.3f} m/s), {} robot model",
                              scenario.name, to_string(scenario.planner.method), scenario.planner.speed_set,
                              planner.speed_set().speed(), to_string(model.kind));
  show_scenario(picture, scenario, world);
  picture.run = &run;
  out.add("simulation.png", plot::draw_simulation(picture, plot::ImageFormat::png));
  out.add("simulation.svg", plot::draw_simulation(picture, plot::ImageFormat::svg));
}

// --loop receding or replan-on-deviation: the session's loop instead of the open-loop drive.
void simulate_in_loop(const io::Scenario& scenario, const std::shared_ptr<const World>& world,
                      const RobotModelParams& model, LoopParams loop, const Quantisation& quantisation,
                      bool figures, io::OutputSet& out, Context& context,
                      const std::optional<CrowdLoopParams>& crowd) {
  const Planner planner(std::make_shared<const CollisionMap>(world), scenario.robot, scenario.planner);
  check_scenario_start(planner, scenario);
  loop.closed_loop.crowd = crowd;
  const LoopRun run = run_loop(planner, planner.checker(), scenario.start, scenario.destination, model, loop);
  nlohmann::json json = io::loop_run_to_json(run, planner, scenario.start, scenario.destination, model, loop);
  json["quantisation"] = quantisation_json(quantisation);
  out.add("run.json", json_text(json, 1) + "\n");
  if (figures) {
    plot::LoopPicture picture;
    picture.title =
        fmt::format("{}: {} tentacles, speed set {} (v = {:.3f} m/s), {} robot model, --loop {}",
                    scenario.name, to_string(scenario.planner.method), scenario.planner.speed_set,
                    planner.speed_set().speed(), to_string(model.kind), loop_option_name(loop.mode));
    picture.world = world.get();
    picture.run = &run;
    picture.start = scenario.start;
    picture.destination = scenario.destination;
    picture.arrival_tolerance = scenario.planner.arrival_tolerance;
    out.add("simulation.png", plot::draw_loop_run(picture, plot::ImageFormat::png));
    out.add("simulation.svg", plot::draw_loop_run(picture, plot::ImageFormat::svg));
  }
  out.commit();
  print_line(context.err, fmt::format("tentacles simulate: --loop {}: {}{}", loop_option_name(loop.mode),
                                      to_string(run.outcome), run.message.empty() ? "" : ": " + run.message));
  print_line(
      context.err,
      fmt::format("tentacles simulate: {} re-plans ({} for deviation) over {:.2f} m in {:.1f} s{}{}",
                  run.replans.size(), run.replans_for(ReplanReason::deviation), run.driven_length, run.time,
                  run.max_deviation ? fmt::format(", biggest path error {:.4g} m", *run.max_deviation)
                                    : std::string(),
                  run.collision ? fmt::format(", warning: the footprint collides{} at t = {:.2f} s ({})",
                                              run.crowd ? " while the chair moves" : "", run.collision->time,
                                              to_string(run.collision->reason))
                                : std::string(run.crowd ? ", no collision while the chair moves"
                                                        : ", the footprint is collision-free")));
  // Issue 14 point 2: a collision counts only while the chair moves; a contact at rest is said apart.
  if (run.crowd)
    print_line(context.err,
               fmt::format("tentacles simulate: {} people, {} unmapped obstacles, {} scans; {}",
                           loop.closed_loop.crowd->crowd.people.size(),
                           loop.closed_loop.crowd->crowd.unmapped.size(), run.scans,
                           run.rest_contact ? fmt::format("a contact at rest at t = {:.2f} s (not counted as "
                                                          "a collision: the chair stood still)",
                                                          run.rest_contact->time)
                                            : std::string("no contact at rest")));
  print_line(context.err, "tentacles simulate: wrote " + out.path_of("run.json").string() +
                              (figures ? ", simulation.png and simulation.svg" : ""));
  context.exit_code = exit_code_for(run);
}

void run_simulate(const SimulateOptions& o, Context& context) {
  io::Scenario scenario = io::read_scenario(o.scenario);
  // Issue 14 point 2: with a crowd, --seed seeds it (and the random map, when the scenario has one).
  const bool crowd_wanted = o.crowd.wanted();
  if (const char* option = o.crowd.needs_crowd())
    throw UsageError(std::string(option) + " needs --people or --unmapped");
  const std::optional<std::uint64_t> map_seed =
      crowd_wanted && scenario.map.source != io::MapSpec::Source::random ? std::nullopt : o.seed;
  apply_overrides(scenario, o.method, o.speed_set, map_seed);
  const RobotModelParams model = robot_model(o.model);
  // Whole control periods per tentacle, so that the controller's ticks can drive each one exactly (spec §8);
  // the ticks at the rate that the lengths were rounded to.
  const Quantisation quantisation = choose_quantisation(
      scenario, o.no_quantize, o.control_rate_given ? std::optional(o.model.control_rate) : std::nullopt);
  apply_quantisation(quantisation, scenario.planner);
  check_plan_points(scenario.planner, std::min(kRunPlanSpacing, kDrawnPathSpacing), "");
  const std::vector<std::string> names =
      output_names({"run.json"}, {"simulation.png", "simulation.svg"}, o.no_figures);
  io::OutputSet out = output_directory(o.out, names);
  const auto world = io::build_world(scenario);
  const ExecutionParams execution = execution_params(
      quantisation.control_rate, SpeedSet(scenario.planner.pattern, scenario.planner.speed_set).speed(),
      world->grid.resolution(), scenario.path.string() + ": map resolution");
  check_run_size(scenario.planner, execution);
  const LoopParams loop = loop_params(o.loop, execution.control_rate);
  if (crowd_wanted && loop.mode != LoopMode::receding)
    throw UsageError(std::string(o.crowd.people ? "--people" : "--unmapped") + " needs --loop receding");
  std::optional<CrowdLoopParams> crowd;
  if (crowd_wanted) {
    const auto map = std::make_shared<const CollisionMap>(world);
    crowd = crowd_loop_params(o.crowd, *map,
                              crowd_route(map, scenario.robot, {scenario.start.pose.x, scenario.start.pose.y},
                                          scenario.destination),
                              o.seed.value_or(1), scenario.robot);
  }
  if (context.check_only()) return;
  if (loop.mode != LoopMode::open)
    return simulate_in_loop(scenario, world, model, loop, quantisation, !o.no_figures, out, context, crowd);

  scenario.planner.candidate_checks = CandidateChecks::all;  // the picture and the JSON show every candidate
  const Planner planner(std::make_shared<const CollisionMap>(world), scenario.robot, scenario.planner);
  check_scenario_start(planner, scenario);
  const Run run = plan_and_drive(planner, scenario.start, scenario.destination, model, execution);

  nlohmann::json json = io::run_to_json(run, planner, scenario.start, scenario.destination, model, execution);
  json["quantisation"] = quantisation_json(quantisation);
  out.add("run.json", json_text(json, 1) + "\n");
  if (!o.no_figures) add_simulation_figures(scenario, *world, planner, run, model, out);
  out.commit();

  print_line(context.err, fmt::format("tentacles simulate: {}: {}; {}", to_string(run.plan.status),
                                      run.plan.message, quantisation_text(quantisation)));
  print_line(
      context.err,
      fmt::format("tentacles simulate: biggest deviation {:.4g} m (rms {:.4g} m), cross-track {:.4g} m{}",
                  run.deviation.max_time_aligned, run.deviation.rms_time_aligned,
                  run.deviation.max_cross_track,
                  run.collision ? fmt::format(", warning: the true path collides at t = {:.2f} s ({})",
                                              run.collision->time, to_string(run.collision->reason))
                                : std::string(", the true path is collision-free")));
  print_line(context.err, "tentacles simulate: wrote " + out.directory().string() + "/" + names_text(names));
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
      ->check(CLI::IsMember({"modified", "classic", "dwa"}));
  cmd->add_option("--speed-set,-k", o->speed_set, "Override the scenario's speed set (0..15)")
      ->transform(whole_number("--speed-set"));
  cmd->add_option("--seed", o->seed, "Override the random map's seed")->transform(seed_number("--seed"));
  add_model_options(*cmd, o->model);
  add_loop_options(*cmd, o->loop);
  add_crowd_options(*cmd, o->crowd);
  cmd->add_option("--out", o->out,
                  "Output directory (created if missing); run.json, simulation.png and "
                  "simulation.svg are written all together or not at all")
      ->required();
  // The options that plan shares (planning_options.hpp); --control-rate is a model option, whose default the
  // scenario may set.
  cmd->get_option("--control-rate")
      ->description(
          fmt::format("Commands per second, and the rate whose periods tentacle lengths are rounded "
                      "to [Hz] (default: the scenario's planner.control_period, else {:g} Hz)",
                      kDefaultControlRate))
      ->default_str("");
  add_no_quantize_option(*cmd, o->no_quantize);
  add_no_figures_option(*cmd, o->no_figures);
  cmd->callback([o, cmd, &context] {
    o->control_rate_given = cmd->count("--control-rate") > 0;
    run_simulate(*o, context);
  });
}

}  // namespace tentacles::cli
