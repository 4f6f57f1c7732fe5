// Fuzzes the PNG decoder (decode_png, the decoder of read_png, read_image and load_map_server) and
// image_to_grid on what it decodes, in every mode.

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "io_fuzz_checks.hpp"

namespace {

// libFuzzer's mutations break chunk CRCs, and libpng stops at the first bad one: every chunk gets its CRC
// anew, so that the fuzzer gets through to the decoding behind them. (Bad CRCs have their own test.)
std::string with_chunk_crcs(std::string_view bytes) {
  std::string out(bytes);
  std::size_t at = 8;  // after the signature
  while (out.size() - at >= 12 && at <= out.size()) {
    const auto byte = [&](std::size_t i) {
      return static_cast<std::uint32_t>(static_cast<unsigned char>(out[i]));
    };
    const std::uint32_t length = byte(at) << 24 | byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
    if (length > out.size() - at - 12) break;
    const std::uint32_t crc = static_cast<std::uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(out.data() + at + 4), static_cast<uInt>(length + 4)));
    const std::size_t crc_at = at + 8 + length;
    for (int i = 0; i < 4; ++i) out[crc_at + i] = static_cast<char>(crc >> (24 - 8 * i));
    at = crc_at + 4;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tentacles::fuzz::require;
  namespace io = tentacles::io;
  static const std::filesystem::path kFile = "fuzz/map.png";
  const std::string bytes = with_chunk_crcs(std::string_view(reinterpret_cast<const char*>(data), size));
  io::Image image;
  try {
    image = io::decode_png(bytes, kFile);
  } catch (const std::runtime_error& error) {
    tentacles::fuzz::require_clear_error(error, kFile, true);
    return 0;
  }
  require(image.width >= 1 && image.height >= 1 && image.channels >= 1 && image.channels <= 4,
          "a picture of at least 1 x 1 with 1 to 4 channels");
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  require(image.samples.size() == pixels * image.channels, "a sample per pixel and channel");
  // Deflate's bound, for the smallest pixels (1 bit): the header cannot claim more than the data holds.
  require(pixels / 8 <= 1032 * size, "no more pixels than the data can hold");
  tentacles::fuzz::require_grids_of(image, kFile);
  return 0;
}
