// Fuzzes the PGM decoder (decode_pgm, the decoder of read_pgm, read_image and load_map_server) and
// image_to_grid on what it decodes, in every mode.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io_fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tentacles::fuzz::require;
  namespace io = tentacles::io;
  static const std::filesystem::path kFile = "fuzz/map.pgm";
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  io::Image image;
  try {
    image = io::decode_pgm(bytes, kFile);
  } catch (const std::runtime_error& error) {
    tentacles::fuzz::require_clear_error(error, kFile, true);
    return 0;
  }
  require(image.width >= 1 && image.height >= 1 && image.channels == 1, "a gray picture of at least 1 x 1");
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  require(image.samples.size() == pixels, "a sample per pixel");
  // Every pixel is in the file: at least one byte each (P5), or a digit and a separator (P2).
  require(pixels <= size, "no more pixels than bytes");
  tentacles::fuzz::require_grids_of(image, kFile);
  return 0;
}
