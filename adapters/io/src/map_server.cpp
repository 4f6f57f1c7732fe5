#include "tentacles/io/map_server.hpp"

#include <fmt/format.h>
#include <png.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "tentacles/error.hpp"
#include "tentacles/io/files.hpp"
#include "yaml_input.hpp"

namespace tentacles::io {
namespace {

using detail::yaml_text;

// The grid refuses more cells than this; refusing such pictures up front keeps a lying header from making us
// allocate gigabytes first.
constexpr double kMaxPixels = 1e9;
// The most that a decoded picture may hold (width x height x channels, a byte each): 1 GiB, so that loading a
// map needs at most about twice this (the samples and the grid) besides the file.
constexpr std::size_t kMaxSampleBytes = std::size_t{1} << 30;
// Deflate's largest expansion: every 258 bytes it writes cost at least a length code and a distance code, 2
// bits. A PNG's pixel data can therefore be at most this many times the bytes that hold it.
constexpr std::uint64_t kDeflateMaxExpansion = 1032;

constexpr std::string_view kPngSignature = "\x89PNG\r\n\x1a\n";

// Rules shared by the YAML reader and image_to_grid, so that both say the same thing.
constexpr std::string_view kResolutionRule = "a finite number > 0";
constexpr std::string_view kThresholdRule = "a number in [0, 1]";

// Every error is one line: a stray newline from a library message or a file name must not split it.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

[[noreturn]] void fail(const std::filesystem::path& file, std::string_view what) {
  throw std::runtime_error(one_line(fmt::format("{}: {}", file.string(), what)));
}

// The first bytes of an unrecognised file, printable, so that the message shows what the file is instead.
std::string quote_start(std::string_view bytes, std::size_t count = 4) {
  std::string out = "\"";
  for (unsigned char c : bytes.substr(0, count)) {
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\')
      out += static_cast<char>(c);
    else
      out += fmt::format("\\x{:02x}", c);
  }
  return out + "\"";
}

bool is_pgm(std::string_view bytes) {
  return bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5');
}
bool is_png(std::string_view bytes) {
  return bytes.starts_with(kPngSignature);
}

void require_pixel_count(const std::filesystem::path& path, double width, double height) {
  if (width * height > kMaxPixels)
    fail(path, fmt::format("{} x {} pixels: too large, at most 1e9 pixels", width, height));
}

// --- PGM ---

class PgmDecoder {
  static constexpr unsigned long kAsciiSampleLimit = 1'000'000'000;

 public:
  PgmDecoder(std::string_view bytes, const std::filesystem::path& path) : bytes_(bytes), path_(path) {}

  Image decode() {
    const bool ascii = bytes_[1] == '2';
    position_ = 2;
    Image image;
    image.width = static_cast<int>(header_number("width", std::numeric_limits<int>::max()));
    image.height = static_cast<int>(header_number("height", std::numeric_limits<int>::max()));
    maxval_ = static_cast<unsigned>(header_number("maxval", 65535));
    require_pixel_count(path_, image.width, image.height);
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    image.channels = 1;
    if (ascii) {
      decode_ascii(image, pixels);
    } else {
      // The binary raster starts after exactly one whitespace byte: the next byte may itself be a pixel that
      // looks like whitespace.
      if (position_ < bytes_.size()) {
        if (!is_space(bytes_[position_]))
          fail(path_, fmt::format("bad header: maxval must be followed by one whitespace byte, got {}",
                                  quote_start(bytes_.substr(position_))));
        ++position_;
      }
      decode_binary(image, pixels);
    }
    return image;
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }

  // Whitespace and '#' comments, which run to the end of the line.
  void skip_space() {
    while (position_ < bytes_.size()) {
      if (is_space(bytes_[position_])) {
        ++position_;
      } else if (bytes_[position_] == '#') {
        while (position_ < bytes_.size() && bytes_[position_] != '\n' && bytes_[position_] != '\r')
          ++position_;
      } else {
        break;
      }
    }
  }

  // A decimal token; false, with the offending text in `token`, unless it is a whole number up to `limit`.
  bool read_number(unsigned long limit, unsigned long& value, std::string_view& token) {
    const std::size_t start = position_;
    value = 0;
    bool overflow = false;
    while (position_ < bytes_.size() && is_digit(bytes_[position_])) {
      value = value * 10 + static_cast<unsigned long>(bytes_[position_] - '0');
      // Clamped, so that a long run of digits cannot wrap around into a valid number.
      if (value > limit) {
        overflow = true;
        value = limit + 1;
      }
      ++position_;
    }
    std::size_t end = position_;
    while (end < bytes_.size() && !is_space(bytes_[end]) && end - start < 16) ++end;
    token = bytes_.substr(start, end - start);
    return position_ > start && end == position_ && !overflow;
  }

  unsigned long header_number(std::string_view field, unsigned long limit) {
    skip_space();
    if (position_ >= bytes_.size()) fail(path_, fmt::format("truncated header: no {}", field));
    unsigned long value = 0;
    std::string_view token;
    if (!read_number(limit, value, token) || value < 1)
      fail(path_, fmt::format("bad header: {} = {}: must be a whole number in 1..{}", field,
                              quote_start(token, token.size()), limit));
    return value;
  }

  // Scales a sample to 0..255 the way SDL_image does for maxval < 255, after checking it against maxval.
  std::uint8_t scaled(unsigned long sample, std::size_t index, int width) const {
    if (sample > maxval_)
      fail(path_, fmt::format("pixel at row {}, column {} = {}: must be <= maxval {}", index / width,
                              index % width, sample, maxval_));
    if (maxval_ == 255) return static_cast<std::uint8_t>(sample);
    return static_cast<std::uint8_t>(sample * 255 / maxval_);
  }

  void decode_ascii(Image& image, std::size_t pixels) {
    image.samples.reserve(std::min(pixels, bytes_.size() - position_));
    for (std::size_t i = 0; i < pixels; ++i) {
      skip_space();
      if (position_ >= bytes_.size()) fail(path_, fmt::format("truncated: {} of {} pixels", i, pixels));
      unsigned long sample = 0;
      std::string_view token;
      // Any whole number is read, so that one above maxval is reported as such by scaled().
      if (!read_number(kAsciiSampleLimit, sample, token))
        fail(path_, fmt::format("pixel at row {}, column {} = {}: must be a whole number in 0..{}",
                                i / image.width, i % image.width, quote_start(token, token.size()), maxval_));
      image.samples.push_back(scaled(sample, i, image.width));
    }
  }

  void decode_binary(Image& image, std::size_t pixels) {
    const std::size_t bytes_per_sample = maxval_ > 255 ? 2 : 1;
    const std::size_t available = (bytes_.size() - position_) / bytes_per_sample;
    if (available < pixels) fail(path_, fmt::format("truncated: {} of {} pixels", available, pixels));
    image.samples.resize(pixels);
    const auto* raster = reinterpret_cast<const unsigned char*>(bytes_.data() + position_);
    for (std::size_t i = 0; i < pixels; ++i) {
      const unsigned long sample = bytes_per_sample == 1
                                       ? raster[i]
                                       : (static_cast<unsigned long>(raster[2 * i]) << 8) | raster[2 * i + 1];
      image.samples[i] = scaled(sample, i, image.width);
    }
  }

  std::string_view bytes_;
  const std::filesystem::path& path_;
  std::size_t position_ = 0;
  unsigned long maxval_ = 255;
};

// --- PNG ---

// libpng reports errors by longjmp. Everything the decoder touches lives in this struct or in the caller's
// Image, never in automatic objects with destructors of the function that calls setjmp, so the jump skips no
// destructor.
struct PngSource {
  std::string_view bytes;
  std::size_t position = 0;
  bool truncated = false;
  char error[200] = {};
};

void png_read_from_memory(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (length > source->bytes.size() - source->position) {
    source->truncated = true;
    png_error(png, "file ends inside the PNG data");
  }
  std::memcpy(out, source->bytes.data() + source->position, length);
  source->position += length;
}

void png_on_error(png_structp png, png_const_charp message) {
  auto* source = static_cast<PngSource*>(png_get_error_ptr(png));
  std::snprintf(source->error, sizeof source->error, "%s", message);
  png_longjmp(png, 1);
}

// Warnings (a damaged ancillary chunk, an odd colour profile) do not change the pixels; SDL_image ignores
// them too.
void png_on_warning(png_structp, png_const_charp) {}

bool decode_png_into(PngSource& source, Image& image, std::vector<png_bytep>& rows) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &source, png_on_error, png_on_warning);
  if (png == nullptr) {
    std::snprintf(source.error, sizeof source.error, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(source.error, sizeof source.error, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &source, png_read_from_memory);
  // Ancillary chunks that change nothing here are skipped unread: their compressed text and colour profiles
  // would cost time and memory for nothing (PLTE and tRNS are kept: palette expansion uses them).
  // A negative count: every chunk but IHDR, PLTE, tRNS, IDAT and IEND.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_read_info(png, info);
  {
    // The header's size against the data that follows it, before anything is allocated: a few bytes must not
    // claim gigapixels. png_get_rowbytes is still the stored row, before the transformations below.
    const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
    if (static_cast<double>(width) * height > kMaxPixels) {
      std::snprintf(source.error, sizeof source.error, "%u x %u pixels: too large, at most 1e9 pixels", width,
                    height);
      png_destroy_read_struct(&png, &info, nullptr);
      return false;
    }
    const std::uint64_t stored_bytes = static_cast<std::uint64_t>(png_get_rowbytes(png, info)) * height;
    const std::uint64_t left = source.bytes.size() - source.position;
    if (stored_bytes > kDeflateMaxExpansion * left) {
      source.truncated = true;
      std::snprintf(source.error, sizeof source.error,
                    "%u x %u pixels need %llu bytes of pixel data, more than the %llu bytes after the header "
                    "can hold",
                    width, height, static_cast<unsigned long long>(stored_bytes),
                    static_cast<unsigned long long>(left));
      png_destroy_read_struct(&png, &info, nullptr);
      return false;
    }
  }
  // The transformations SDL_image applies before image_loader sees the pixels: 16 bits keep the high byte, 1,
  // 2 and 4 bits become bytes scaled to 0..255. Palettes become their colours (SDL would hand over the
  // indices). No gamma correction, no tRNS: image_loader averages the stored samples.
  const png_byte colour_type = png_get_color_type(png, info);
  png_set_strip_16(png);
  png_set_packing(png);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour_type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);

  const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  // The pixel count alone does not bound the decoded size: a PNG has up to 4 channels.
  if (static_cast<std::uint64_t>(width) * height * png_get_channels(png, info) > kMaxSampleBytes) {
    std::snprintf(source.error, sizeof source.error,
                  "%u x %u pixels x %u channels: too large, at most %zu bytes", width, height,
                  static_cast<unsigned>(png_get_channels(png, info)), kMaxSampleBytes);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.channels = png_get_channels(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  try {
    image.samples.resize(row_bytes * height);
    rows.resize(height);
  } catch (const std::bad_alloc&) {
    std::snprintf(source.error, sizeof source.error, "out of memory for %u x %u pixels", width, height);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = image.samples.data() + y * row_bytes;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

Image png_image(std::string_view bytes, const std::filesystem::path& path) {
  PngSource source;
  source.bytes = bytes;
  Image image;
  std::vector<png_bytep> rows;
  if (!decode_png_into(source, image, rows)) {
    if (source.truncated) fail(path, fmt::format("truncated PNG: {}", source.error));
    fail(path, fmt::format("bad PNG: {}", source.error));
  }
  return image;
}

[[noreturn]] void fail_not_an_image(const std::filesystem::path& path, std::string_view bytes,
                                    std::string_view expected) {
  if (bytes.empty()) fail(path, fmt::format("not a {} image (the file is empty)", expected));
  // Netpbm's other types (P1 to P7) get a hint where a PGM would do.
  if (expected != "PNG" && bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
    fail(path,
         fmt::format("not a {} image (starts with \"P{}\": only the grayscale PGM types P2 and P5 are read)",
                     expected, bytes[1]));
  fail(path, fmt::format("not a {} image (starts with {})", expected, quote_start(bytes)));
}

// --- YAML ---

class YamlFields {
 public:
  YamlFields(const std::filesystem::path& path, YAML::Node document)
      : path_(path), document_(std::move(document)) {}

  YAML::Node required(const char* key) const {
    YAML::Node node = document_[key];
    if (!node.IsDefined()) fail(path_, fmt::format("missing key '{}'", key));
    return node;
  }

  [[noreturn]] void bad(std::string_view key, const YAML::Node& value, std::string_view rule) const {
    fail(path_, fmt::format("{} = {}: must be {}", key, yaml_text(value), rule));
  }

  // A scalar that reads as a double; NaN and infinities (.nan, .inf) get through for the caller's range
  // check.
  double number(std::string_view key, const YAML::Node& node, std::string_view rule) const {
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) bad(key, node, rule);
    return value;
  }

  double threshold(const char* key) const {
    const YAML::Node node = required(key);
    const double value = number(key, node, kThresholdRule);
    if (!(value >= 0.0 && value <= 1.0)) bad(key, node, kThresholdRule);
    return value;
  }

 private:
  const std::filesystem::path& path_;
  YAML::Node document_;
};

YAML::Node parse_yaml(std::string_view text, const std::filesystem::path& path) {
  try {
    return detail::parse_yaml(text, path.string());
  } catch (const detail::YamlSyntaxError& error) {
    fail(path, fmt::format("invalid YAML at line {}, column {}: {}", error.line, error.column, error.what()));
  } catch (const std::runtime_error& error) {
    // A duplicate key: its name may hold a line break.
    throw std::runtime_error(one_line(error.what()));
  }
}

}  // namespace

// --- public ---

Image decode_pgm(std::string_view bytes, const std::filesystem::path& path) {
  if (!is_pgm(bytes)) fail_not_an_image(path, bytes, "PGM");
  return PgmDecoder(bytes, path).decode();
}

Image decode_png(std::string_view bytes, const std::filesystem::path& path) {
  if (!is_png(bytes)) fail_not_an_image(path, bytes, "PNG");
  return png_image(bytes, path);
}

Image decode_image(std::string_view bytes, const std::filesystem::path& path) {
  if (is_png(bytes)) return png_image(bytes, path);
  if (is_pgm(bytes)) return PgmDecoder(bytes, path).decode();
  fail_not_an_image(path, bytes, "PGM or PNG");
}

Image read_pgm(const std::filesystem::path& path) {
  return decode_pgm(read_file(path, kMaxImageFileBytes), path);
}

Image read_png(const std::filesystem::path& path) {
  return decode_png(read_file(path, kMaxImageFileBytes), path);
}

Image read_image(const std::filesystem::path& path) {
  return decode_image(read_file(path, kMaxImageFileBytes), path);
}

MapServerMetadata read_map_server_yaml(const std::filesystem::path& yaml_path) {
  return parse_map_server_yaml(read_file(yaml_path, kMaxYamlFileBytes), yaml_path);
}

MapServerMetadata parse_map_server_yaml(std::string_view text, const std::filesystem::path& yaml_path) {
  const YAML::Node document = parse_yaml(text, yaml_path);
  if (document.IsNull())
    fail(yaml_path,
         "empty: expected the keys image, resolution, origin, negate, occupied_thresh, free_thresh");
  if (!document.IsMap())
    fail(yaml_path,
         fmt::format("expected key: value pairs (image, resolution, ...), got {}", yaml_text(document)));
  const YamlFields fields(yaml_path, document);
  MapServerMetadata metadata;

  const YAML::Node image = fields.required("image");
  if (!image.IsScalar() || image.Scalar().empty()) fields.bad("image", image, "a non-empty file name");
  // map_server's rule: a relative image path is relative to the YAML's folder, not to the working directory.
  metadata.image = image.Scalar();
  if (metadata.image.is_relative()) metadata.image = yaml_path.parent_path() / metadata.image;

  const YAML::Node resolution = fields.required("resolution");
  metadata.resolution = fields.number("resolution", resolution, kResolutionRule);
  if (!(metadata.resolution > 0.0) || !std::isfinite(metadata.resolution))
    fields.bad("resolution", resolution, kResolutionRule);

  const YAML::Node origin = fields.required("origin");
  constexpr std::string_view kOriginRule = "a list of 3 numbers [x, y, yaw]";
  if (!origin.IsSequence() || origin.size() != 3) fields.bad("origin", origin, kOriginRule);
  double xyz[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string key = fmt::format("origin[{}]", i);
    xyz[i] = fields.number(key, origin[i], "a finite number");
    if (!std::isfinite(xyz[i])) fields.bad(key, origin[i], "a finite number");
  }
  metadata.origin = {xyz[0], xyz[1], xyz[2]};

  const YAML::Node negate = fields.required("negate");
  const std::string negate_text = negate.IsScalar() ? negate.Scalar() : std::string();
  if (negate_text == "1" || negate_text == "true" || negate_text == "True" || negate_text == "TRUE")
    metadata.negate = true;
  else if (negate_text == "0" || negate_text == "false" || negate_text == "False" || negate_text == "FALSE")
    metadata.negate = false;
  else
    fields.bad("negate", negate, "0, 1, true or false");

  metadata.occupied_thresh = fields.threshold("occupied_thresh");
  metadata.free_thresh = fields.threshold("free_thresh");
  if (!(metadata.free_thresh < metadata.occupied_thresh))
    fields.bad("free_thresh", document["free_thresh"],
               fmt::format("< occupied_thresh = {}", yaml_text(document["occupied_thresh"])));

  // The one optional key: map_server assumes trinary when it is absent, but a value it does not know is an
  // error.
  if (const YAML::Node mode = document["mode"]; mode.IsDefined()) {
    const std::string mode_text = mode.IsScalar() ? mode.Scalar() : std::string();
    if (mode_text == "trinary")
      metadata.mode = MapServerMetadata::Mode::trinary;
    else if (mode_text == "scale")
      metadata.mode = MapServerMetadata::Mode::scale;
    else if (mode_text == "raw")
      metadata.mode = MapServerMetadata::Mode::raw;
    else
      fields.bad("mode", mode, "trinary, scale or raw");
  }
  return metadata;
}

OccupancyGrid load_map_server(const std::filesystem::path& yaml_path) {
  const MapServerMetadata metadata = read_map_server_yaml(yaml_path);
  Image image;
  try {
    image = read_image(metadata.image);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(fmt::format("{} (referenced by {})", error.what(), yaml_path.string()));
  }
  try {
    return image_to_grid(image, metadata);
  } catch (const std::runtime_error& error) {
    fail(yaml_path, error.what());
  }
}

OccupancyGrid image_to_grid(const Image& image, const MapServerMetadata& m) {
  using Mode = MapServerMetadata::Mode;
  const auto bad = [](std::string_view field, auto value, std::string_view rule) {
    throw std::runtime_error(one_line(fmt::format("{} = {}: must be {}", field, value, rule)));
  };
  if (image.width < 1) bad("image.width", image.width, ">= 1");
  if (image.height < 1) bad("image.height", image.height, ">= 1");
  if (image.channels < 1 || image.channels > 4) bad("image.channels", image.channels, "1, 2, 3 or 4");
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  if (image.samples.size() != pixels * image.channels)
    bad("image.samples.size()", image.samples.size(),
        fmt::format("width x height x channels = {} x {} x {}", image.width, image.height, image.channels));
  if (!(m.resolution > 0.0) || !std::isfinite(m.resolution)) bad("resolution", m.resolution, kResolutionRule);
  if (!std::isfinite(m.origin.x)) bad("origin.x", m.origin.x, "a finite number");
  if (!std::isfinite(m.origin.y)) bad("origin.y", m.origin.y, "a finite number");
  if (!std::isfinite(m.origin.theta)) bad("origin.theta", m.origin.theta, "a finite number");
  if (!(m.occupied_thresh >= 0.0 && m.occupied_thresh <= 1.0))
    bad("occupied_thresh", m.occupied_thresh, kThresholdRule);
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= 1.0)) bad("free_thresh", m.free_thresh, kThresholdRule);
  if (!(m.free_thresh < m.occupied_thresh))
    bad("free_thresh", m.free_thresh, fmt::format("< occupied_thresh = {}", m.occupied_thresh));
  if (m.mode != Mode::trinary && m.mode != Mode::scale && m.mode != Mode::raw)
    bad("mode", static_cast<int>(m.mode), "trinary, scale or raw");

  OccupancyGrid grid;
  try {
    grid = OccupancyGrid(GridInfo{image.width, image.height, m.resolution, m.origin});
  } catch (const InvalidArgument& error) {
    throw std::runtime_error(one_line(error.what()));
  }
  const int channels = image.channels;
  // image_loader sees the picture through SDL, which expands gray + alpha to RGBA (gray, gray, gray, alpha).
  // It averages every channel in trinary mode ("to preserve existing behavior", alpha included) and the
  // colour channels only in the other modes.
  const bool alpha_counts = image.has_alpha() && m.mode == Mode::trinary;
  const int colour_samples = channels == 1 ? 1 : 3;
  const int averaged_samples = colour_samples + (alpha_counts ? 1 : 0);
  for (int row = 0; row < image.height; ++row) {
    // Picture row 0 is the top; grid row 0 is the bottom.
    const int grid_y = image.height - 1 - row;
    for (int column = 0; column < image.width; ++column) {
      const std::uint8_t* p =
          image.samples.data() + (static_cast<std::size_t>(row) * image.width + column) * channels;
      int sum = 0;
      if (channels == 1 || channels == 2)
        sum = colour_samples * p[0];
      else
        sum = p[0] + p[1] + p[2];
      // image_loader takes the last channel as alpha for every multi-channel picture, so an RGB pixel with
      // blue 0 would count as transparent; that is a bug, not a convention, and a picture without alpha is
      // opaque here.
      const int alpha = image.has_alpha() ? p[channels - 1] : 255;
      if (alpha_counts) sum += alpha;
      double average = sum / static_cast<double>(averaged_samples);
      if (m.negate) average = 255.0 - average;

      std::int8_t value;
      if (m.mode == Mode::raw) {
        // image_loader stores the byte into the int8 data: 128..255 wrap to negative.
        value = static_cast<std::int8_t>(static_cast<std::uint8_t>(average));
      } else {
        const double occupancy = (255.0 - average) / 255.0;
        if (occupancy > m.occupied_thresh) {
          value = OccupancyGrid::kOccupied;
        } else if (occupancy < m.free_thresh) {
          value = OccupancyGrid::kFree;
        } else if (m.mode == Mode::trinary || alpha == 0) {
          // image_loader's test is alpha < 1.0 on the 0..255 byte: only a fully transparent pixel is unknown.
          value = OccupancyGrid::kUnknown;
        } else {
          const double ratio = (occupancy - m.free_thresh) / (m.occupied_thresh - m.free_thresh);
          value = static_cast<std::int8_t>(static_cast<std::uint8_t>(1 + 98 * ratio));
        }
      }
      grid.set(column, grid_y, value);
    }
  }
  return grid;
}

}  // namespace tentacles::io
