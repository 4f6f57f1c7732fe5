#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "tentacles/io/files.hpp"
#include "tentacles/io/plan_io.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/plot/plan_plot.hpp"

namespace tentacles::cli {

namespace {

struct PlanOptions {
  std::string scenario;
  std::optional<std::string> method;
  std::optional<int> speed_set;
  std::optional<std::uint64_t> seed;
  std::optional<int> max_iterations;
  std::string check = "fast";
  double spacing = 0.02;
  std::string out;
};

void run_plan(const PlanOptions& o, int& exit_code) {
  io::Scenario scenario = io::read_scenario(o.scenario);
  apply_overrides(scenario, o.method, o.speed_set, o.seed);
  if (o.max_iterations) {
    if (*o.max_iterations < 1)
      throw UsageError(fmt::format("--max-iterations = {}: must be >= 1", *o.max_iterations));
    scenario.planner.max_iterations = *o.max_iterations;
  }
  scenario.planner.check_mode = o.check == "reference" ? CheckMode::reference : CheckMode::fast;
  if (!(o.spacing > 0.0)) throw UsageError(fmt::format("--spacing = {}: must be > 0", o.spacing));

  const auto world = io::build_world(scenario);
  // Only once the inputs have loaded: a bad map must not leave an empty output directory behind.
  const std::filesystem::path out = prepare_output_directory(o.out);
  const auto map = std::make_shared<const CollisionMap>(world);
  scenario.planner.candidate_checks = CandidateChecks::all;  // the picture and the JSON show every candidate
  const Planner planner(map, scenario.robot, scenario.planner);
  const PlanResult plan = planner.plan(scenario.start, scenario.destination);

  const auto json = io::plan_to_json(plan, planner, scenario.start, scenario.destination, o.spacing);
  io::write_file_atomically(out / "plan.json", json.dump(1) + "\n");
  plot::PlanPicture picture;
  picture.title = fmt::format("{}: {} tentacles, speed set {} (v = {:.3f} m/s)", scenario.name,
                              to_string(scenario.planner.method), scenario.planner.speed_set,
                              planner.speed_set().speed());
  picture.subtitle = fmt::format("{} · {}", to_string(plan.status), plan.message);
  picture.world = world.get();
  picture.plan = &plan;
  picture.start = scenario.start;
  picture.destination = scenario.destination;
  picture.arrival_tolerance = scenario.planner.arrival_tolerance;
  plot::draw_plan(picture, out / "plan.png", plot::ImageFormat::png);
  plot::draw_plan(picture, out / "plan.svg", plot::ImageFormat::svg);

  if (plan.status == PlanStatus::arrived) {
    std::cerr << "tentacles plan: " << plan.message << "\n";
  } else {
    std::cerr << "tentacles plan: warning: " << to_string(plan.status) << ": " << plan.message << "\n";
  }
  std::cerr << "tentacles plan: wrote " << (out / "plan.json").string() << ", plan.png and plan.svg\n";
  exit_code = exit_code_for(plan.status);
}

}  // namespace

void add_plan_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd =
      app.add_subcommand("plan", "Plan a chain of tentacles from a scenario file (thesis Fig. 5.6)");
  cmd->add_option("--scenario", o->scenario, "Scenario YAML file")->required();
  cmd->add_option("--method", o->method, "Override the scenario's method")
      ->check(CLI::IsMember({"modified", "classic"}));
  cmd->add_option("--speed-set,-k", o->speed_set, "Override the scenario's speed set (0..15)");
  cmd->add_option("--seed", o->seed, "Override the random map's seed");
  cmd->add_option("--max-iterations", o->max_iterations, "Override the iteration cap");
  cmd->add_option("--check", o->check, "Collision check: fast (distance field) or reference (every sample)")
      ->check(CLI::IsMember({"fast", "reference"}))
      ->capture_default_str();
  cmd->add_option("--spacing", o->spacing, "Distance between output points [m]")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory (created if missing)")->required();
  cmd->callback([o, &exit_code] { run_plan(*o, exit_code); });
}

}  // namespace tentacles::cli
