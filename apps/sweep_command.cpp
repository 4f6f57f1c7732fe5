#include <fmt/format.h>

#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "loop_options.hpp"
#include "model_options.hpp"
#include "planning_options.hpp"
#include "progress.hpp"
#include "tentacles/io/loop_io.hpp"
#include "tentacles/io/run_io.hpp"
#include "tentacles/plot/loop_plot.hpp"
#include "tentacles/plot/simulation_plot.hpp"
#include "work_bounds.hpp"

namespace tentacles::cli {

namespace {

// Map resolution [m/cell]: a 100 x 100 m map of 10^4 to 10^8 cells, one per worker at a time.
constexpr Range kResolution{0.01, 1.0, false, false, "m/cell"};
constexpr int kMaxMaps = 100000;

struct SweepOptions {
  int maps = 100;
  std::uint64_t seed = 1;
  std::vector<int> speed_sets = {0, 4, 8};
  int jobs = 0;
  // The thesis's simulated chair by default: the default sets 4 and 8 are beyond Norma's top speed.
  std::string robot = "simulated-norma";
  double resolution = 0.02;
  ModelOptions model;
  std::string out;
  bool no_figures = false;
  LoopOptions loop;
};

void add_sweep_figures(int maps, const std::vector<SweepSummary>& summary, io::OutputSet& out) {
  std::vector<plot::DeviationBox> boxes;
  for (const auto& s : summary) boxes.push_back({s.speed_set, s.method, s.deviation});
  const std::string title =
      fmt::format("Modified against classic: {} random maps, planned once, driven open loop", maps);
  out.add("sweep.png", plot::draw_sweep(title, boxes, plot::ImageFormat::png));
  out.add("sweep.svg", plot::draw_sweep(title, boxes, plot::ImageFormat::svg));
}

// What summary.json says of the sweep in every mode, before its summary.
nlohmann::json summary_header(const SweepOptions& o, const SweepParams& params, double seconds) {
  return {{"maps", o.maps},
          {"seed", o.seed},
          {"speed_sets", o.speed_sets},
          {"robot", params.robot.name},
          {"resolution", o.resolution},
          {"robot_model", io::robot_model_to_json(params.robot, params.model)},
          {"jobs", params.jobs},
          {"seconds", seconds}};
}

// The files of a sweep in a loop mode (receding, replan-on-deviation): the loop's columns, summary and
// figure.
void write_loop_sweep(const SweepOptions& o, const SweepParams& params, const std::vector<SweepRow>& rows,
                      double seconds, const std::vector<std::string>& names, io::OutputSet& out,
                      Context& context) {
  const auto summary = summarize_loop(rows, o.speed_sets);
  out.add("sweep.csv", io::loop_sweep_to_csv(rows));
  nlohmann::json json = summary_header(o, params, seconds);
  json["loop"] = io::loop_params_to_json(params.loop);
  json["summary"] = io::loop_summary_to_json(summary);
  out.add("summary.json", json_text(json, 1) + "\n");
  const std::string table = io::loop_summary_to_markdown(summary, params.loop.mode);
  const bool deviation = params.loop.mode == LoopMode::replan_on_deviation;
  const std::string loop_text =
      deviation
          ? fmt::format(
                "re-planned from the measured state when it strays more than D = {} m from the "
                "chain or the chain ends short",
                params.loop.replan_deviation)
          : fmt::format("receding horizon, a planning step at {} Hz",
                        params.loop.closed_loop.control_rate / params.loop.closed_loop.ticks_per_replan);
  out.add("summary.md",
          fmt::format("# Sweep: {} random maps, seed {}, {} robot, {} model, --loop {}\n\nEach "
                      "run {}; the footprint is checked along the true path without gaps.\n\n{}\n"
                      "Took {:.1f} s on {} threads.\n",
                      o.maps, o.seed, params.robot.name, to_string(params.model.kind),
                      loop_option_name(params.loop.mode), loop_text, table, seconds, params.jobs));
  std::vector<plot::ReplanBar> bars;
  for (const auto& s : summary)
    bars.push_back({s.speed_set, s.method, deviation ? s.deviation_replans_per_100m : s.replans_per_100m,
                    s.arrived, s.collided});
  const std::string title =
      fmt::format("Modified against classic: {} random maps, {} robot model, --loop {}", o.maps,
                  to_string(params.model.kind), loop_option_name(params.loop.mode));
  const std::string label = deviation ? fmt::format("re-plans for deviation (D = {} m) per 100 m driven",
                                                    params.loop.replan_deviation)
                                      : "planning steps per 100 m driven";
  if (!o.no_figures) {
    out.add("sweep.png", plot::draw_replanning_sweep(title, label, bars, plot::ImageFormat::png));
    out.add("sweep.svg", plot::draw_replanning_sweep(title, label, bars, plot::ImageFormat::svg));
  }
  out.commit();
  context.out << table;
  print_line(context.out,
             fmt::format("sweep: {} runs in {:.1f} s on {} threads; wrote {} in {}/", rows.size(), seconds,
                         params.jobs, names_text(names), out.directory().string()));
  context.exit_code = kExitOk;
}

void run_sweep_command(const SweepOptions& o, Context& context) {
  SweepParams params;
  params.maps = o.maps;
  params.seed = o.seed;
  params.speed_sets = o.speed_sets;
  check_speed_sets(params.planner.pattern, o.speed_sets);
  const double runs = 2.0 * o.maps * static_cast<double>(o.speed_sets.size());
  if (runs > kMaxSweepRuns)
    throw UsageError(
        fmt::format("--maps = {}: must be <= {} with {} speed sets: {} maps x {} sets x 2 methods "
                    "make {} runs, more than {}",
                    o.maps, static_cast<long long>(kMaxSweepRuns / (2.0 * o.speed_sets.size())),
                    o.speed_sets.size(), o.maps, o.speed_sets.size(), runs, kMaxSweepRuns));
  params.jobs = worker_threads(o.jobs);
  params.robot = o.robot == "point" ? point_robot() : o.robot == "norma" ? norma() : simulated_norma();
  params.map.resolution = o.resolution;
  params.planner.control_period = 1.0 / o.model.control_rate;
  naming_options({{"control_period", "--control-rate"}}, [&] { validate(params.planner); });
  params.model = robot_model(o.model);
  double fastest = 0.0;
  for (int k : o.speed_sets) fastest = std::max(fastest, SpeedSet(params.planner.pattern, k).speed());
  naming_options({{"resolution", "--resolution"}}, [&] { validate(params.map); });
  params.execution = execution_params(o.model.control_rate, fastest, o.resolution, "--resolution");
  for (int k : o.speed_sets) {
    PlannerConfig config = params.planner;
    config.speed_set = k;
    check_run_size(config, params.execution);
  }
  params.loop = loop_params(o.loop, o.model.control_rate);
  const std::vector<std::string> names =
      output_names({"sweep.csv", "summary.json", "summary.md"}, {"sweep.png", "sweep.svg"}, o.no_figures);
  io::OutputSet out = output_directory(o.out, names);
  if (context.check_only()) return;

  ProgressLine progress(context.err, "sweep", "maps", o.maps);
  // Ctrl-C ends the tool at once, with nothing written (main.cpp).
  const std::vector<SweepRow> rows = run_sweep(params, std::ref(progress));
  const double seconds = progress.finish();
  if (params.loop.mode != LoopMode::open)
    return write_loop_sweep(o, params, rows, seconds, names, out, context);

  const auto summary = summarize(rows, o.speed_sets);
  out.add("sweep.csv", io::sweep_to_csv(rows));
  nlohmann::json json = summary_header(o, params, seconds);
  json["summary"] = io::summary_to_json(summary);
  out.add("summary.json", json_text(json, 1) + "\n");
  const std::string table = io::summary_to_markdown(summary);
  out.add("summary.md",
          fmt::format(
              "# Sweep: {} random maps, seed {}, {} robot, {} model\n\n{}\nTook {:.1f} s on {} threads.\n",
              o.maps, o.seed, params.robot.name, to_string(params.model.kind), table, seconds, params.jobs));
  if (!o.no_figures) add_sweep_figures(o.maps, summary, out);
  out.commit();
  context.out << table;
  print_line(context.out,
             fmt::format("sweep: {} runs in {:.1f} s on {} threads; wrote {} in {}/", rows.size(), seconds,
                         params.jobs, names_text(names), out.directory().string()));
  context.exit_code = kExitOk;
}

}  // namespace

void add_sweep_command(CLI::App& app, Context& context) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "Monte-Carlo over random maps: both methods, each planned once and driven");
  cmd->add_option("--maps", o->maps, "Number of random maps")
      ->transform(whole_number_in("--maps", 1, kMaxMaps))
      ->capture_default_str();
  add_seed_option(*cmd, o->seed, "Seed of the sweep");
  add_speed_sets_option(*cmd, o->speed_sets);
  add_jobs_option(*cmd, o->jobs);
  cmd->add_option("--robot", o->robot,
                  "Robot: simulated-norma (the thesis's simulated chair, no top speed), norma (the C300, "
                  "sets 0-3), point")
      ->check(CLI::IsMember({"simulated-norma", "norma", "point"}))
      ->capture_default_str();
  cmd->add_option("--resolution", o->resolution, "Map resolution [m/cell]")
      ->transform(number_in("--resolution", kResolution))
      ->capture_default_str();
  add_model_options(*cmd, o->model);
  add_loop_options(*cmd, o->loop);
  cmd->add_option("--out", o->out,
                  "Output directory (created if missing); its files are written all together or not at all")
      ->required();
  add_no_figures_option(*cmd, o->no_figures);
  cmd->callback([o, &context] { run_sweep_command(*o, context); });
}

}  // namespace tentacles::cli
