#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "loop_options.hpp"
#include "model_options.hpp"
#include "tentacles/io/loop_io.hpp"
#include "tentacles/io/run_io.hpp"
#include "tentacles/plot/loop_plot.hpp"
#include "tentacles/plot/plan_plot.hpp"
#include "tentacles/plot/simulation_plot.hpp"
#include "thesis_experiments.hpp"
#include "work_bounds.hpp"

namespace tentacles::cli {

namespace {

struct DemoOptions {
  std::string out = "demo-out";
  std::uint64_t seed = 22;
  std::vector<int> speed_sets = {0, 4, 8};
  LoopOptions loop;
};

// --loop receding or replan-on-deviation: each set and method driven in that loop by both robot models, on
// the same map as the open-loop demo; the same files, with the loop's metrics.
void run_demo_in_loop(const DemoOptions& o, const LoopParams& loop, const std::shared_ptr<const World>& world,
                      const MotionState& start, Vec2 destination, io::OutputSet& out, Context& context) {
  const auto map = std::make_shared<const CollisionMap>(world);
  const Robot robot = norma();
  const DemoModels models(o.seed);
  const RobotModelParams &thesis_model = models.thesis, &realistic = models.realistic;
  nlohmann::json json_rows = nlohmann::json::array();
  std::string table =
      "| set | method | thesis model: outcome | re-plans | for deviation | biggest path error [m] | "
      "collided | realistic model: outcome | re-plans | for deviation | biggest path error [m] | collided "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto error_text = [](const LoopRun& run) {
    return run.max_deviation ? fmt::format("{:.3g}", *run.max_deviation) : std::string("-");
  };
  for (int k : o.speed_sets)
    for (Method method : {Method::modified, Method::classic}) {
      const PlannerConfig config = demo_planner_config(PlannerConfig{}, k, method, loop);
      const Planner planner(map, robot, config);
      const LoopRun ideal = run_loop(planner, planner.checker(), start, destination, thesis_model, loop);
      const LoopRun real = run_loop(planner, planner.checker(), start, destination, realistic, loop);
      const std::string stem = fmt::format("set{}-{}", k, to_string(method));
      plot::LoopPicture picture;
      picture.world = world.get();
      picture.start = start;
      picture.destination = destination;
      picture.arrival_tolerance = config.arrival_tolerance;
      picture.title =
          fmt::format("{} tentacles, speed set {} (v = {:.3f} m/s), --loop {}, thesis robot model",
                      to_string(method), k, planner.speed_set().speed(), loop_option_name(loop.mode));
      picture.run = &ideal;
      out.add(stem + ".png", plot::draw_loop_run(picture, plot::ImageFormat::png));
      out.add(stem + ".svg", plot::draw_loop_run(picture, plot::ImageFormat::svg));
      picture.title = fmt::format("{} tentacles, speed set {}, --loop {}, realistic robot model",
                                  to_string(method), k, loop_option_name(loop.mode));
      picture.run = &real;
      out.add(stem + "-realistic.png", plot::draw_loop_run(picture, plot::ImageFormat::png));
      out.add(stem + ".json",
              json_text(io::loop_run_to_json(ideal, planner, start, destination, thesis_model, loop)) + "\n");
      json_rows.push_back({{"speed_set", k},
                           {"speed", planner.speed_set().speed()},
                           {"method", std::string(to_string(method))},
                           {"thesis_model", io::loop_metrics_to_json(ideal)},
                           {"realistic_model", io::loop_metrics_to_json(real)}});
      table += fmt::format(
          "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", k, to_string(method),
          to_string(ideal.outcome), ideal.replans.size(), ideal.replans_for(ReplanReason::deviation),
          error_text(ideal), ideal.collision ? "yes" : "no", to_string(real.outcome), real.replans.size(),
          real.replans_for(ReplanReason::deviation), error_text(real), real.collision ? "yes" : "no");
      context.out << fmt::format(
          "demo: set {} {:8}: thesis model {}, {} re-plans; realistic model {}, {} re-plans\n", k,
          to_string(method), to_string(ideal.outcome), ideal.replans.size(), to_string(real.outcome),
          real.replans.size());
    }
  out.add(
      "summary.md",
      fmt::format("# Modified against classic tentacles, --loop {}\n\nOne random map (seed {}), start (20, "
                  "25), destination (65, 55), Norma, α = {} rad/s², {} Hz; the thesis's robot model and the "
                  "realistic one (seeded). The path error is the distance from the robot to the chain in "
                  "force at its progress along it.\n\n{}",
                  loop_option_name(loop.mode), o.seed, robot.rotational_acceleration,
                  loop.closed_loop.control_rate, table));
  out.add("summary.json", json_text(nlohmann::json{{"map_seed", o.seed},
                                                   {"loop", io::loop_params_to_json(loop)},
                                                   {"rows", json_rows}},
                                    1) +
                              "\n");
  out.commit();
  context.out << "\n" << table;
  print_line(context.out,
             fmt::format("demo: figures, runs and the summary are in {}/", out.directory().string()));
  context.exit_code = kExitOk;
}

struct DemoRow {
  int speed_set;
  Method method;
  Run thesis_model;
  Run realistic_model;
};

// The files of one run of the demo, and of the summary.
std::vector<std::string> demo_files(const std::vector<int>& speed_sets) {
  std::vector<std::string> names;
  for (int k : speed_sets)
    for (Method method : {Method::modified, Method::classic})
      for (const char* suffix : {".png", ".svg", "-realistic.png", ".json"})
        names.push_back(fmt::format("set{}-{}{}", k, to_string(method), suffix));
  names.push_back("summary.md");
  names.push_back("summary.json");
  return names;
}

void run_demo(const DemoOptions& o, Context& context) {
  const auto started = std::chrono::steady_clock::now();
  PlannerConfig base;
  base.candidate_checks = CandidateChecks::all;  // the pictures show every candidate
  check_speed_sets(base.pattern, o.speed_sets);
  // The thesis's chair's controller.
  const LoopParams loop = loop_params(o.loop, kDefaultControlRate);
  io::OutputSet out = output_directory(o.out, demo_files(o.speed_sets));
  if (context.check_only()) return;

  const DemoSetting setting = demo_setting(o.seed);
  const MotionState& start = setting.start;
  const Vec2 destination = setting.destination;
  const auto& world = setting.world;
  if (loop.mode != LoopMode::open) return run_demo_in_loop(o, loop, world, start, destination, out, context);
  const auto map = std::make_shared<const CollisionMap>(world);
  // The thesis's simulated chair: its sets 4 and 8 (2.2 and 4.9 m/s) are beyond a real C300's top speed.
  const Robot robot = simulated_norma();
  context.out << fmt::format(
      "demo: map seed {}, 100 x 100 m at 50 cells/m, {} obstacles, simulated Norma (no top speed), start "
      "(20, 25), "
      "destination (65, 55)\n",
      o.seed, world->obstacles.size());

  const DemoModels models(o.seed);
  const RobotModelParams &thesis_model = models.thesis, &realistic = models.realistic;

  std::vector<DemoRow> rows;
  nlohmann::json json_rows = nlohmann::json::array();
  for (int k : o.speed_sets)
    for (Method method : {Method::modified, Method::classic}) {
      const PlannerConfig config = demo_planner_config(base, k, method, loop);
      const Planner planner(map, robot, config);
      const ExecutionParams execution = demo_execution(planner, setting, loop);
      DemoRow row{k, method, drive_demo_open_loop(planner, setting, thesis_model, loop),
                  drive_demo_open_loop(planner, setting, realistic, loop)};
      const std::string stem = fmt::format("set{}-{}", k, to_string(method));
      plot::SimulationPicture picture;
      picture.title = fmt::format(
          "{} tentacles, speed set {} (v = {:.3f} m/s): planned once, driven by the thesis's "
          "robot model",
          to_string(method), k, planner.speed_set().speed());
      picture.world = world.get();
      picture.run = &row.thesis_model;
      picture.start = start;
      picture.destination = destination;
      picture.arrival_tolerance = config.arrival_tolerance;
      out.add(stem + ".png", plot::draw_simulation(picture, plot::ImageFormat::png));
      out.add(stem + ".svg", plot::draw_simulation(picture, plot::ImageFormat::svg));
      picture.title = fmt::format(
          "{} tentacles, speed set {}: driven by the realistic model (latency 0.05 s, lag 0.1 s, "
          "noise 0.005 m/s)",
          to_string(method), k);
      picture.run = &row.realistic_model;
      out.add(stem + "-realistic.png", plot::draw_simulation(picture, plot::ImageFormat::png));
      const auto& d = row.thesis_model.deviation;
      context.out << fmt::format(
          "demo: set {} {:8}: {}, {} tentacles, biggest deviation {:.3g} m ({:.3g} m realistic)\n", k,
          to_string(method), to_string(row.thesis_model.plan.status), row.thesis_model.plan.segments.size(),
          d.max_time_aligned, row.realistic_model.deviation.max_time_aligned);
      auto run_json = io::run_to_json(row.thesis_model, planner, start, destination, thesis_model, execution);
      out.add(stem + ".json", json_text(run_json) + "\n");
      const auto thesis = thesis_demo_deviation(k, method);
      json_rows.push_back({{"speed_set", k},
                           {"speed", planner.speed_set().speed()},
                           {"method", std::string(to_string(method))},
                           {"status", std::string(to_string(row.thesis_model.plan.status))},
                           {"max_deviation", d.max_time_aligned},
                           {"rms_deviation", d.rms_time_aligned},
                           {"max_cross_track", d.max_cross_track},
                           {"collided", row.thesis_model.collision.has_value()},
                           {"realistic_max_deviation", row.realistic_model.deviation.max_time_aligned},
                           {"realistic_collided", row.realistic_model.collision.has_value()},
                           {"thesis_max_deviation", thesis.value_or("")}});
      rows.push_back(std::move(row));
    }

  std::string table =
      "| set | method | status | biggest deviation [m] | rms [m] | cross-track [m] | collided | realistic "
      "model: "
      "biggest deviation [m] | collided | thesis [m] |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : json_rows)
    table += fmt::format(
        "| {} | {} | {} | {:.3g} | {:.3g} | {:.3g} | {} | {:.3g} | {} | {} |\n", r["speed_set"].get<int>(),
        r["method"].get<std::string>(), r["status"].get<std::string>(), r["max_deviation"].get<double>(),
        r["rms_deviation"].get<double>(), r["max_cross_track"].get<double>(),
        r["collided"].get<bool>() ? "yes" : "no", r["realistic_max_deviation"].get<double>(),
        r["realistic_collided"].get<bool>() ? "yes" : "no", r["thesis_max_deviation"].get<std::string>());
  const std::string markdown = fmt::format(
      "# Modified against classic tentacles (thesis ch. 6)\n\nOne random map (seed {}), start (20, 25), "
      "destination (65, 55), Norma, α = {} rad/s², {} Hz. Each chain is planned once and driven without "
      "re-planning; the biggest deviation is the largest distance between the planned and the true "
      "position at the same time. The thesis's robot model slews the yaw rate at α; the realistic one "
      "adds 0.05 s latency, a 0.1 s motor lag, a 1 m/s² wheel acceleration limit and 0.005 m/s wheel "
      "speed noise (seeded). Open loop, those errors are never corrected, so they grow with the path.\n\n{}",
      o.seed, robot.rotational_acceleration, loop.closed_loop.control_rate, table);
  out.add("summary.md", markdown);
  nlohmann::json summary = {{"map_seed", o.seed}, {"rows", json_rows}};
  out.add("summary.json", json_text(summary, 1) + "\n");
  out.commit();
  context.out << "\n" << table;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  context.out << "\n";
  print_line(context.out,
             fmt::format("demo: done in {:.1f} s. Figures (set<K>-<method>.png/.svg: map, paths, X(t), "
                         "Y(t)), runs (.json) and the summary (summary.md, summary.json) are in {}/",
                         seconds, out.directory().string()));
  context.exit_code = kExitOk;
}

}  // namespace

void add_demo_command(CLI::App& app, Context& context) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd =
      app.add_subcommand("demo",
                         "The thesis's chapter 6 experiment on a built-in map: both methods, sets "
                         "0, 4 and 8, planned once and driven");
  cmd->add_option("--out", o->out,
                  "Output directory (created if missing); its files are written all together or not at all")
      ->capture_default_str();
  add_seed_option(*cmd, o->seed, "Seed of the random map");
  add_speed_sets_option(*cmd, o->speed_sets);
  add_loop_options(*cmd, o->loop);
  cmd->callback([o, &context] { run_demo(*o, context); });
}

}  // namespace tentacles::cli
