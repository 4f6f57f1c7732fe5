#pragma once

#include <atomic>
#include <chrono>
#include <string>

namespace tentacles::cli {

/// Minutes and seconds, "m:ss".
std::string clock_text(double seconds);

/// A long command's progress on standard error, "<command>: 3/10 <items> (30%), 0:05 elapsed, ~0:12 left": on
/// a terminal one line rewritten at most four times a second, else one line per tenth done.
class ProgressLine {
 public:
  ProgressLine(std::string command, std::string items, int total);
  /// Call with the number done so far (serialised).
  void operator()(int done);
  /// Ends the terminal's line.
  void finish() const;

 private:
  std::string command_, items_;
  int total_;
  bool terminal_;
  std::chrono::steady_clock::time_point started_, last_report_;
  int last_decile_ = 0;
};

/// While one lives, Ctrl-C (SIGINT) sets the flag instead of ending the process, so that a command can stop
/// its work and write nothing; the previous handler comes back when it goes.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  const std::atomic<bool>* flag() const;
  bool interrupted() const;

 private:
  void (*previous_)(int);
};

}  // namespace tentacles::cli
