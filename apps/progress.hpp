#pragma once

#include <chrono>
#include <ostream>
#include <string>

namespace tentacles::cli {

/// Minutes and seconds, "m:ss".
std::string clock_text(double seconds);

/// A long command's progress on `err`, "<command>: 3/10 <items> (30%), 0:05 elapsed, ~0:12 left": when
/// standard error is a terminal one line rewritten at most four times a second, else one line per tenth done.
/// Ctrl-C needs nothing from it: the tool's signal thread ends the process (main.cpp).
class ProgressLine {
 public:
  ProgressLine(std::ostream& err, std::string command, std::string items, int total);
  /// Call with the number done so far (serialised).
  void operator()(int done);
  /// Ends the terminal's line; returns the seconds since the line was made, the command's work.
  double finish() const;

 private:
  std::ostream& err_;
  std::string command_, items_;
  int total_;
  bool terminal_;
  std::chrono::steady_clock::time_point started_, last_report_;
  int last_decile_ = 0;
};

}  // namespace tentacles::cli
