// Fuzzes the map_server YAML reader (parse_map_server_yaml, the reader of read_map_server_yaml and
// load_map_server), then image_to_grid with what it accepted, on a picture of each kind.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "io_fuzz_checks.hpp"

namespace {

using tentacles::fuzz::require;
namespace io = tentacles::io;

const std::filesystem::path kFile = "fuzz/map.yaml";

// 2 x 2 pictures with 1 to 4 channels, the samples spread over 0..255.
std::vector<io::Image> pictures() {
  std::vector<io::Image> out;
  for (int channels = 1; channels <= 4; ++channels) {
    io::Image image;
    image.width = 2;
    image.height = 2;
    image.channels = channels;
    for (int i = 0; i < 4 * channels; ++i) image.samples.push_back(static_cast<std::uint8_t>(i * 255 / 15));
    out.push_back(image);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  io::MapServerMetadata m;
  try {
    m = io::parse_map_server_yaml(text, kFile);
  } catch (const std::runtime_error& error) {
    tentacles::fuzz::require_clear_error(error, kFile, true);
    return 0;
  }
  require(std::isfinite(m.resolution) && m.resolution > 0.0, "resolution finite and > 0");
  require(std::isfinite(m.origin.x) && std::isfinite(m.origin.y) && std::isfinite(m.origin.theta),
          "origin finite");
  require(m.free_thresh >= 0.0 && m.free_thresh < m.occupied_thresh && m.occupied_thresh <= 1.0,
          "0 <= free_thresh < occupied_thresh <= 1");
  require(!m.image.empty() && (m.image.is_absolute() || m.image.string().starts_with("fuzz/")),
          "a relative image is resolved against the YAML's folder");
  static const std::vector<io::Image> kPictures = pictures();
  for (const io::Image& picture : kPictures) {
    try {
      const tentacles::OccupancyGrid grid = io::image_to_grid(picture, m);
      require(grid.width() == 2 && grid.height() == 2, "the grid has the picture's size");
      require(grid.resolution() == m.resolution, "the grid has the YAML's resolution");
    } catch (const std::runtime_error& error) {
      // The core's grid may refuse what the YAML reader cannot know about; the message is still one line.
      require(std::string_view(error.what()).find('\n') == std::string_view::npos, "one line");
    }
  }
  return 0;
}
