#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace tentacles::io {

/// Writes one whole file: an OutputSet of one (output_files.hpp) in the file's directory, which must exist.
/// Throws std::runtime_error naming the path on failure, and leaves nothing behind then.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file; throws std::runtime_error naming the path when it cannot.
std::string read_file(const std::filesystem::path& path);

}  // namespace tentacles::io
