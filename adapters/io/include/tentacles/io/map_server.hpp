#pragma once

// ROS map_server maps: a YAML file of metadata plus a PGM or PNG picture, read with the semantics of
// map_server's image_loader (ROS 1, navigation/map_server/src/image_loader.cpp) so that a map loads here into
// the same cells it loads into under ROS.

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "tentacles/grid.hpp"
#include "tentacles/state.hpp"

namespace tentacles::io {

/// The YAML's fields. Every one but `mode` is required in the file.
struct MapServerMetadata {
  /// How a pixel becomes a cell value; see image_to_grid.
  enum class Mode { trinary, scale, raw };

  std::filesystem::path image;   // the picture; read_map_server_yaml resolves it against the YAML's folder
  double resolution = 0.0;       // [m/cell], finite and > 0
  Pose origin;                   // lower-left corner of the lower-left cell: x [m], y [m], yaw [rad]
  bool negate = false;           // true: white is occupied and black is free
  double occupied_thresh = 0.0;  // in [0, 1]; occupancy above it is occupied
  double free_thresh = 0.0;      // in [0, 1] and < occupied_thresh; occupancy below it is free
  Mode mode = Mode::trinary;
};

/// A decoded picture with 8 bits per sample, the form in which image_loader sees it.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;                   // 1 gray, 2 gray + alpha, 3 RGB, 4 RGBA
  std::vector<std::uint8_t> samples;  // row-major, row 0 at the TOP of the picture, channels interleaved
  bool has_alpha() const { return channels == 2 || channels == 4; }
};

/// Reads and checks a map_server YAML: `image` (a relative path is taken relative to the YAML's folder),
/// `resolution`, `origin` [x, y, yaw], `negate` (0/1/true/false), `occupied_thresh`, `free_thresh` and the
/// optional `mode` (trinary, scale or raw; default trinary). Other keys are ignored, as map_server ignores
/// them. Throws std::runtime_error with one line naming the file, the key and the bad value.
/// The file is read by read_file, at most kMaxYamlFileBytes; duplicate keys, at any depth, are errors
/// (map_server would take the first).
MapServerMetadata read_map_server_yaml(const std::filesystem::path& yaml_path);

/// read_map_server_yaml on a YAML text already in memory; `yaml_path` names it in messages and is the folder
/// against which a relative `image` is resolved.
MapServerMetadata parse_map_server_yaml(std::string_view text, const std::filesystem::path& yaml_path);

/// The YAML and the picture it names, as one grid. Throws std::runtime_error with one line naming the bad
/// file; errors about the picture also name the YAML that referenced it.
OccupancyGrid load_map_server(const std::filesystem::path& yaml_path);

/// The pure conversion, image_loader's rules. The grid is image.width x image.height cells with the
/// metadata's resolution and origin (yaw in origin.theta), and the picture flipped: grid row 0 is the
/// picture's bottom row. Per pixel, avg = the mean of its samples and occ = (255 - avg) / 255, with avg
/// replaced by 255 - avg first when negate is set. Then occ > occupied_thresh gives 100, occ < free_thresh
/// gives 0, and between them trinary gives -1 and scale gives 1 + 98 (occ - free_thresh) / (occupied_thresh -
/// free_thresh), truncated, or -1 when the pixel is fully transparent (alpha 0). Raw stores avg itself,
/// truncated to a byte (bytes above 127 read back as negative int8, as in nav_msgs/OccupancyGrid). Two of
/// image_loader's quirks are kept on purpose: in trinary mode alpha counts in the mean like a colour, and
/// gray + alpha counts as R = G = B = gray plus alpha (SDL's expansion). Throws std::runtime_error when the
/// image or the metadata is invalid.
OccupancyGrid image_to_grid(const Image& image, const MapServerMetadata& metadata);

/// PGM, binary (P5) or ASCII (P2), maxval 1..65535 (two bytes per sample, big-endian, above 255), '#'
/// comments in the header. Samples are scaled to 0..255 as v * 255 / maxval, truncated, like SDL_image for
/// maxval < 255.
Image read_pgm(const std::filesystem::path& path);

/// PNG of any bit depth and colour type. 16-bit samples keep their high byte and smaller depths are scaled
/// up, as SDL_image does; palettes become RGB; gamma and tRNS chunks are ignored.
Image read_png(const std::filesystem::path& path);

/// A PGM or PNG picture, told apart by its first bytes rather than its name.
Image read_image(const std::filesystem::path& path);

/// The read_* functions read the file with read_file (at most kMaxImageFileBytes) and decode it with these,
/// which take the file's bytes; `path` names the picture in messages. A picture of more than 1e9 pixels or
/// more than 1 GiB of decoded samples (width x height x channels) is refused, and so is a header that claims
/// more pixels than the data can hold (a PGM's raster must be all there; a PNG's pixel data cannot exceed
/// 1032 times its compressed bytes, deflate's largest expansion), all before the pixels are allocated.
Image decode_pgm(std::string_view bytes, const std::filesystem::path& path);
Image decode_png(std::string_view bytes, const std::filesystem::path& path);
Image decode_image(std::string_view bytes, const std::filesystem::path& path);

}  // namespace tentacles::io
