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
#include "model_options.hpp"
#include "progress.hpp"
#include "tentacles/io/files.hpp"
#include "tentacles/io/run_io.hpp"
#include "tentacles/plot/simulation_plot.hpp"

namespace tentacles::cli {

namespace {

struct SweepOptions {
  int maps = 100;
  std::uint64_t seed = 1;
  std::vector<int> speed_sets = {0, 4, 8};
  int jobs = 0;
  std::string robot = "norma";
  double resolution = 0.02;
  ModelOptions model;
  std::string out;
};

void run_sweep_command(const SweepOptions& o, int& exit_code) {
  SweepParams params;
  if (o.maps < 1) throw UsageError(fmt::format("--maps = {}: must be >= 1", o.maps));
  params.maps = o.maps;
  params.seed = o.seed;
  params.speed_sets = o.speed_sets;
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  if (o.jobs < 0) throw UsageError(fmt::format("--jobs = {}: must be >= 1, or 0 for one per core", o.jobs));
  params.jobs = o.jobs == 0 ? static_cast<int>(hardware) : o.jobs;
  params.robot = o.robot == "point" ? point_robot() : norma();
  params.map.resolution = o.resolution;
  params.planner.control_period = 1.0 / o.model.control_rate;
  params.model =
      robot_model(o.model, params.robot.track_width, params.planner.pattern.rotational_acceleration);
  double fastest = 0.0;
  for (int k : o.speed_sets) {
    validate_speed_set(params.planner.pattern, k);
    fastest = std::max(fastest, SpeedSet(params.planner.pattern, k).speed());
  }
  validate(params.map);
  params.execution = execution_params(o.model, fastest, o.resolution);
  const std::filesystem::path out = prepare_output_directory(o.out);

  const auto started = std::chrono::steady_clock::now();
  ProgressLine progress("sweep", "maps", o.maps);
  std::vector<SweepRow> rows;
  {
    const InterruptGuard guard;
    rows = run_sweep(params, std::ref(progress), guard.flag());
    progress.finish();
    if (guard.interrupted()) {
      std::cerr << "sweep: interrupted; nothing written\n";
      exit_code = kExitInterrupted;
      return;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const auto summary = io::summarize(rows, o.speed_sets);
  io::write_file_atomically(out / "sweep.csv", io::sweep_to_csv(rows));
  nlohmann::json json = {{"maps", o.maps},
                         {"seed", o.seed},
                         {"speed_sets", o.speed_sets},
                         {"robot", params.robot.name},
                         {"resolution", o.resolution},
                         {"robot_model", io::robot_model_to_json(params.model)},
                         {"jobs", params.jobs},
                         {"seconds", seconds},
                         {"summary", io::summary_to_json(summary)}};
  io::write_file_atomically(out / "summary.json", json.dump(1) + "\n");
  const std::string table = io::summary_to_markdown(summary);
  io::write_file_atomically(
      out / "summary.md",
      fmt::format(
          "# Sweep: {} random maps, seed {}, {} robot, {} model\n\n{}\nTook {:.1f} s on {} threads.\n",
          o.maps, o.seed, params.robot.name, to_string(params.model.kind), table, seconds, params.jobs));
  std::vector<plot::DeviationBox> boxes;
  for (const auto& s : summary) boxes.push_back({s.speed_set, s.method, s.deviation});
  const std::string title =
      fmt::format("Modified against classic: {} random maps, planned once, driven open loop", o.maps);
  plot::draw_sweep(title, boxes, out / "sweep.png", plot::ImageFormat::png);
  plot::draw_sweep(title, boxes, out / "sweep.svg", plot::ImageFormat::svg);
  std::cout << table;
  std::cout << fmt::format(
      "sweep: {} runs in {:.1f} s on {} threads; wrote sweep.csv, summary.json, summary.md, "
      "sweep.png and sweep.svg in {}/\n",
      rows.size(), seconds, params.jobs, out.string());
  exit_code = kExitOk;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "Monte-Carlo over random maps: both methods, each planned once and driven");
  cmd->add_option("--maps", o->maps, "Number of random maps")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the sweep")->capture_default_str();
  cmd->add_option("--speed-sets", o->speed_sets, "Speed sets, comma-separated")->delimiter(',');
  cmd->add_option("--jobs,-j", o->jobs, "Worker threads (0: one per core)")->capture_default_str();
  cmd->add_option("--robot", o->robot, "Robot footprint")
      ->check(CLI::IsMember({"norma", "point"}))
      ->capture_default_str();
  cmd->add_option("--resolution", o->resolution, "Map resolution [m/cell]")
      ->check(finite_number())
      ->capture_default_str();
  add_model_options(*cmd, o->model);
  cmd->add_option("--out", o->out, "Output directory (created if missing)")->required();
  cmd->callback([o, &exit_code] { run_sweep_command(*o, exit_code); });
}

}  // namespace tentacles::cli
