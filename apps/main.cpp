#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "exit_codes.hpp"
#include "tentacles/io/output_files.hpp"

namespace {

// SIGINT, SIGTERM and SIGHUP are blocked in every thread (the sweep's workers inherit the mask) and taken by
// one thread that waits for them. It is an ordinary thread, not a handler: it may take the output sets' lock
// (so it never races a file being created or renamed), remove what they staged, and end the process with 130.
void stop_cleanly_on_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, signal);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    int signal = 0;
    while (sigwait(&signals, &signal) != 0) {
    }
    const int committed = tentacles::io::abandon_outputs_before_exit();
    const char* name = sigabbrev_np(signal);
    const std::string message = "tentacles: interrupted by SIG" + std::string(name ? name : "?") +
                                (committed == 0 ? "; nothing written\n" : "; what was written is whole\n");
    [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message.data(), message.size());
    ::_exit(tentacles::cli::kExitInterrupted);
  }).detach();
}

}  // namespace

int main(int argc, char** argv) {
  stop_cleanly_on_signals();
  const std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  const int code = tentacles::cli::run_cli(args, std::cout, std::cerr);
  std::cout.flush();
  return code;
}
