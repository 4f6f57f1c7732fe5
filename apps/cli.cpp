#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <exception>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "tentacles/error.hpp"

namespace tentacles::cli {

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, RunMode mode) {
  Context context{out, err, mode};
  CLI::App app{"tentacles: modified-tentacles path planning for differential-drive robots and wheelchairs",
               "tentacles"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tentacles 0.1.0");
  add_pattern_command(app, context);
  add_plan_command(app, context);
  add_simulate_command(app, context);
  add_demo_command(app, context);
  add_sweep_command(app, context);
  add_corridor_command(app, context);
  add_safety_command(app, context);
  add_bench_nav_command(app, context);
  add_figures_command(app, context);
  const auto fail = [&](std::string_view prefix, std::string_view message, std::string_view suffix,
                        int code) {
    err << printable(std::string(prefix) + std::string(message) + std::string(suffix)) << '\n';
    return code;
  };
  try {
    // CLI11 takes the arguments last first.
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    return fail("tentacles: error: ", e.what(), " (see tentacles --help)", kExitBadInput);
  } catch (const UsageError& e) {
    return fail("tentacles: error: ", e.what(), "", e.exit_code());
  } catch (const InvalidArgument& e) {
    return fail("tentacles: error: ", e.what(), "", kExitBadInput);
  } catch (const std::bad_alloc&) {
    return fail("tentacles: error: ", "out of memory", "", kExitInternal);
  } catch (const std::runtime_error& e) {
    // Files that cannot be read or written, malformed inputs.
    return fail("tentacles: error: ", e.what(), "", kExitBadInput);
  } catch (const std::exception& e) {
    return fail("tentacles: internal error: ", e.what(), "", kExitInternal);
  }
  return context.exit_code;
}

}  // namespace tentacles::cli
