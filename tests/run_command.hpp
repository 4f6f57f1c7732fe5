#pragma once

// Runs the `tentacles` binary as a user would, capturing its exit code, standard output and standard error.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace tentacles::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

/// Runs the tool through /bin/sh; `shell_prefix` (e.g. "ulimit -f 64; ") comes before it.
inline CommandResult run_tentacles_in_shell(const std::string& shell_prefix,
                                            const std::vector<std::string>& args) {
  static int counter = 0;
  const auto err_path =
      std::filesystem::temp_directory_path() /
      ("tentacles-test-stderr-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  // In the sanitizer build LeakSanitizer would append the suppressions it used (fontconfig's, in every
  // drawing command) to standard error: the tests count its lines.
  std::string command = shell_prefix +
                        "LSAN_OPTIONS=\"${LSAN_OPTIONS:+$LSAN_OPTIONS:}print_suppressions=0\" exec " +
                        shell_quote(TENTACLES_CLI_PATH);
  for (const auto& arg : args) command += " " + shell_quote(arg);
  command += " 2>" + shell_quote(err_path.string()) + " </dev/null";
  CommandResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 65536> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  std::stringstream text;
  text << err.rdbuf();
  result.err = text.str();
  std::filesystem::remove(err_path);
  return result;
}

inline CommandResult run_tentacles(const std::vector<std::string>& args) {
  return run_tentacles_in_shell("", args);
}

/// The scenarios in scenarios/ that plan and simulate are tested on (each arrives).
inline const std::vector<std::string> kShippedScenarios = {
    "fig5_1_road", "fig5_2_sidewalk", "fig5_3_obstacles", "fig5_4_obstacles", "fig5_5_final_selection",
    "fig6_2",      "corridor"};

/// A fresh, empty directory under the system's temporary directory.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("tentacles-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A whole file's bytes; empty when it cannot be read.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

inline int count_lines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

}  // namespace tentacles::test
