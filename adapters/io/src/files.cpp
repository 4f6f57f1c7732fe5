#include "tentacles/io/files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace tentacles::io {

namespace {

// Why a path that is not a regular file cannot be read.
std::string_view not_regular_reason(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "not a regular file (a FIFO)";
  if (S_ISCHR(mode)) return "not a regular file (a character device)";
  if (S_ISBLK(mode)) return "not a regular file (a block device)";
  if (S_ISSOCK(mode)) return "not a regular file (a socket)";
  return "not a regular file";
}

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() { ::close(fd_); }
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  const std::string& name = path.native();
  const auto cannot_read = [&](std::string_view why) {
    return std::runtime_error(fmt::format("{}: cannot read: {}", name, why));
  };
  const auto too_large = [&](std::string_view size) {
    return std::runtime_error(fmt::format(
        "{}: cannot read: {} bytes: the limit for this kind of file is {} bytes", name, size, max_bytes));
  };
  // The operating system would stop at the NUL and open another file.
  if (const auto nul = name.find('\0'); nul != std::string::npos) {
    // Nor may the NUL end this message: the name is cut there.
    throw std::runtime_error(
        fmt::format("{}\\0...: cannot read: the file name holds a NUL byte", name.substr(0, nul)));
  }
  // A FIFO would block until a writer comes, a device such as /dev/zero or /dev/urandom never ends: neither
  // is even opened.
  struct stat info {};
  if (::stat(name.c_str(), &info) != 0) throw cannot_read(std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw cannot_read(not_regular_reason(info.st_mode));
  // The path may have changed since: open without waiting for a FIFO's writer and check what was opened.
  const int fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw cannot_read(std::strerror(errno));
  const FileDescriptor file(fd);
  if (::fstat(file.get(), &info) != 0) throw cannot_read(std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw cannot_read(not_regular_reason(info.st_mode));
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) throw too_large(std::to_string(info.st_size));

  // The size is only a hint (files in /proc report 0, a file may grow while it is read): read until the end,
  // but never more than one byte past the limit.
  std::string content;
  content.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  while (content.size() <= max_bytes) {
    const std::size_t wanted = std::min(sizeof buffer, max_bytes + 1 - content.size());
    const ::ssize_t got = ::read(file.get(), buffer, wanted);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw cannot_read(std::strerror(errno));
    }
    if (got == 0) return content;
    content.append(buffer, static_cast<std::size_t>(got));
  }
  throw too_large("more than " + std::to_string(max_bytes));
}

}  // namespace tentacles::io
