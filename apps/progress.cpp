#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace tentacles::cli {

std::string clock_text(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

ProgressLine::ProgressLine(std::ostream& err, std::string command, std::string items, int total)
    : err_(err),
      command_(std::move(command)),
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
      err_ << "\r" << line << std::flush;
      last_report_ = now;
    }
  } else if (decile > last_decile_ || done == total_) {
    err_ << line << "\n";
    last_decile_ = decile;
  }
}

double ProgressLine::finish() const {
  if (terminal_) err_ << "\n";
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

}  // namespace tentacles::cli
