// `tentacles figures`: every figure and table of the thesis's chapters 3-7 that can be computed, each named
// after its number, with an index that says how each was made and what differs from the thesis (issue 15).
// Each is made by the code of the command that shows it (pattern, plan, demo, corridor): the same library
// calls, the settings shared through thesis_experiments.hpp.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "loop_options.hpp"
#include "model_options.hpp"
#include "planning_options.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/plot/loop_plot.hpp"
#include "tentacles/plot/pattern_plot.hpp"
#include "tentacles/plot/plan_plot.hpp"
#include "tentacles/plot/simulation_plot.hpp"
#include "tentacles/speed_set.hpp"
#include "thesis_experiments.hpp"

namespace tentacles::cli {

namespace {

struct FiguresOptions {
  std::string out;
  std::vector<std::string> only;
  std::string scenarios = "scenarios";
  std::string gallery;
};

// What a figure's maker says about it, for the index.
struct Made {
  std::string made_by;  // the command and inputs
  std::string differs;  // what differs from the thesis, and why
};

// The corridor's runs, made once for Table 7.1 and Figs. 7.3-7.4: per method, tests 1-4 open loop on the
// corridor's realistic model (`tentacles corridor`), closed loop (`tentacles corridor --loop receding`), and
// once under the thesis's model.
struct CorridorRuns {
  std::vector<Run> open;
  std::vector<LoopRun> closed;
  Run thesis_model;
};
constexpr int kCorridorTests = 4;

// The expensive inputs that several figures share, each made on first use.
class Inputs {
 public:
  explicit Inputs(std::filesystem::path scenarios) : scenarios_(std::move(scenarios)) {}
  const std::filesystem::path& scenarios() const { return scenarios_; }

  // The demo's chapter 6 setting: its map, prepared once.
  const DemoSetting& demo() {
    if (!demo_) {
      demo_ = demo_setting(kDemoSeed);
      demo_map_ = std::make_shared<const CollisionMap>(demo_->world);
    }
    return *demo_;
  }
  const std::shared_ptr<const CollisionMap>& demo_map() {
    demo();
    return demo_map_;
  }

  // The corridor, as `corridor` runs it.
  const io::Scenario& corridor() {
    if (!corridor_) {
      corridor_ = corridor_scenario((scenarios_ / "corridor.yaml").string());
      corridor_world_ = io::build_world(*corridor_);
      corridor_map_ = std::make_shared<const CollisionMap>(corridor_world_);
    }
    return *corridor_;
  }
  const std::shared_ptr<const World>& corridor_world() {
    corridor();
    return corridor_world_;
  }
  const std::shared_ptr<const CollisionMap>& corridor_map() {
    corridor();
    return corridor_map_;
  }

  std::map<Method, CorridorRuns> corridor_runs;  // made by corridor_runs()

  static constexpr std::uint64_t kDemoSeed = 22;     // `demo`'s default
  static constexpr std::uint64_t kCorridorSeed = 1;  // `corridor`'s default: test N uses seed N

 private:
  std::filesystem::path scenarios_;
  std::optional<DemoSetting> demo_;
  std::shared_ptr<const CollisionMap> demo_map_;
  std::optional<io::Scenario> corridor_;
  std::shared_ptr<const World> corridor_world_;
  std::shared_ptr<const CollisionMap> corridor_map_;
};

// One figure or table: its number, the thesis's caption, its files and its maker.
struct Entry {
  std::string id;       // "fig4_1": the files' stem
  std::string number;   // "Fig. 4.1"
  std::string caption;  // the thesis's
  std::vector<std::string> files;
  std::function<Made(Inputs&, io::OutputSet&)> make;
};

void add_figure(io::OutputSet& out, const std::string& stem,
                const std::function<std::string(plot::ImageFormat)>& draw) {
  out.add(stem + ".png", draw(plot::ImageFormat::png));
  out.add(stem + ".svg", draw(plot::ImageFormat::svg));
}

std::vector<std::string> figure_files(const std::vector<std::string>& stems) {
  std::vector<std::string> files;
  for (const auto& stem : stems) {
    files.push_back(stem + ".png");
    files.push_back(stem + ".svg");
  }
  return files;
}

// Table 3.1: the speed sets. The thesis prints v_k to three decimals; where its value is not the formula's,
// the row says so.
Made make_table3_1(Inputs&, io::OutputSet& out) {
  constexpr double kThesis[16] = {0.250, 0.628, 1.119, 1.663, 2.246, 2.859, 3.467, 4.157,
                                  4.836, 5.532, 6.244, 6.670, 7.710, 8.462, 9.225, 10.0};
  const PatternParams params;
  std::string md =
      "# Table 3.1: speed set number and value\n\nv_k = v_s + q^1.2 (v_e - v_s), q = k/15, v_s = 0.25 m/s, "
      "v_e = "
      "10 m/s (spec §2); the tentacles' base length l_k and seed radius R_k (spec §3).\n\n"
      "| k | q | v_k [m/s] | the thesis's Table 3.1 [m/s] | l_k [m] | R_k [m] |\n|---|---|---|---|---|---|\n";
  std::string csv = "k,q,v_k,thesis_v_k,thesis_misprint,l_k,R_k\n";
  std::vector<int> misprints;
  for (int k = 0; k < 16; ++k) {
    const SpeedSet set(params, k);
    const bool misprint = std::abs(kThesis[k] - set.speed()) > 0.0005;
    if (misprint) misprints.push_back(k);
    md += fmt::format("| {} | {:.4f} | {:.3f} | {:.3f}{} | {:.3f} | {} |\n", k, set.q(), set.speed(),
                      kThesis[k],
                      misprint ? fmt::format(" **(misprint: the formula gives {:.3f})**", set.speed()) : "",
                      set.base_length(),
                      std::isfinite(set.seed_radius()) ? fmt::format("{:.3f}", set.seed_radius())
                                                       : std::string("∞ (every tentacle straight)"));
    csv += fmt::format("{},{:.6f},{:.6f},{:.3f},{},{:.6f},{}\n", k, set.q(), set.speed(), kThesis[k],
                       misprint ? "yes" : "no", set.base_length(),
                       std::isfinite(set.seed_radius()) ? fmt::format("{:.6f}", set.seed_radius()) : "inf");
  }
  std::string listed;
  for (int k : misprints)
    listed += fmt::format("{}k = {} ({:.3f} printed, {:.3f} computed)", listed.empty() ? "" : " and ", k,
                          kThesis[k], SpeedSet(params, k).speed());
  md += fmt::format("\nThe thesis's values that differ from the formula by more than its last digit: {}.\n",
                    listed.empty() ? "none" : listed);
  out.add("table3_1.md", md);
  out.add("table3_1.csv", csv);
  return {
      "`SpeedSet(PatternParams{}, k)` for k = 0..15 (`include/tentacles/speed_set.hpp`), the pattern "
      "command's speed sets",
      fmt::format("The thesis prints only k and v_k; q, l_k and R_k are added. Its misprints, marked: {}. "
                  "R_15 is infinite: at top speed every tentacle is straight.",
                  listed)};
}

Made make_fig4_1(Inputs&, io::OutputSet& out) {
  const PatternParams params;
  plot::YawRatePicture picture;
  picture.title = "Fig. 4.1: steady yaw rate ω_j = v_k / r_j of tentacle j in speed set k";
  picture.subtitle = "speed sets 0 (blue) to 15 (red), zoom β = 1; j < 40 turn left, 40 is straight";
  double set5_peak = 0.0;
  for (int k = 0; k < 16; ++k) {
    const SpeedSet set(params, k);
    plot::YawRateCurve curve;
    if (k % 5 == 0)
      curve.label = fmt::format("set {} ({:.3f} m/s)", k, set.speed());  // the ramp shows the rest
    for (int j = 0; j < set.tentacle_count(); ++j) curve.yaw_rates.push_back(set.yaw_rate(j));
    if (k == 5) set5_peak = std::abs(set.yaw_rate(0));
    picture.curves.push_back(std::move(curve));
  }
  add_figure(out, "fig4_1", [&](plot::ImageFormat f) { return plot::draw_yaw_rates(picture, f); });
  return {
      "`SpeedSet::yaw_rate(j)` for k = 0..15, j = 0..80 (the `yaw_rate` field of `tentacles pattern "
      "--speed-set K`'s JSON)",
      fmt::format("Drawn as one curve per set. Set 5's tightest tentacles turn at {:.4f} rad/s, the "
                  "thesis's \"around 0.2 rad/s\" (§4.2).",
                  set5_peak)};
}

// A pattern as `tentacles pattern` makes it: speed set k from ω0 = the previous tentacle's steady yaw rate.
std::vector<Tentacle> pattern_of(Method method, int k, std::optional<int> previous, double zoom) {
  const PatternParams params;
  MotionState start;
  if (previous) start.yaw_rate = SpeedSet(params, k).yaw_rate(*previous) / zoom;
  return make_pattern(params, Robot{}.rotational_acceleration, method, start, k, zoom);
}

Made make_fig4_2(Inputs&, io::OutputSet& out) {
  plot::PatternPicture picture;
  picture.title = "Fig. 4.2: speed set 0's pattern from tentacle 40 at zoom-in rates β = 1 and 0.5";
  picture.subtitle = "modified tentacles, previous tentacle 40 (ω0 = 0), α = 0.2 rad/s²";
  picture.pattern = pattern_of(Method::modified, 0, 40, 0.5);
  picture.comparison = pattern_of(Method::modified, 0, 40, 1.0);
  picture.pattern_label = "β = 0.5";
  picture.comparison_label = "β = 1";
  picture.highlighted_index = 40;
  picture.crisp = true;  // 162 curves: a PNG a fifth the size
  add_figure(out, "fig4_2", [&](plot::ImageFormat f) { return plot::draw_pattern(picture, f); });
  return {"`tentacles pattern --speed-set 0 --previous 40 --zoom 0.5` and `--zoom 1`, overlaid",
          "Both patterns in one panel: β = 0.5 solid, β = 1 dashed. The thesis does not say which method it "
          "draws; from tentacle 40 (ω0 = 0) the modified pattern is drawn."};
}

Made make_pattern_figure(int figure, int k, io::OutputSet& out) {
  const SpeedSet set(PatternParams{}, k);
  const auto classic = pattern_of(Method::classic, k, std::nullopt, 1.0);
  std::vector<plot::PatternPicture> panels(5);
  panels[0].subtitle = "(a) classic tentacles (driving with tentacles)";
  panels[0].pattern = classic;
  for (int i = 0; i < 2; ++i) {
    const int previous = i == 0 ? 0 : 40;
    const auto modified = pattern_of(Method::modified, k, previous, 1.0);
    auto& alone = panels[1 + i];
    alone.subtitle =
        fmt::format("({}) modified tentacles, previous tentacle {}", i == 0 ? 'b' : 'c', previous);
    alone.pattern = modified;
    alone.highlighted_index = previous;
    auto& compared = panels[3 + i];
    compared.subtitle =
        fmt::format("({}) modified from tentacle {} (solid), classic (dashed)", i == 0 ? 'd' : 'e', previous);
    compared.pattern = modified;
    compared.comparison = classic;
    compared.highlighted_index = previous;
  }
  const std::string title = fmt::format(
      "Fig. 4.{}: classic and modified patterns in speed set {} (v = {:.3f} m/s), α = 0.2 rad/s², "
      "β = 1",
      figure, k, set.speed());
  add_figure(out, fmt::format("fig4_{}", figure),
             [&](plot::ImageFormat f) { return plot::draw_pattern_panels(title, panels, 3, f); });
  return {fmt::format("`tentacles pattern --speed-set {0} --method classic`, `--speed-set {0} --previous 0`, "
                      "`--previous 40`, `--previous 0 --compare` and `--previous 40 --compare`",
                      k),
          "The thesis's (a)-(e) as five panels. Its d) and e) compare each modified pattern with the classic "
          "one; here the classic is dashed under the modified. From tentacle 0 the pattern is asymmetric, "
          "from tentacle 40 symmetric, and tentacle 0 from tentacle 0 coincides with its classic arc, as "
          "the thesis says."};
}

// Figs. 5.1-5.5: the first planning step of a shipped scenario, as `tentacles plan --max-iterations 1`
// plans it.
Made make_selection_figure(Inputs& inputs, io::OutputSet& out, const std::string& id, const std::string& file,
                           const std::string& title, bool final_selection) {
  const auto path = inputs.scenarios() / file;
  io::Scenario scenario = io::read_scenario(path);
  apply_quantisation(choose_quantisation(scenario, false, std::nullopt), scenario.planner);
  scenario.planner.max_iterations = 1;
  scenario.planner.candidate_checks = CandidateChecks::all;  // the picture shows every candidate
  const auto world = io::build_world(scenario);
  const Planner planner(std::make_shared<const CollisionMap>(world), scenario.robot, scenario.planner);
  check_scenario_start(planner, scenario);
  PlanResult plan = planner.plan(scenario.start, scenario.destination);
  if (plan.steps.empty())
    throw std::runtime_error(fmt::format("{}: no planning step: {}", path.string(), plan.message));
  const StepResult& step = plan.steps.front();
  int feasible = 0;
  for (const auto& v : step.verdicts) feasible += v.feasible;
  const int eliminated = static_cast<int>(step.verdicts.size()) - feasible;
  if (!final_selection) plan.segments.clear();  // the prerequisite selection alone, as the thesis draws it
  plot::PlanPicture picture;
  picture.title = title;
  picture.subtitle =
      fmt::format("{}: the first step, {} tentacles eliminated (red), {} feasible (green){}", scenario.name,
                  eliminated, feasible,
                  final_selection && step.chosen
                      ? fmt::format(", tentacle {} chosen (blue)", step.tentacles[*step.chosen].index())
                      : std::string());
  show_scenario(picture, scenario, *world);
  picture.plan = &plan;
  add_figure(out, id, [&](plot::ImageFormat f) { return plot::draw_plan(picture, f); });
  return {
      fmt::format("the first step of `tentacles plan --scenario scenarios/{} --max-iterations 1` ({})", file,
                  scenario.description),
      fmt::format(
          "One step from the start, as the thesis draws it ({} eliminated, {} feasible{}). The "
          "thesis's maps are not published: this one is the scenario's{}. The destination and its "
          "arrival circle are drawn too{}.",
          eliminated, feasible,
          final_selection && step.chosen ? fmt::format(", tentacle {} chosen with h = 4 d_g + t_path",
                                                       step.tentacles[*step.chosen].index())
                                         : std::string(),
          scenario.map.source == io::MapSpec::Source::random
              ? fmt::format(" (random, seed {})", scenario.map.random.seed)
              : std::string(),
          final_selection ? "" : "; the choice is not drawn (the thesis shows prerequisite selection only)")};
}

// Figs. 6.2-6.7: one case of `tentacles demo`, under the thesis's model (open loop, as the demo) and, beside
// it, closed loop on the realistic model (as `demo --loop receding` drives it).
Made make_demo_figure(Inputs& inputs, io::OutputSet& out, int figure, int k, Method method) {
  const DemoSetting& setting = inputs.demo();
  const auto& map = inputs.demo_map();
  const Robot robot = simulated_norma();  // the demo's: sets 4 and 8 are beyond a real C300
  const DemoModels models(Inputs::kDemoSeed);
  const LoopParams open = loop_params(LoopOptions{}, kDefaultControlRate);
  PlannerConfig all;
  all.candidate_checks = CandidateChecks::all;  // the pictures show every candidate
  const Planner planner(map, robot, demo_planner_config(all, k, method, open));
  const Run run = drive_demo_open_loop(planner, setting, models.thesis, open);

  LoopOptions receding_options;
  receding_options.loop = "receding";
  const LoopParams receding = loop_params(receding_options, kDefaultControlRate);
  const Planner loop_planner(map, robot, demo_planner_config(PlannerConfig{}, k, method, receding));
  const LoopRun closed = run_loop(loop_planner, loop_planner.checker(), setting.start, setting.destination,
                                  models.realistic, receding);

  const std::string stem = fmt::format("fig6_{}", figure);
  const std::string what = method == Method::modified ? "modified tentacles" : "driving with tentacles";
  plot::SimulationPicture picture;
  picture.title =
      fmt::format("Fig. 6.{}: {}, speed set {} (v = {:.3f} m/s): planned once, thesis robot model", figure,
                  what, k, planner.speed_set().speed());
  picture.world = setting.world.get();
  picture.run = &run;
  picture.start = setting.start;
  picture.destination = setting.destination;
  picture.arrival_tolerance = planner.config().arrival_tolerance;
  add_figure(out, stem, [&](plot::ImageFormat f) { return plot::draw_simulation(picture, f); });
  plot::LoopPicture loop_picture;
  loop_picture.title = fmt::format(
      "Fig. 6.{} beside: {}, speed set {}, closed loop (receding, 10 Hz), realistic "
      "model from rest",
      figure, what, k);
  loop_picture.world = setting.world.get();
  loop_picture.run = &closed;
  loop_picture.start = setting.start;
  loop_picture.destination = setting.destination;
  loop_picture.arrival_tolerance = loop_planner.config().arrival_tolerance;
  add_figure(out, stem + "_closed_loop",
             [&](plot::ImageFormat f) { return plot::draw_loop_run(loop_picture, f); });

  const std::string thesis = thesis_demo_deviation(k, method).value_or("?");
  const double deviation = run.deviation.max_time_aligned;
  return {
      fmt::format(
          "`tentacles demo --speed-sets {0}` (its `set{0}-{1}.png`: map seed 22, start (20, 25) "
          "heading east, destination (65, 55), the simulated Norma, α = 0.2 rad/s², 30 Hz, the "
          "thesis's robot model); beside it, `{2}_closed_loop.png`: the same set and method in "
          "`run_loop` as `tentacles demo --speed-sets {0} --loop receding` drives it (a planning step "
          "at 10 Hz), on the realistic model of docs/robot-models.md (from rest, latency 0.05 s, lag "
          "0.1 s, wheel noise 0.005 m/s, seed 22), but with the simulated Norma (the demo's loop "
          "mode drives the real Norma, which refuses sets 4 and 8)",
          k, to_string(method), stem),
      fmt::format("The thesis's biggest deviation is {} m; here, under the thesis's model, {:.3g} m{} "
                  "({} tentacles, {}{}). The thesis's map is not published: this is the demo's seeded "
                  "one. Closed loop on the realistic model: {} after {:.0f} s and {:.1f} m{}, closest "
                  "approach of the footprint {:.3f} m (measured up to 0.2 m).",
                  thesis, deviation,
                  method == Method::modified
                      ? " (round-off: the simulator integrates the planner's own equations, a consistency "
                        "check, not evidence)"
                      : " (the model slews the yaw rate at α: it cannot follow the arcs' curvature steps)",
                  run.plan.segments.size(), to_string(run.plan.status),
                  run.collision ? ", the true path collides" : "", to_string(closed.outcome), closed.time,
                  closed.driven_length, closed.collision ? ", the footprint collides" : ", no collision",
                  closed.closest)};
}

const CorridorRuns& corridor_runs(Inputs& inputs, Method method) {
  if (const auto found = inputs.corridor_runs.find(method); found != inputs.corridor_runs.end())
    return found->second;
  const io::Scenario& scenario = inputs.corridor();
  const auto& world = inputs.corridor_world();
  const ExecutionParams execution = execution_params(
      kDefaultControlRate, SpeedSet(scenario.planner.pattern, scenario.planner.speed_set).speed(),
      world->grid.resolution(), scenario.path.string() + ": map resolution");
  PlannerConfig config = scenario.planner;
  config.method = method;
  config.candidate_checks = CandidateChecks::all;  // the pictures show every candidate
  const Planner planner(inputs.corridor_map(), scenario.robot, config);
  PlannerConfig loop_config = scenario.planner;
  loop_config.method = method;
  const Planner loop_planner(inputs.corridor_map(), scenario.robot, loop_config);
  LoopOptions receding_options;
  receding_options.loop = "receding";
  const LoopParams receding = loop_params(receding_options, execution.control_rate);
  CorridorRuns runs;
  RobotModelParams model = corridor_model();
  for (int test = 1; test <= kCorridorTests; ++test) {
    runs.open.push_back(
        drive_corridor_open_loop(planner, scenario, model, Inputs::kCorridorSeed, test, execution));
    model.noise_seed = Inputs::kCorridorSeed + static_cast<std::uint64_t>(test) - 1;
    runs.closed.push_back(run_loop(loop_planner, loop_planner.checker(), scenario.start, scenario.destination,
                                   model, receding));
  }
  runs.thesis_model = drive_corridor_open_loop(planner, scenario, RobotModelParams{}, 0, 1, execution);
  return inputs.corridor_runs.emplace(method, std::move(runs)).first->second;
}

Made make_table7_1(Inputs& inputs, io::OutputSet& out) {
  const CorridorRuns& modified = corridor_runs(inputs, Method::modified);
  const CorridorRuns& classic = corridor_runs(inputs, Method::classic);
  std::string md =
      "# Table 7.1: biggest deviation in each test\n\nThe corridor (scenarios/corridor.yaml: an L-shaped 2 m "
      "hallway standing in for the thesis's LIDAR map), Norma at 0.25 m/s, 4 tests per method. Open loop: "
      "the chain planned once and driven without re-planning, as the thesis's chair did, by the corridor's "
      "realistic model (latency 0.05 s, motor lag 0.1 s, wheel speed noise 0.01 m/s, test N seeded N), and "
      "by the thesis's model (no noise: the same each test). The biggest deviation is the largest distance "
      "between the planned and the true position at the same time.\n\n"
      "| biggest deviation [m] | test 1 | test 2 | test 3 | test 4 |\n|---|---|---|---|---|\n";
  std::string csv =
      "method,test,thesis,open_loop_realistic,open_loop_realistic_collided,open_loop_thesis_model,"
      "closed_loop_outcome,closed_loop_collided,closed_loop_closest,closed_loop_time\n";
  const auto row = [&](const std::string& label, const std::function<std::string(int)>& cell) {
    md += "| " + label + " |";
    for (int t = 0; t < kCorridorTests; ++t) md += " " + cell(t) + " |";
    md += "\n";
  };
  for (Method method : {Method::classic, Method::modified}) {
    const CorridorRuns& runs = method == Method::classic ? classic : modified;
    const double* thesis = method == Method::classic ? kThesisCorridorClassic : kThesisCorridorModified;
    const std::string name =
        method == Method::classic ? "driving with tentacles (classic)" : "modified tentacles";
    row(name + ", thesis (Norma, ROS)", [&](int t) { return fmt::format("{:.2f}", thesis[t]); });
    row(name + ", here: realistic model, open loop", [&](int t) {
      return fmt::format("{:.3f}{}", runs.open[t].deviation.max_time_aligned,
                         runs.open[t].collision ? " (touches a wall)" : "");
    });
    row(name + ", here: thesis model, open loop",
        [&](int) { return fmt::format("{:.3g}", runs.thesis_model.deviation.max_time_aligned); });
    for (int t = 0; t < kCorridorTests; ++t)
      csv += fmt::format("{},{},{:.2f},{:.6f},{},{:.6g},{},{},{:.6f},{:.3f}\n", to_string(method), t + 1,
                         thesis[t], runs.open[t].deviation.max_time_aligned,
                         runs.open[t].collision ? "yes" : "no", runs.thesis_model.deviation.max_time_aligned,
                         to_string(runs.closed[t].outcome), runs.closed[t].collision ? "yes" : "no",
                         runs.closed[t].closest, runs.closed[t].time);
  }
  md +=
      "\nBeside it, closed loop on the same realistic model and seeds (`drive_closed_loop`, a planning step "
      "at "
      "10 Hz from the measured state, as `tentacles corridor --loop receding` and the ROS node run it). A "
      "receding horizon has no chain to deviate from; the table gives how each test ended and the "
      "footprint's "
      "closest approach to a wall (measured up to 0.2 m).\n\n"
      "| closed loop | test 1 | test 2 | test 3 | test 4 |\n|---|---|---|---|---|\n";
  for (Method method : {Method::classic, Method::modified}) {
    const CorridorRuns& runs = method == Method::classic ? classic : modified;
    row(std::string(to_string(method)), [&](int t) {
      const LoopRun& r = runs.closed[t];
      return fmt::format("{}, {:.0f} s, closest {:.3f} m{}", to_string(r.outcome), r.time, r.closest,
                         r.collision ? ", collides" : "");
    });
  }
  out.add("table7_1.md", md);
  out.add("table7_1.csv", csv);
  return {
      "`tentacles corridor --scenario scenarios/corridor.yaml` (open loop, realistic model, seeds 1-4), "
      "the thesis's model on the same plan, and `tentacles corridor --scenario scenarios/corridor.yaml "
      "--loop receding` (closed loop)",
      "The thesis ran Norma in a real LIDAR-mapped corridor; here a simulated L-shaped hallway and the "
      "realistic model's assumed latency, lag and noise. Open loop the noise is never corrected, so the "
      "deviations are not the thesis's; the modified method's are still smaller than the classic's. The "
      "thesis model's row is the consistency check (round-off for the modified chain)."};
}

Made make_corridor_figure(Inputs& inputs, io::OutputSet& out, int figure, Method method) {
  constexpr int kTest = 2;  // the thesis's: "in the second test"
  const CorridorRuns& runs = corridor_runs(inputs, method);
  const io::Scenario& scenario = inputs.corridor();
  const Run& run = runs.open[kTest - 1];
  const LoopRun& closed = runs.closed[kTest - 1];
  const std::string what = method == Method::modified ? "modified tentacles" : "driving with tentacles";
  const std::string stem = fmt::format("fig7_{}", figure);
  plot::SimulationPicture picture;
  picture.title =
      fmt::format("Fig. 7.{}: {}, corridor test {} (realistic model, seed {}): planned against true", figure,
                  what, kTest, Inputs::kCorridorSeed + kTest - 1);
  picture.world = inputs.corridor_world().get();
  picture.run = &run;
  picture.start = scenario.start;
  picture.destination = scenario.destination;
  picture.arrival_tolerance = scenario.planner.arrival_tolerance;
  add_figure(out, stem, [&](plot::ImageFormat f) { return plot::draw_simulation(picture, f); });
  plot::LoopPicture loop_picture;
  loop_picture.title = fmt::format("Fig. 7.{} beside: {}, corridor test {}, closed loop (receding, 10 Hz)",
                                   figure, what, kTest);
  loop_picture.world = picture.world;
  loop_picture.run = &closed;
  loop_picture.start = scenario.start;
  loop_picture.destination = scenario.destination;
  loop_picture.arrival_tolerance = scenario.planner.arrival_tolerance;
  add_figure(out, stem + "_closed_loop",
             [&](plot::ImageFormat f) { return plot::draw_loop_run(loop_picture, f); });
  const double thesis =
      (method == Method::modified ? kThesisCorridorModified : kThesisCorridorClassic)[kTest - 1];
  return {
      fmt::format(
          "test {} of `tentacles corridor --scenario scenarios/corridor.yaml` ({}-test{}.png); beside "
          "it, test {} of `tentacles corridor --scenario scenarios/corridor.yaml --loop receding`",
          kTest, to_string(method), kTest, kTest),
      fmt::format("The thesis's second test deviates by at most {:.2f} m on the real chair; here {:.3f} m "
                  "open loop on the realistic model{}. The thesis draws X(t) and Y(t) only; the map and "
                  "paths are drawn too. Closed loop: {} after {:.0f} s, closest approach {:.3f} m{}.",
                  thesis, run.deviation.max_time_aligned, run.collision ? ", touching a wall" : "",
                  to_string(closed.outcome), closed.time, closed.closest,
                  closed.collision ? ", the footprint collides" : "")};
}

std::vector<Entry> entries() {
  std::vector<Entry> list;
  list.push_back({"table3_1",
                  "Table 3.1",
                  "Table of speed set number and value",
                  {"table3_1.md", "table3_1.csv"},
                  make_table3_1});
  list.push_back({"fig4_1", "Fig. 4.1", "Wheelchair yaw rate for the jth number of tentacle in speed set k",
                  figure_files({"fig4_1"}), make_fig4_1});
  list.push_back({"fig4_2", "Fig. 4.2", "Tentacle pattern shape of different Zoom-in Rates",
                  figure_files({"fig4_2"}), make_fig4_2});
  const int pattern_sets[3] = {0, 4, 8};
  for (int i = 0; i < 3; ++i) {
    const int figure = 4 + i, k = pattern_sets[i];
    list.push_back(
        {fmt::format("fig4_{}", figure), fmt::format("Fig. 4.{}", figure),
         fmt::format("Driving with tentacles pattern and modified tentacles pattern in speed set {} "
                     "and their comparison",
                     k),
         figure_files({fmt::format("fig4_{}", figure)}),
         [figure, k](Inputs&, io::OutputSet& out) { return make_pattern_figure(figure, k, out); }});
  }
  struct Selection {
    int figure;
    const char* file;
    const char* caption;
    bool final_selection;
  };
  const Selection selections[] = {
      {1, "fig5_1_road.yaml", "Simulation of prerequisite selection in road map condition", false},
      {2, "fig5_2_sidewalk.yaml", "Simulation prerequisite selection in sidewalk map condition", false},
      {3, "fig5_3_obstacles.yaml", "One simulation of the prerequisite selection in obstacle map condition",
       false},
      {4, "fig5_4_obstacles.yaml",
       "Another simulation of the prerequisite selection in obstacle map condition", false},
      {5, "fig5_5_final_selection.yaml", "Simulation of the final path selection", true}};
  for (const Selection& s : selections) {
    const std::string id = fmt::format("fig5_{}", s.figure);
    const std::string title = fmt::format("Fig. 5.{}: {}", s.figure, s.caption);
    list.push_back({id, fmt::format("Fig. 5.{}", s.figure), s.caption, figure_files({id}),
                    [s, id, title](Inputs& inputs, io::OutputSet& out) {
                      return make_selection_figure(inputs, out, id, s.file, title, s.final_selection);
                    }});
  }
  for (int figure = 2; figure <= 7; ++figure) {
    const int k = (figure - 2) / 2 * 4;
    const Method method = figure % 2 == 0 ? Method::modified : Method::classic;
    const std::string id = fmt::format("fig6_{}", figure);
    list.push_back(
        {id, fmt::format("Fig. 6.{}", figure),
         fmt::format("Result of {} path planning in speed set {}",
                     method == Method::modified ? "modified tentacle" : "driving with tentacles", k),
         figure_files({id, id + "_closed_loop"}), [figure, k, method](Inputs& inputs, io::OutputSet& out) {
           return make_demo_figure(inputs, out, figure, k, method);
         }});
  }
  list.push_back({"table7_1",
                  "Table 7.1",
                  "Table of biggest deviation in each test",
                  {"table7_1.md", "table7_1.csv"},
                  make_table7_1});
  for (int figure = 3; figure <= 4; ++figure) {
    const Method method = figure == 3 ? Method::modified : Method::classic;
    const std::string id = fmt::format("fig7_{}", figure);
    list.push_back({id, fmt::format("Fig. 7.{}", figure),
                    fmt::format("X-axis and Y-axis positions comparison between selected path and true path "
                                "using {} method",
                                method == Method::modified ? "modified tentacle" : "driving with tentacles"),
                    figure_files({id, id + "_closed_loop"}),
                    [figure, method](Inputs& inputs, io::OutputSet& out) {
                      return make_corridor_figure(inputs, out, figure, method);
                    }});
  }
  return list;
}

// What the thesis's figure shows and says, in one line.
std::string thesis_shows(const std::string& id) {
  static const std::map<std::string, std::string> kShows = {
      {"table3_1", "v_k of the 16 speed sets, 0.25 to 10 m/s."},
      {"fig4_1", "ω_j against j; in set 5 tentacles 0 and 80 turn at \"around 0.2 rad/s\"."},
      {"fig4_2", "Set 0 from tentacle 40 at β = 1 and 0.5: the bigger β, the bigger the pattern."},
      {"fig4_4",
       "Set 0: (a) classic, symmetric; (b) modified from tentacle 0, asymmetric; (c) from 40; (d), (e) "
       "compared: small differences at low speed."},
      {"fig4_5", "Set 4: the tentacles turning against the previous one deviate most."},
      {"fig4_6", "Set 8: as Fig. 4.4, the differences larger."},
      {"fig5_1", "A road's two boundaries: red tentacles leave it, green are feasible."},
      {"fig5_2", "A sidewalk's one boundary, drivable above it: red and green."},
      {"fig5_3", "Ten random circles and rectangles of 5-10 m: red collide, green feasible."},
      {"fig5_4", "Another such map."},
      {"fig5_5", "Set 0, α1 = 4, α2 = 1, seven obstacles: the blue arc has the least h."},
      {"fig6_2", "Set 0, modified: the true path almost on the plan, biggest deviation nearly 0.1 m."},
      {"fig6_3", "Set 0, classic: the deviation grows toward the end, nearly 0.9 m."},
      {"fig6_4", "Set 4, modified: biggest deviation around 0.4 m."},
      {"fig6_5", "Set 4, classic: grows in the first turn, shrinks in the opposite one; around 0.9 m."},
      {"fig6_6", "Set 8, modified: 0.3 m."},
      {"fig6_7", "Set 8, classic: grows then shrinks, 4 m mid-path."},
      {"table7_1", "Norma in a LIDAR-mapped corridor, 4 tests: classic 0.35-0.42 m, modified 0.18-0.24 m."},
      {"fig7_3", "Test 2, modified: X(t) and Y(t), selected (blue) against true (red), biggest 0.18 m."},
      {"fig7_4", "Test 2, classic: biggest 0.40 m."}};
  const auto found = kShows.find(id);
  return found == kShows.end() ? std::string() : found->second;
}

// The thesis's figures of chapters 3-7 that are not computed, and why.
constexpr const char* kNotComputed =
    "- Fig. 3.1 (differential drive robot kinematics), Fig. 4.3 (the chair's parameter settings, a "
    "screenshot), "
    "Fig. 5.6 (the planning loop's flow chart) and Fig. 6.1 (a sketch): drawings, not results; the "
    "kinematics "
    "are spec §4, the loop is `Planner::plan` (docs/architecture.md).\n"
    "- Fig. 7.1 (the corridor map made by the chair's LIDAR) and Fig. 7.2 (Rviz on the real chair): the "
    "thesis's map and chair are not available. The stand-in corridor is drawn in (a) of Figs. 7.3 and 7.4; "
    "the ROS node's markers (ros/README.md) are the Rviz view.\n";

std::string link(const std::string& prefix, const std::string& file) {
  return "[" + file + "](" + prefix + file + ")";
}

std::string files_text(const Entry& entry, const std::string& prefix) {
  std::string text;
  for (const auto& file : entry.files)
    if (!file.ends_with(".svg")) text += (text.empty() ? "" : ", ") + link(prefix, file);
  bool svg = false;
  for (const auto& file : entry.files) svg = svg || file.ends_with(".svg");
  if (svg) text += "; each also as `.svg` beside it";
  return text;
}

void run_figures(const FiguresOptions& o, Context& context) {
  std::vector<Entry> all = entries();
  std::vector<std::string> ids;
  for (const auto& e : all) ids.push_back(e.id);
  std::vector<Entry> chosen;
  if (o.only.empty()) {
    chosen = all;
  } else {
    check_each_once("--only", o.only, "figure");
    for (const auto& id : o.only) {
      const auto found = std::find_if(all.begin(), all.end(), [&](const Entry& e) { return e.id == id; });
      if (found == all.end()) {
        std::string names;
        for (const auto& name : ids) names += (names.empty() ? "" : ", ") + name;
        throw UsageError(fmt::format("--only = {}: must be one of {}", id, names));
      }
    }
    for (const auto& e : all)
      if (std::find(o.only.begin(), o.only.end(), e.id) != o.only.end()) chosen.push_back(e);
  }
  std::vector<std::string> names = {"index.md"};
  for (const auto& e : chosen) names.insert(names.end(), e.files.begin(), e.files.end());
  io::OutputSet out = output_directory(o.out, names);
  std::optional<io::OutputSet> gallery;
  std::filesystem::path gallery_path(o.gallery);
  if (!o.gallery.empty()) {
    const std::string name = gallery_path.filename().string();
    if (name.empty() || name == "." || name == "..")
      throw UsageError(fmt::format("--gallery = {}: must name a file", o.gallery));
    gallery.emplace(gallery_path.parent_path().empty() ? "." : gallery_path.parent_path(),
                    std::vector<std::string>{name}, io::OutputSet::MissingDirectory::refuse);
  }
  if (!std::filesystem::is_directory(o.scenarios))
    throw UsageError(
        fmt::format("--scenarios = {}: must be a directory (the project's scenarios/)", o.scenarios));
  if (context.check_only()) return;

  const auto started = std::chrono::steady_clock::now();
  Inputs inputs(o.scenarios);
  std::string index = fmt::format(
      "# The thesis's figures and tables, regenerated\n\nJ. Liu, *Path planning for intelligent wheelchair "
      "based on modified tentacles method*, Northeastern University, 2017: every figure and table of "
      "chapters "
      "3-7 that can be computed, made by `tentacles figures --out DIR{}`. Each is made by the code of the "
      "command named under it. \"Thesis model\" runs are a consistency check (the simulator integrates the "
      "planner's own equations); claims about driving rest on the realistic model in closed loop.\n\n",
      o.only.empty() ? "" : " --only " + [&] {
        std::string list;
        for (const auto& e : chosen) list += (list.empty() ? "" : ",") + e.id;
        return list;
      }());
  std::string rows;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const Entry& e = chosen[i];
    const auto begun = std::chrono::steady_clock::now();
    const Made made = e.make(inputs, out);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begun).count();
    context.err << fmt::format("figures: [{}/{}] {} ({}) in {:.1f} s\n", i + 1, chosen.size(), e.id, e.number,
                               seconds);
    index += fmt::format("## {}: {}\n\nThe thesis: {}\n\n", e.number, e.caption, thesis_shows(e.id));
    if (e.files.front().ends_with(".png")) index += fmt::format("![{}]({})\n\n", e.number, e.files.front());
    if (e.files.size() > 2 && e.files[2].ends_with(".png"))
      index += fmt::format("![{} beside: closed loop]({})\n\n", e.number, e.files[2]);
    index += fmt::format("- Files: {}\n- Made by: {}\n- Differs from the thesis: {}\n\n", files_text(e, ""),
                         made.made_by, made.differs);
    const std::string prefix = gallery ? std::filesystem::path(o.out)
                                                 .lexically_proximate(gallery_path.parent_path().empty()
                                                                          ? std::filesystem::path(".")
                                                                          : gallery_path.parent_path())
                                                 .string() +
                                             "/"
                                       : std::string();
    std::string images;
    for (const auto& file : e.files)
      if (file.ends_with(".png"))
        images += fmt::format("<img src=\"{}{}\" width=\"380\"> ", prefix, file);
      else if (file.ends_with(".md"))
        images += link(prefix, file) + " ";
    rows += fmt::format("| **{}** {}. {} | {}|\n", e.number, e.caption, thesis_shows(e.id), images);
  }
  if (o.only.empty()) index += "## Not computed\n\n" + std::string(kNotComputed);
  out.add("index.md", index);
  out.commit();
  if (gallery) {
    gallery->add(
        gallery_path.filename().string(),
        fmt::format(
            "# The thesis in figures\n\nEach figure and table of the thesis's chapters 3-7 that "
            "can be computed, beside the thesis's caption. Generated by `tentacles figures "
            "--out {} --gallery {}`; how each was made and what differs from the thesis is in "
            "[the index]({}index.md). Beside Figs. 6.2-6.7 and 7.3-7.4: the same planner closed "
            "loop on the realistic model.\n\n| the thesis | here |\n|---|---|\n{}{}",
            o.out, o.gallery,
            std::filesystem::path(o.out)
                    .lexically_proximate(gallery_path.parent_path().empty() ? std::filesystem::path(".")
                                                                            : gallery_path.parent_path())
                    .string() +
                "/",
            rows, o.only.empty() ? "\nNot computed:\n\n" + std::string(kNotComputed) : ""));
    gallery->commit();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  print_line(context.err, fmt::format("figures: {} figures and tables in {:.1f} s; the list is {}/index.md",
                                      chosen.size(), seconds, out.directory().string()));
  context.exit_code = kExitOk;
}

}  // namespace

void add_figures_command(CLI::App& app, Context& context) {
  auto o = std::make_shared<FiguresOptions>();
  CLI::App* cmd = app.add_subcommand(
      "figures", "Every figure and table of the thesis's chapters 3-7 that can be computed, and their index");
  cmd->add_option("--out", o->out,
                  "Output directory (created if missing); its files are written all together or not at all")
      ->required();
  cmd->add_option("--only", o->only, "Only these, by name: table3_1,fig4_1,...,fig7_4")->delimiter(',');
  cmd->add_option("--scenarios", o->scenarios, "The project's scenarios/ folder")->capture_default_str();
  cmd->add_option("--gallery", o->gallery,
                  "Also write a gallery page here (docs/figures.md), its images linked relative to it");
  cmd->callback([o, &context] { run_figures(*o, context); });
}

}  // namespace tentacles::cli
