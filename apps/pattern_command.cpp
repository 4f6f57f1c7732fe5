#include <fmt/format.h>

#include <iostream>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "tentacles/io/files.hpp"
#include "tentacles/io/pattern_io.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/plot/pattern_plot.hpp"

namespace tentacles::cli {

namespace {

struct PatternOptions {
  int speed_set = 0;
  std::string method = "modified";
  std::optional<double> yaw_rate;
  std::optional<int> previous;
  double zoom = 1.0;
  double rotational_acceleration = 0.2;
  double spacing = 0.02;
  double speed_scale = 1.0;
  double length_scale = 1.0;
  std::optional<std::string> format;
  std::string output;
  bool compare = false;
};

void run_pattern(const PatternOptions& o, int& exit_code) {
  PatternParams params;
  params.rotational_acceleration = o.rotational_acceleration;
  params.speed_scale = o.speed_scale;
  params.length_scale = o.length_scale;
  validate(params);
  const SpeedSet set(params, o.speed_set);
  const Method method = parse_method(o.method);
  validate_zoom(o.zoom);
  if (!(o.spacing > 0.0)) throw UsageError(fmt::format("--spacing = {}: must be > 0", o.spacing));

  MotionState start;
  if (o.previous) {
    validate_tentacle_index(params, *o.previous);
    // The previous tentacle was driven at the same zoom, so its steady yaw rate is v / (β r_j).
    start.yaw_rate = set.yaw_rate(*o.previous) / o.zoom;
  } else if (o.yaw_rate) {
    start.yaw_rate = *o.yaw_rate;
  }

  const std::string format = resolve_format(o.format, o.output, "json");
  const bool image = format == "png" || format == "svg";
  if (o.compare && !image) throw UsageError("--compare draws a picture: use --format png or svg");

  io::PatternDescription description{
      o.speed_set, set.speed(), method, start.yaw_rate, params.rotational_acceleration, o.zoom, o.spacing};
  if (image) {
    plot::PatternPicture picture;
    const Method drawn = o.compare ? Method::modified : method;
    picture.pattern = make_pattern(params, drawn, start, o.speed_set, o.zoom);
    if (o.compare) picture.comparison = make_pattern(params, Method::classic, start, o.speed_set, o.zoom);
    picture.highlighted_index = o.previous;
    picture.spacing = o.spacing;
    const std::string what = o.compare
                                 ? "Modified (solid) and classic (dashed) tentacles"
                                 : (method == Method::modified ? "Modified tentacles" : "Classic tentacles");
    const std::string from =
        o.previous ? fmt::format("previous tentacle {} (ω0 = {:.4f} rad/s)", *o.previous, start.yaw_rate)
                   : fmt::format("ω0 = {:.4f} rad/s", start.yaw_rate);
    picture.title = fmt::format("{}, speed set {} (v = {:.3f} m/s)", what, o.speed_set, set.speed());
    picture.subtitle = fmt::format("start at the origin heading +x, {}, α = {} rad/s², zoom β = {}", from,
                                   params.rotational_acceleration, o.zoom);
    const std::string output = o.output.empty() ? "pattern." + format : o.output;
    plot::draw_pattern(picture, output, plot::parse_image_format(format));
    std::cerr << "tentacles pattern: wrote " << output << "\n";
  } else {
    const auto pattern = make_pattern(params, method, start, o.speed_set, o.zoom);
    const std::string text = format == "json" ? io::pattern_to_json(description, pattern).dump() + "\n"
                                              : io::pattern_to_csv(pattern, o.spacing);
    if (o.output.empty() || o.output == "-") {
      std::cout << text;
      std::cout.flush();
      if (!std::cout) throw std::runtime_error("standard output: cannot write");
    } else {
      io::write_file_atomically(o.output, text);
      std::cerr << "tentacles pattern: wrote " << o.output << "\n";
    }
  }
  exit_code = kExitOk;
}

}  // namespace

void add_pattern_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<PatternOptions>();
  CLI::App* cmd = app.add_subcommand("pattern", "Generate one speed set's tentacle pattern in the ego frame");
  cmd->add_option("--speed-set,-k", options->speed_set, "Speed set K (0..15)")->capture_default_str();
  cmd->add_option("--method", options->method, "Tentacle kind")
      ->check(CLI::IsMember({"modified", "classic"}))
      ->capture_default_str();
  auto* yaw = cmd->add_option("--yaw-rate", options->yaw_rate, "Current yaw rate ω0 [rad/s] (default 0)")
                  ->check(finite_number());
  auto* previous = cmd->add_option("--previous", options->previous,
                                   "Start from tentacle J's steady yaw rate in set K (0..80)");
  yaw->excludes(previous);
  cmd->add_option("--zoom", options->zoom, "Zoom-in rate β in (0, 1]")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_option("--rotational-acceleration", options->rotational_acceleration, "α [rad/s²], > 0")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_option("--spacing", options->spacing, "Distance between output points [m]")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_option("--speed-scale", options->speed_scale, "Robot profile: scales v_s and v_e")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_option("--length-scale", options->length_scale, "Robot profile: scales lengths and radii")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_option("--format", options->format, "json, csv, svg or png (default: from --output, else json)")
      ->check(CLI::IsMember({"json", "csv", "svg", "png"}));
  cmd->add_option("--output,-o", options->output,
                  "Output file (default: standard output for json and csv, pattern.png or pattern.svg)");
  cmd->add_flag("--compare", options->compare,
                "Overlay the classic pattern (dashed) on the modified one (solid)");
  cmd->callback([options, &exit_code] { run_pattern(*options, exit_code); });
}

}  // namespace tentacles::cli
