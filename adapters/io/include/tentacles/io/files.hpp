#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace tentacles::io {

/// Writes one whole file: an OutputSet of one (output_files.hpp) in the file's directory, which must exist.
/// Throws std::runtime_error naming the path on failure, and leaves nothing behind then.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// The most that read_file reads of a YAML file (a scenario or a map_server map's metadata) and of a picture
/// (PGM or PNG): 1 MiB and 256 MiB.
inline constexpr std::size_t kMaxYamlFileBytes = std::size_t{1} << 20;
inline constexpr std::size_t kMaxImageFileBytes = std::size_t{256} << 20;

/// Reads a whole regular file of at most `max_bytes` bytes. Throws std::runtime_error naming the path when it
/// cannot, when the path is not a regular file (a FIFO, a device such as /dev/zero, a socket or a directory:
/// such files are refused without waiting for data), or when the file holds more than `max_bytes` bytes.
std::string read_file(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace tentacles::io
