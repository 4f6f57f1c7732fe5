#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <csignal>
#include <iostream>

namespace tentacles::cli {

namespace {

std::atomic<bool> interrupted_flag{false};
extern "C" void on_interrupt(int) {
  interrupted_flag = true;
}

}  // namespace

std::string clock_text(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

ProgressLine::ProgressLine(std::string command, std::string items, int total)
    : command_(std::move(command)),
      items_(std::move(items)),
      total_(total),
      terminal_(::isatty(STDERR_FILENO) != 0),
      started_(std::chrono::steady_clock::now()),
      last_report_(started_) {}

void ProgressLine::operator()(int done) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  const double left = elapsed / done * (total_ - done);
  const int decile = static_cast<int>(10LL * done / total_);
  const std::string line = fmt::format("{}: {}/{} {} ({:.0f}%), {} elapsed, ~{} left", command_, done, total_,
                                       items_, 100.0 * done / total_, clock_text(elapsed), clock_text(left));
  if (terminal_) {
    if (done == total_ || now - last_report_ > std::chrono::milliseconds(250)) {
      std::cerr << "\r" << line << std::flush;
      last_report_ = now;
    }
  } else if (decile > last_decile_ || done == total_) {
    std::cerr << line << "\n";
    last_decile_ = decile;
  }
}

void ProgressLine::finish() const {
  if (terminal_) std::cerr << "\n";
}

InterruptGuard::InterruptGuard() {
  interrupted_flag = false;
  previous_ = std::signal(SIGINT, on_interrupt);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, previous_);
}

const std::atomic<bool>* InterruptGuard::flag() const {
  return &interrupted_flag;
}

bool InterruptGuard::interrupted() const {
  return interrupted_flag.load();
}

}  // namespace tentacles::cli
