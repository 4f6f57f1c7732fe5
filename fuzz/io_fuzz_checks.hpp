#pragma once

// What the io readers' fuzz targets check besides the sanitizers: a reader either returns what its contract
// promises or throws std::runtime_error with a message that starts with the file it names. Anything else
// (another exception, a message naming no file, a broken promise) aborts, which libFuzzer reports as a
// finding.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "tentacles/grid.hpp"
#include "tentacles/io/map_server.hpp"

namespace tentacles::fuzz {

inline void require(bool condition, std::string_view what) {
  if (condition) return;
  std::fprintf(stderr, "fuzz: broken promise: %.*s\n", static_cast<int>(what.size()), what.data());
  std::abort();
}

/// A reader's error: names `file` first; `one_line` where the reader promises a single line.
inline void require_clear_error(const std::runtime_error& error, const std::filesystem::path& file,
                                bool one_line) {
  const std::string message = error.what();
  require(message.rfind(file.string() + ": ", 0) == 0, "the message names the file first: " + message);
  if (one_line) require(message.find_first_of("\r\n") == std::string::npos, "one line: " + message);
}

/// The picture through image_to_grid in each mode, negated and not: the grid has the picture's size and only
/// the values of its mode.
inline void require_grids_of(const io::Image& image, const std::filesystem::path& file) {
  using Mode = io::MapServerMetadata::Mode;
  for (const Mode mode : {Mode::trinary, Mode::scale, Mode::raw}) {
    for (const bool negate : {false, true}) {
      io::MapServerMetadata metadata;
      metadata.image = file;
      metadata.resolution = 0.05;
      metadata.negate = negate;
      metadata.occupied_thresh = 0.65;
      metadata.free_thresh = 0.196;
      metadata.mode = mode;
      const OccupancyGrid grid = io::image_to_grid(image, metadata);
      require(grid.width() == image.width && grid.height() == image.height,
              "the grid has the picture's size");
      for (const std::int8_t cell : grid.data()) {
        if (mode == Mode::trinary)
          require(cell == OccupancyGrid::kUnknown || cell == OccupancyGrid::kFree ||
                      cell == OccupancyGrid::kOccupied,
                  "trinary cells are -1, 0 or 100");
        else if (mode == Mode::scale)
          require(cell >= -1 && cell <= 100, "scale cells are in -1..100");
      }
    }
  }
}

}  // namespace tentacles::fuzz
