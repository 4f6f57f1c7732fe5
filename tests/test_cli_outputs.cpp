// The tool's outputs are whole: written all together or not at all, never through a link or into a special
// file, and a signal at any moment leaves the output directory as it was. Each test runs the real binary.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_command.hpp"

namespace tentacles {
namespace {

namespace fs = std::filesystem;
using test::count_lines;
using test::read_text;
using test::run_tentacles;

const std::string kScenarios = TENTACLES_SOURCE_DIR "/scenarios/";

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Every entry under `root`: its relative path, its type and, for a regular file, its bytes; a link's target.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> entries;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string name = entry.path().lexically_relative(root).string();
    if (entry.is_symlink())
      entries[name] = "link to " + fs::read_symlink(entry.path()).string();
    else if (entry.is_regular_file())
      entries[name] = "file: " + read_text(entry.path());
    else if (entry.is_directory())
      entries[name] = "directory";
    else
      entries[name] = "special";
  }
  return entries;
}

std::string names_of(const std::map<std::string, std::string>& entries) {
  std::string names;
  for (const auto& [name, unused] : entries) names += name + " ";
  return names;
}

mode_t type_of(const fs::path& path) {
  struct stat info {};
  EXPECT_EQ(::lstat(path.c_str(), &info), 0) << path;
  return info.st_mode & S_IFMT;
}

// Forks the tool with its standard output and error in `log`. When `gate` is a pipe's read end, the child
// waits for a byte on it before it runs the tool, so that the caller knows its pid first.
pid_t fork_tentacles(const std::vector<std::string>& args, const fs::path& log, int gate = -1) {
  std::vector<std::string> words = {TENTACLES_CLI_PATH};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::dup2(null, 0);
    char go = 0;
    if (gate >= 0 && ::read(gate, &go, 1) != 1) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits until the tool's main() has blocked the stopping signals, so that a signal sent after that is the
// tool's to handle (before it, the default action would end the process).
void wait_until_signals_are_blocked(pid_t pid) {
  // SigBlk in /proc/<pid>/status is the main thread's mask, in hexadecimal; SIGINT is bit 1.
  for (int attempt = 0; attempt < 20000; ++attempt) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line))
      if (line.rfind("SigBlk:", 0) == 0 &&
          (std::stoull(line.substr(7), nullptr, 16) & (1ull << (SIGINT - 1))))
        return;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ADD_FAILURE() << "the tool never blocked SIGINT";
}

fs::path log_path(const std::string& name) {
  return fs::temp_directory_path() / ("tentacles-" + name + "-" + std::to_string(::getpid()) + ".log");
}

TEST(CliOutputs, ASymlinkAtAnyPredictableNameIsNotFollowed) {
  const auto dir = test::fresh_directory("outputs-symlinks");
  const auto out = dir / "out", victim = dir / "victim.txt";
  fs::create_directories(out);
  write_text(victim, "precious");
  // A link at each final name, and at each name that a writer could predict: <name>.tmp-<pid> (what the tool
  // once used) and <name>.tmp, for the pid that the tool runs as.
  const std::vector<std::string> names = {"plan.json", "plan.png", "plan.svg"};
  int gate[2];
  ASSERT_EQ(::pipe(gate), 0);
  const auto log = log_path("symlinks");
  const pid_t pid = fork_tentacles(
      {"plan", "--scenario", kScenarios + "corridor.yaml", "--out", out.string()}, log, gate[0]);
  ::close(gate[0]);
  for (const auto& name : names)
    for (const std::string& planted : {name, name + ".tmp", name + ".tmp-" + std::to_string(pid), "." + name})
      fs::create_symlink(victim, out / planted);
  const auto planted = snapshot(out);
  ASSERT_EQ(::write(gate[1], "g", 1), 1);
  ::close(gate[1]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const std::string output = read_text(log);
  fs::remove(log);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  EXPECT_EQ(read_text(victim), "precious");
  for (const auto& name : names) EXPECT_EQ(type_of(out / name), S_IFREG) << name << ": the link is replaced";
  EXPECT_NE(read_text(out / "plan.json").find("\"status\""), std::string::npos);
  // The other links are as they were, and nothing else was made: no staging directory or temporary is left.
  auto after = snapshot(out);
  for (const auto& name : names) after[name] = planted.at(name);
  EXPECT_EQ(after, planted) << names_of(after);
  fs::remove_all(dir);
}

TEST(CliOutputs, NewFilesHaveMode0644LessTheUmask) {
  const auto dir = test::fresh_directory("outputs-umask");
  for (const auto& [umask, mode] : {std::pair{"022", fs::perms(0644)}, std::pair{"077", fs::perms(0600)}}) {
    const auto r = test::run_tentacles_in_shell(
        std::string("umask ") + umask + "; ",
        {"pattern", "--format", "svg", "-o", (dir / (std::string(umask) + ".svg")).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(fs::status(dir / (std::string(umask) + ".svg")).permissions(), mode) << umask;
  }
  fs::remove_all(dir);
}

// A socket bound at `path`: a special file that any user can make (a device node needs root). The test never
// names a real device such as /dev/null as an output: a writer that replaced it would break the machine.
void make_socket(const fs::path& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(path.string().size(), sizeof address.sun_path);
  std::strcpy(address.sun_path, path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  ::close(fd);
}

TEST(CliOutputs, SpecialFilesAreRefusedAndLeftAsTheyWere) {
  const auto dir = test::fresh_directory("outputs-special");
  const auto fifo = dir / "pattern.json", socket = dir / "socket.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  make_socket(socket);
  fs::create_symlink(fifo, dir / "fifo-link.json");
  fs::create_symlink("/dev/null", dir / "device-link.json");
  // fd 1 is the pipe that run_tentacles reads.
  for (const fs::path& target :
       {fifo, socket, dir / "fifo-link.json", dir / "device-link.json", fs::path("/proc/self/fd/1")}) {
    const auto r = run_tentacles({"pattern", "--format", "json", "-o", target.string()});
    EXPECT_EQ(r.exit_code, 2) << target << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(target.string() + ": cannot write: is "), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 100);
  }
  EXPECT_EQ(type_of(fifo), S_IFIFO);
  EXPECT_EQ(type_of(socket), S_IFSOCK);
  EXPECT_EQ(type_of(dir / "fifo-link.json"), S_IFLNK);
  EXPECT_EQ(type_of(dir / "device-link.json"), S_IFLNK);
  EXPECT_EQ(type_of("/dev/null"), S_IFCHR);
  // A FIFO among a command's outputs stops it before any work, with nothing written.
  const auto out = dir / "out";
  fs::create_directories(out);
  ASSERT_EQ(::mkfifo((out / "run.json").c_str(), 0644), 0);
  const auto before = snapshot(dir);
  const auto r =
      run_tentacles({"simulate", "--scenario", kScenarios + "corridor.yaml", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("run.json: cannot write: is a FIFO"), std::string::npos) << r.err;
  EXPECT_EQ(type_of(out / "run.json"), S_IFIFO);
  EXPECT_EQ(snapshot(dir), before);
  fs::remove_all(dir);
}

TEST(CliOutputs, DashWritesOneFileToStandardOutput) {
  const auto json = run_tentacles({"pattern", "--format", "json", "-o", "-"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out)["tentacles"].size(), 81u);
  const auto png = run_tentacles({"pattern", "--format", "png", "-o", "-"});
  ASSERT_EQ(png.exit_code, 0) << png.err;
  ASSERT_GT(png.out.size(), 8u);
  EXPECT_EQ(png.out.substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists("-"));
}

TEST(CliOutputs, ADirectoryNamedLikeAnOutputFailsThePlanWithNothingWritten) {
  const auto dir = test::fresh_directory("outputs-directory");
  const auto out = dir / "out";
  fs::create_directories(out / "plan.svg");
  write_text(out / "plan.json", "old plan");
  const auto before = snapshot(dir);
  const auto r = run_tentacles({"plan", "--scenario", kScenarios + "corridor.yaml", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("plan.svg: cannot write: is a directory"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(dir), before);
  fs::remove_all(dir);
}

TEST(CliOutputs, AFullDiskPartWayLeavesTheOldOutputsAndNothingNew) {
  // RLIMIT_FSIZE (ulimit -f, in 512-byte blocks) lets the corridor plan's JSON (~100 kB) and PNG (~140 kB)
  // through and stops its SVG (~1.1 MB) part way, as a full disk would; SIGXFSZ ignored, write() fails.
  const auto dir = test::fresh_directory("outputs-full");
  const auto out = dir / "out";
  fs::create_directories(out);
  write_text(out / "plan.json", "old plan");
  write_text(out / "keep.txt", "unrelated");
  const auto before = snapshot(dir);
  const auto r = test::run_tentacles_in_shell(
      "ulimit -f 1000; trap '' XFSZ; ",
      {"plan", "--scenario", kScenarios + "corridor.yaml", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("plan.svg: cannot write: File too large"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(dir), before) << names_of(snapshot(dir));
  // The same into a directory that did not exist: it is not left behind.
  const auto fresh = dir / "new" / "deeper";
  const auto again = test::run_tentacles_in_shell(
      "ulimit -f 1000; trap '' XFSZ; ",
      {"plan", "--scenario", kScenarios + "corridor.yaml", "--out", fresh.string()});
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_EQ(snapshot(dir), before) << names_of(snapshot(dir));
  fs::remove_all(dir);
}

struct Interruption {
  std::string name;
  std::vector<std::string> args;         // without --out
  std::vector<std::string> old_outputs;  // files of the command that are there beforehand, to be kept
};

void PrintTo(const Interruption& interruption, std::ostream* os) {
  *os << interruption.name;
}

class CliInterrupted : public ::testing::TestWithParam<Interruption> {};

// Signals at seeded delays through the run (while it plans, drives, draws and stages its files), into an
// output directory that exists with older outputs, and into one that does not: the directory is as it was,
// and the tool exits with 130.
TEST_P(CliInterrupted, AtAnyMomentLeavesTheOutputDirectoryAsItWas) {
  const Interruption& command = GetParam();
  const auto dir = test::fresh_directory("interrupted-" + command.name);
  std::mt19937 random(1009);
  std::uniform_real_distribution<double> delay(0.0, 0.9);
  const std::vector<int> signals = {SIGINT, SIGINT, SIGINT, SIGTERM, SIGHUP};
  for (std::size_t i = 0; i < signals.size(); ++i) {
    const bool existing = i % 2 == 0;
    const auto out = dir / ("out" + std::to_string(i));
    if (existing) {
      fs::create_directories(out);
      write_text(out / "keep.txt", "unrelated");
      for (const auto& name : command.old_outputs) write_text(out / name, "older " + name);
    }
    const auto before = snapshot(dir);
    std::vector<std::string> args = command.args;
    args.insert(args.end(), {"--out", out.string()});
    const auto log = log_path("interrupted");
    const pid_t pid = fork_tentacles(args, log);
    wait_until_signals_are_blocked(pid);
    const double seconds = delay(random);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    ASSERT_EQ(::kill(pid, signals[i]), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const std::string output = read_text(log);
    fs::remove(log);
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << signals[i] << " after " << seconds << " s: " << output;
    EXPECT_EQ(WEXITSTATUS(status), 130)
        << "signal " << signals[i] << " after " << seconds << " s: " << output;
    EXPECT_NE(output.find("tentacles: interrupted by SIG"), std::string::npos) << output;
    EXPECT_EQ(snapshot(dir), before) << "signal " << signals[i] << " after " << seconds
                                     << " s, left: " << names_of(snapshot(dir));
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    LongCommands, CliInterrupted,
    ::testing::Values(Interruption{"demo", {"demo"}, {"summary.json", "set0-modified.png"}},
                      Interruption{"corridor",
                                   {"corridor", "--scenario", kScenarios + "corridor.yaml", "--runs", "12"},
                                   {"corridor.md"}},
                      Interruption{"sweep",
                                   {"sweep", "--maps", "40", "--resolution", "0.1", "--jobs", "2"},
                                   {"sweep.csv", "summary.md"}},
                      Interruption{"safety", {"safety", "--cases", "40", "--jobs", "2"}, {"safety.csv"}}),
    [](const ::testing::TestParamInfo<Interruption>& info) { return info.param.name; });

}  // namespace
}  // namespace tentacles
