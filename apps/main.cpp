#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "tentacles/error.hpp"

int main(int argc, char** argv) {
  using namespace tentacles::cli;
  CLI::App app{"tentacles: modified-tentacles path planning for differential-drive robots and wheelchairs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tentacles 0.1.0");
  int exit_code = kExitOk;
  add_pattern_command(app, exit_code);
  add_plan_command(app, exit_code);
  add_simulate_command(app, exit_code);
  add_demo_command(app, exit_code);
  add_sweep_command(app, exit_code);
  add_corridor_command(app, exit_code);
  add_safety_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "tentacles: error: " << e.what() << " (see tentacles --help)\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "tentacles: error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const tentacles::InvalidArgument& e) {
    std::cerr << "tentacles: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    // Files that cannot be read or written, malformed inputs.
    std::cerr << "tentacles: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tentacles: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return exit_code;
}
