// Fuzzes the tool's command line: the input is an argv (words separated by NUL bytes) that run_cli() parses
// and checks in check-only mode, for every subcommand, so that option parsing, ranges and the checks of
// derived sizes see every kind of value, without doing the work or writing a file.
//
// The inputs' files are the small scenarios and map that LLVMFuzzerInitialize writes into a private temporary
// directory and makes the current one; a word with a '/' is dropped, so that no input reaches a file outside
// it. Each input must end with exit code 0 or 2 (1 is an internal error: a bug), an error must be one line
// without a control byte, and the private directory must stay as it was.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

std::filesystem::path private_directory;
std::map<std::string, std::string> initial_listing;

const std::map<std::string, std::string> kFiles = {
    {"s.yaml",
     "name: small\nmap: {source: geometry, width: 12, height: 8, resolution: 0.1, shapes: [{circle: {x: 6, "
     "y: 4, "
     "radius: 1}}]}\nstart: {x: 1, y: 4, theta: 0}\ndestination: {x: 11, y: 4}\nrobot: norma\nplanner: "
     "{arrival_tolerance: 1, max_iterations: 50}\n"},
    {"r.yaml",
     "name: random\nmap: {source: random, width: 20, height: 20, resolution: 0.2, obstacles: 3, min_size: 1, "
     "max_size: 2, seed: 4}\nstart: {x: 2, y: 2, theta: 0}\ndestination: {x: 18, y: 18}\nrobot: point\n"},
    {"f.yaml",
     "name: from_file\nmap: {source: file, file: m.yaml}\nstart: {x: 0.3, y: 0.3, theta: 0}\ndestination: {x: 1.5, y: "
     "1.5}\nrobot: point\nplanner: {length_scale: 0.1, arrival_tolerance: 0.3}\n"},
    {"m.yaml",
     "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: "
     "0.196\n"},
    {"m.pgm", std::string("P5\n20 20\n255\n") + std::string(400, '\xfe')},
};

std::map<std::string, std::string> listing() {
  std::map<std::string, std::string> entries;
  for (const auto& entry : std::filesystem::directory_iterator(private_directory)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    entries[entry.path().filename().string()] = bytes.str();
  }
  return entries;
}

void remove_private_directory() {
  std::error_code ignored;
  std::filesystem::remove_all(private_directory, ignored);
}

[[noreturn]] void finding(const std::string& what, const std::vector<std::string>& args,
                          const std::string& err) {
  std::fprintf(stderr, "command_line: %s\n  args:", what.c_str());
  for (const auto& arg : args) std::fprintf(stderr, " [%s]", arg.c_str());
  std::fprintf(stderr, "\n  err: %s\n", err.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / "tentacles-fuzz-command-line-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) std::abort();
  private_directory = pattern;
  for (const auto& [name, content] : kFiles)
    std::ofstream(private_directory / name, std::ios::binary) << content;
  std::atexit(remove_private_directory);
  initial_listing = listing();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  std::vector<std::string> args(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      args.emplace_back();
    } else {
      args.back() += static_cast<char>(data[i]);
    }
  }
  if (args.size() > 64) return 0;
  for (auto& arg : args) {
    if (arg.find('/') != std::string::npos) return 0;
    if (kFiles.count(arg)) arg = (private_directory / arg).string();
  }

  std::ostringstream out, err;
  const int code = tentacles::cli::run_cli(args, out, err, tentacles::cli::RunMode::check_only);
  const std::string error = err.str();
  if (code != 0 && code != 2) finding("exit code " + std::to_string(code), args, error);
  if (code == 2) {
    if (error.empty() || error.back() != '\n' || error.find('\n') != error.size() - 1)
      finding("the error is not one line", args, error);
    for (std::size_t i = 0; i + 1 < error.size(); ++i)
      if (static_cast<unsigned char>(error[i]) < 0x20 || error[i] == 0x7f)
        finding("the error holds a control byte", args, error);
  }
  if (listing() != initial_listing) finding("the private directory changed", args, error);
  return 0;
}
