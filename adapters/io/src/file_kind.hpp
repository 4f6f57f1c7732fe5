#pragma once

#include <sys/stat.h>

#include <string_view>

namespace tentacles::io {

/// What a file that is neither a regular file nor a directory is ("a FIFO", ...), or empty when it is one of
/// those two: the readers refuse such a file, and the writers never replace one with a regular file.
inline std::string_view special_file_kind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return {};
}

}  // namespace tentacles::io
