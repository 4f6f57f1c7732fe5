#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace tentacles::io {

/// Writes `content` to a temporary file beside `path` and renames it into place, so that a reader never sees
/// a half-written file. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file; throws std::runtime_error naming the path when it cannot.
std::string read_file(const std::filesystem::path& path);

}  // namespace tentacles::io
