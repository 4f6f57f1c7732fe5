#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "cli_common.hpp"

namespace tentacles::cli {

/// The whole tool as a function: parses `args` (without the program's name), runs the subcommand and returns
/// its exit code (exit_codes.hpp). Help goes to `out`; an error is one line on `err`, with the bytes that it
/// echoes escaped. In RunMode::check_only a subcommand stops once every option, input and derived size is
/// checked: it does no work and writes nothing (the command_line fuzz target runs it so).
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
            RunMode mode = RunMode::run);

}  // namespace tentacles::cli
