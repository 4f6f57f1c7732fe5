// The ROS map_server loader. Every expected cell value below is worked out by hand from image_loader's rules
// (occ = (255 - avg) / 255; > occupied_thresh -> 100, < free_thresh -> 0, else -1 or the scale value), with
// the arithmetic in the comments, never taken from the code under test.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tentacles/io/files.hpp"
#include "tentacles/io/map_server.hpp"

namespace tentacles::io {
namespace {

namespace fs = std::filesystem;
using Mode = MapServerMetadata::Mode;

const fs::path kBenchmarks = TENTACLES_BENCHMARKS_DIR;

// --- helpers ---

Image make_image(int width, int height, int channels, std::vector<std::uint8_t> samples) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.samples = std::move(samples);
  return image;
}

MapServerMetadata make_metadata(Mode mode = Mode::trinary, bool negate = false, double occupied_thresh = 0.65,
                                double free_thresh = 0.196) {
  MapServerMetadata m;
  m.image = "unused.pgm";
  m.resolution = 0.5;
  m.origin = {1.0, 2.0, 0.0};
  m.negate = negate;
  m.occupied_thresh = occupied_thresh;
  m.free_thresh = free_thresh;
  m.mode = mode;
  return m;
}

// The grid's cells in picture order (top row first), to compare with expectations written as the picture is.
std::vector<int> in_picture_order(const OccupancyGrid& grid) {
  std::vector<int> values;
  for (int y = grid.height() - 1; y >= 0; --y)
    for (int x = 0; x < grid.width(); ++x) values.push_back(grid.at(x, y));
  return values;
}

std::string bytes_of(std::initializer_list<int> values) {
  std::string out;
  for (int v : values) out += static_cast<char>(v);
  return out;
}

using Keys = std::vector<std::pair<std::string, std::string>>;

Keys default_keys() {
  return {{"image", "map.pgm"}, {"resolution", "0.5"},       {"origin", "[1.0, 2.0, 0.0]"},
          {"negate", "0"},      {"occupied_thresh", "0.65"}, {"free_thresh", "0.196"}};
}

Keys with(Keys keys, const std::string& key, const std::string& value) {
  for (auto& [k, v] : keys)
    if (k == key) {
      v = value;
      return keys;
    }
  keys.emplace_back(key, value);
  return keys;
}

Keys without(Keys keys, const std::string& key) {
  std::erase_if(keys, [&](const auto& entry) { return entry.first == key; });
  return keys;
}

std::string yaml_of(const Keys& keys) {
  std::string out;
  for (const auto& [key, value] : keys) out += key + ": " + value + "\n";
  return out;
}

// The 3 x 2 picture of the threshold test, as a binary PGM: top row 89 90 205, bottom row 206 0 254.
const std::string kThresholdPgm = "P5\n3 2\n255\n" + bytes_of({89, 90, 205, 206, 0, 254});

// Each test writes its files into its own folder under the system's temporary directory.
class MapServerFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("tentacles-map-server-" + std::to_string(::getpid()) + "-" +
                                        info->test_suite_name() + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  fs::path write(const std::string& name, const std::string& content) const {
    const fs::path path = dir_ / name;
    std::ofstream out(path, std::ios::binary);
    out << content;
    return path;
  }

  // libpng's simplified writer; the loader reads with libpng's low-level API and SDL_image's transformations.
  template <typename Sample>
  fs::path write_png(const std::string& name, int width, int height, png_uint_32 format,
                     const std::vector<Sample>& samples) const {
    const fs::path path = dir_ / name;
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = format;
    EXPECT_NE(png_image_write_to_file(&image, path.c_str(), 0, samples.data(), 0, nullptr), 0)
        << image.message;
    return path;
  }

  // The message of the runtime_error that loading `yaml_name` throws, or "" when nothing is thrown.
  std::string load_error(const std::string& yaml_name) const {
    try {
      load_map_server(dir_ / yaml_name);
    } catch (const std::runtime_error& error) {
      return error.what();
    }
    return "";
  }

  fs::path dir_;
};

// --- image_to_grid: the conversion ---

TEST(ImageToGrid, TrinaryThresholdsAndTheVerticalFlip) {
  // occupied_thresh 0.65, free_thresh 0.196:
  //   89: occ = 166/255 = 0.6510 > 0.65 -> 100      90: occ = 165/255 = 0.6471 -> -1
  //  205: occ =  50/255 = 0.19608, not < 0.196 -> -1 (map_saver's unknown grey)
  //  206: occ =  49/255 = 0.1922 < 0.196 -> 0         0: occ = 1 -> 100     254: occ = 1/255 -> 0
  const Image image = make_image(3, 2, 1, {89, 90, 205, 206, 0, 254});
  const OccupancyGrid grid = image_to_grid(image, make_metadata());
  ASSERT_EQ(grid.width(), 3);
  ASSERT_EQ(grid.height(), 2);
  // Grid row 0 is the picture's bottom row (206 0 254).
  EXPECT_EQ(grid.at(0, 0), 0);
  EXPECT_EQ(grid.at(1, 0), 100);
  EXPECT_EQ(grid.at(2, 0), 0);
  // Grid row 1 is the picture's top row (89 90 205).
  EXPECT_EQ(grid.at(0, 1), 100);
  EXPECT_EQ(grid.at(1, 1), -1);
  EXPECT_EQ(grid.at(2, 1), -1);
}

TEST(ImageToGrid, NegateMakesWhiteOccupied) {
  // With negate, avg becomes 255 - avg, so occ = v / 255:
  //   166: 0.6510 -> 100    165: 0.6471 -> -1    50: 0.19608 -> -1
  //    49: 0.1922 -> 0      255: 1 -> 100          0: 0 -> 0
  const Image image = make_image(3, 2, 1, {166, 165, 50, 49, 255, 0});
  const OccupancyGrid grid = image_to_grid(image, make_metadata(Mode::trinary, /*negate=*/true));
  EXPECT_EQ(in_picture_order(grid), (std::vector<int>{100, -1, -1, 0, 100, 0}));
  // And without negate the same picture reads the other way round: 166 -> occ 89/255 = 0.349 -> -1,
  // 50 -> 205/255 -> 100, 49 -> 100, 255 -> 0, 0 -> 100.
  EXPECT_EQ(in_picture_order(image_to_grid(image, make_metadata())),
            (std::vector<int>{-1, -1, 100, 100, 0, 100}));
}

TEST(ImageToGrid, ScaleModeMapsTheBandBetweenTheThresholdsTo1To99) {
  // 1 + 98 (occ - 0.196) / (0.65 - 0.196), truncated:
  //    89: occ 0.6510 > 0.65 -> 100
  //    90: occ 165/255 = 0.647059: ratio 0.451059/0.454 = 0.993522 -> 1 + 97.365 = 98.365 -> 98
  //   128: occ 127/255 = 0.498039: ratio 0.302039/0.454 = 0.665285 -> 1 + 65.198 -> 66
  //   205: occ 0.196078: ratio 0.0000784/0.454 = 0.000173 -> 1.017 -> 1
  //   206: occ 0.1922 < 0.196 -> 0
  const Image image = make_image(5, 1, 1, {89, 90, 128, 205, 206});
  EXPECT_EQ(in_picture_order(image_to_grid(image, make_metadata(Mode::scale))),
            (std::vector<int>{100, 98, 66, 1, 0}));

  // Thresholds 1 and 0: value = 1 + 98 occ, and neither threshold is ever passed strictly.
  //   0: occ 1 -> 99    51: occ 0.8 -> 79.4 -> 79    204: occ 0.2 -> 20.6 -> 20    255: occ 0 -> 1
  const Image ramp = make_image(4, 1, 1, {0, 51, 204, 255});
  EXPECT_EQ(in_picture_order(image_to_grid(ramp, make_metadata(Mode::scale, false, 1.0, 0.0))),
            (std::vector<int>{99, 79, 20, 1}));
}

TEST(ImageToGrid, ScaleModeUnknownOnlyWhereFullyTransparent) {
  // Gray + alpha; in scale mode alpha is not averaged, so gray 128 is occ 0.498 -> 66 as above.
  // image_loader's test is `alpha < 1.0` on the 0..255 byte: only alpha 0 is unknown, and only between the
  // thresholds.
  const Image image = make_image(5, 1, 2, {128, 255, 128, 254, 128, 0, 0, 0, 254, 0});
  EXPECT_EQ(in_picture_order(image_to_grid(image, make_metadata(Mode::scale))),
            (std::vector<int>{66, 66, -1, 100, 0}));
}

TEST(ImageToGrid, ColourChannelsAreAveraged) {
  // RGB, trinary: (255,0,0) avg 85, occ 170/255 = 0.667 -> 100; (255,255,0) avg 170, occ 0.333 -> -1;
  // (255,255,108) avg 206, occ 49/255 -> 0; (0,0,255) avg 85 -> 100.
  const Image rgb = make_image(4, 1, 3, {255, 0, 0, 255, 255, 0, 255, 255, 108, 0, 0, 255});
  EXPECT_EQ(in_picture_order(image_to_grid(rgb, make_metadata())), (std::vector<int>{100, -1, 0, 100}));
  // Scale: (255,255,0) occ 85/255 = 0.333333: ratio 0.137333/0.454 = 0.302496 -> 1 + 29.645 -> 30. (ROS 1
  // would say -1 here: it takes blue, 0, for alpha in an RGB picture. An RGB picture is opaque here.)
  EXPECT_EQ(in_picture_order(image_to_grid(rgb, make_metadata(Mode::scale))),
            (std::vector<int>{100, 30, 0, 100}));
}

TEST(ImageToGrid, TrinaryModeAveragesAlphaInLikeImageLoader) {
  // image_loader "preserves existing behaviour": in trinary mode alpha is one more channel in the mean.
  // RGBA (60,60,60,255): avg (180 + 255)/4 = 108.75, occ 146.25/255 = 0.5735 -> -1; without alpha it is
  // avg 60, occ 195/255 = 0.765 -> 100, which is what scale mode says. (0,0,0,0): avg 0 -> 100 either way.
  const Image rgba = make_image(2, 1, 4, {60, 60, 60, 255, 0, 0, 0, 0});
  EXPECT_EQ(in_picture_order(image_to_grid(rgba, make_metadata())), (std::vector<int>{-1, 100}));
  EXPECT_EQ(in_picture_order(image_to_grid(rgba, make_metadata(Mode::scale))), (std::vector<int>{100, 100}));
  // Gray + alpha is RGBA (g,g,g,a) to SDL: (60,255) -> (180 + 255)/4 -> -1; (254,255) -> 1017/4 = 254.25,
  // occ 0.0029 -> 0; (254,0) -> 762/4 = 190.5, occ 64.5/255 = 0.253 -> -1.
  const Image gray_alpha = make_image(3, 1, 2, {60, 255, 254, 255, 254, 0});
  EXPECT_EQ(in_picture_order(image_to_grid(gray_alpha, make_metadata())), (std::vector<int>{-1, 0, -1}));
  // And plain RGB (60,60,60) has no alpha to average: occ 0.765 -> 100.
  EXPECT_EQ(in_picture_order(image_to_grid(make_image(1, 1, 3, {60, 60, 60}), make_metadata())),
            (std::vector<int>{100}));
}

TEST(ImageToGrid, RawModeStoresThePixelValue) {
  // The byte goes into the int8 cell as it is: 200 -> -56, 255 -> -1.
  const Image gray = make_image(6, 1, 1, {0, 1, 100, 101, 200, 255});
  EXPECT_EQ(in_picture_order(image_to_grid(gray, make_metadata(Mode::raw))),
            (std::vector<int>{0, 1, 100, 101, -56, -1}));
  // Negate first: 255 254 155 154 55 0 -> -1 -2 -101 -102 55 0.
  EXPECT_EQ(in_picture_order(image_to_grid(gray, make_metadata(Mode::raw, true))),
            (std::vector<int>{-1, -2, -101, -102, 55, 0}));
  // RGB (1,2,2): avg 5/3 = 1.67 -> 1; negated 253.33 -> 253 -> -3. RGBA (10,20,30,0): alpha is not averaged
  // and does not make the cell unknown: 20.
  const Image colour = make_image(1, 1, 3, {1, 2, 2});
  EXPECT_EQ(in_picture_order(image_to_grid(colour, make_metadata(Mode::raw))), (std::vector<int>{1}));
  EXPECT_EQ(in_picture_order(image_to_grid(colour, make_metadata(Mode::raw, true))), (std::vector<int>{-3}));
  EXPECT_EQ(in_picture_order(image_to_grid(make_image(1, 1, 4, {10, 20, 30, 0}), make_metadata(Mode::raw))),
            (std::vector<int>{20}));
}

TEST(ImageToGrid, OriginAndResolutionPlaceTheCells) {
  const OccupancyGrid grid = image_to_grid(make_image(3, 2, 1, {0, 0, 0, 0, 0, 0}), make_metadata());
  EXPECT_EQ(grid.resolution(), 0.5);
  EXPECT_EQ(grid.info().origin.x, 1.0);
  EXPECT_EQ(grid.info().origin.y, 2.0);
  double x = 0.0, y = 0.0;
  grid.cell_centre(2, 1, x, y);  // (1 + 2.5 * 0.5, 2 + 1.5 * 0.5)
  EXPECT_DOUBLE_EQ(x, 2.25);
  EXPECT_DOUBLE_EQ(y, 2.75);
}

TEST(ImageToGrid, RejectsInconsistentInput) {
  EXPECT_THROW(image_to_grid(make_image(3, 2, 1, {0, 0, 0}), make_metadata()), std::runtime_error);
  EXPECT_THROW(image_to_grid(make_image(1, 1, 5, {0, 0, 0, 0, 0}), make_metadata()), std::runtime_error);
  EXPECT_THROW(image_to_grid(make_image(0, 1, 1, {}), make_metadata()), std::runtime_error);
  MapServerMetadata m = make_metadata();
  m.free_thresh = 0.7;
  try {
    image_to_grid(make_image(1, 1, 1, {0}), m);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "free_thresh = 0.7: must be < occupied_thresh = 0.65");
  }
  m = make_metadata();
  m.resolution = std::nan("");
  EXPECT_THROW(image_to_grid(make_image(1, 1, 1, {0}), m), std::runtime_error);
}

// --- files: YAML, PGM, PNG ---

TEST_F(MapServerFiles, ReadsEveryYamlField) {
  write("map.yaml", yaml_of(with(with(default_keys(), "negate", "true"), "mode", "scale")));
  const MapServerMetadata m = read_map_server_yaml(dir_ / "map.yaml");
  EXPECT_EQ(m.image, dir_ / "map.pgm");  // relative to the YAML's folder
  EXPECT_EQ(m.resolution, 0.5);
  EXPECT_EQ(m.origin.x, 1.0);
  EXPECT_EQ(m.origin.y, 2.0);
  EXPECT_EQ(m.origin.theta, 0.0);
  EXPECT_TRUE(m.negate);
  EXPECT_EQ(m.occupied_thresh, 0.65);
  EXPECT_EQ(m.free_thresh, 0.196);
  EXPECT_EQ(m.mode, Mode::scale);

  write("plain.yaml", yaml_of(with(default_keys(), "image", "/some/where/map.png")));
  const MapServerMetadata plain = read_map_server_yaml(dir_ / "plain.yaml");
  EXPECT_EQ(plain.image, fs::path("/some/where/map.png"));  // absolute paths stay
  EXPECT_FALSE(plain.negate);
  EXPECT_EQ(plain.mode, Mode::trinary);  // the default
  write("raw.yaml", yaml_of(with(with(default_keys(), "negate", "false"), "mode", "raw")));
  EXPECT_EQ(read_map_server_yaml(dir_ / "raw.yaml").mode, Mode::raw);
  write("one.yaml", yaml_of(with(default_keys(), "negate", "1")));
  EXPECT_TRUE(read_map_server_yaml(dir_ / "one.yaml").negate);
}

TEST_F(MapServerFiles, LoadsAPgmMapWithARotatedOrigin) {
  // One black pixel, at the picture's top-left: grid cell (0, 1), the others free (254 -> occ 1/255 -> 0).
  write("map.pgm", "P5\n3 2\n255\n" + bytes_of({0, 254, 254, 254, 254, 254}));
  write("map.yaml", yaml_of(with(default_keys(), "origin", "[1.0, 2.0, 1.5707963267948966]")));
  const OccupancyGrid grid = load_map_server(dir_ / "map.yaml");
  ASSERT_EQ(grid.width(), 3);
  ASSERT_EQ(grid.height(), 2);
  EXPECT_EQ(in_picture_order(grid), (std::vector<int>{100, 0, 0, 0, 0, 0}));
  EXPECT_EQ(grid.at(0, 1), 100);
  EXPECT_DOUBLE_EQ(grid.info().origin.theta, std::numbers::pi / 2);
  // Yaw pi/2: the grid's x axis is the world's +y and its y axis the world's -x, so the centre of cell (i, j)
  // is (1 - (j + 0.5) 0.5, 2 + (i + 0.5) 0.5).
  double x = 0.0, y = 0.0;
  grid.cell_centre(0, 1, x, y);  // the black pixel
  EXPECT_NEAR(x, 0.25, 1e-12);
  EXPECT_NEAR(y, 2.25, 1e-12);
  grid.cell_centre(2, 1, x, y);
  EXPECT_NEAR(x, 0.25, 1e-12);
  EXPECT_NEAR(y, 3.25, 1e-12);
  const GridPoint cell = grid.to_grid(0.25, 3.25);
  EXPECT_NEAR(cell.x, 2.5, 1e-12);
  EXPECT_NEAR(cell.y, 1.5, 1e-12);
}

TEST_F(MapServerFiles, LoadsTheThresholdPictureFromPgm) {
  write("map.pgm", kThresholdPgm);
  write("map.yaml", yaml_of(default_keys()));
  // As in TrinaryThresholdsAndTheVerticalFlip.
  EXPECT_EQ(in_picture_order(load_map_server(dir_ / "map.yaml")), (std::vector<int>{100, -1, -1, 0, 100, 0}));
  write("negated.yaml", yaml_of(with(default_keys(), "negate", "1")));
  // Negated: occ = v/255: 89 -> 0.349 -> -1, 90 -> -1, 205 -> 0.804 -> 100, 206 -> 100, 0 -> 0, 254 -> 100.
  EXPECT_EQ(in_picture_order(load_map_server(dir_ / "negated.yaml")),
            (std::vector<int>{-1, -1, 100, 100, 0, 100}));
}

TEST_F(MapServerFiles, PgmBinaryAndAsciiWithComments) {
  const std::vector<std::uint8_t> expected = {89, 90, 205, 206, 0, 254};
  const Image binary =
      read_pgm(write("binary.pgm", "P5\n# made by hand\n3 2\n255\n" + bytes_of({89, 90, 205, 206, 0, 254})));
  EXPECT_EQ(binary.width, 3);
  EXPECT_EQ(binary.height, 2);
  EXPECT_EQ(binary.channels, 1);
  EXPECT_EQ(binary.samples, expected);
  // Comments between any two header fields; the raster may hold bytes that look like whitespace (10 is '\n').
  const Image binary_commented = read_pgm(write(
      "commented.pgm", "P5 # type\n3 # width\n2\n# maxval next\n255\n" + bytes_of({10, 32, 9, 0, 1, 2})));
  EXPECT_EQ(binary_commented.samples, (std::vector<std::uint8_t>{10, 32, 9, 0, 1, 2}));
  const Image ascii =
      read_pgm(write("ascii.pgm", "P2\n# made by hand\n3 2\n# maxval\n255\n89 90 205\n206   0\t254\n"));
  EXPECT_EQ(ascii.width, 3);
  EXPECT_EQ(ascii.height, 2);
  EXPECT_EQ(ascii.samples, expected);
}

TEST_F(MapServerFiles, PgmSamplesAreScaledTo255) {
  // 16-bit, big-endian: 0xFF00 = 65280 -> 65280 * 255 / 65535 = 254.0 (little-endian would read 0x00FF -> 0);
  // 0x8000 = 32768 -> 127.5 -> 127.
  const Image wide = read_pgm(
      write("wide.pgm", "P5\n4 1\n65535\n" + bytes_of({0x00, 0x00, 0xFF, 0xFF, 0x80, 0x00, 0xFF, 0x00})));
  EXPECT_EQ(wide.samples, (std::vector<std::uint8_t>{0, 255, 127, 254}));
  // maxval 15: 15 -> 255, 7 -> 7 * 255 / 15 = 119.
  EXPECT_EQ(read_pgm(write("small.pgm", "P2\n2 1\n15\n15 7\n")).samples,
            (std::vector<std::uint8_t>{255, 119}));
  // maxval 1000, ASCII: 500 -> 127.5 -> 127.
  EXPECT_EQ(read_pgm(write("ascii16.pgm", "P2\n2 1\n1000\n1000 500\n")).samples,
            (std::vector<std::uint8_t>{255, 127}));
  // A 16-bit map loads like its 8-bit twin: 0xFF00 -> 254 -> free, 0x0000 -> 0 -> occupied.
  write("map.pgm", "P5\n2 1\n65535\n" + bytes_of({0xFF, 0x00, 0x00, 0x00}));
  write("map.yaml", yaml_of(default_keys()));
  EXPECT_EQ(in_picture_order(load_map_server(dir_ / "map.yaml")), (std::vector<int>{0, 100}));
}

TEST_F(MapServerFiles, PngGrayAndColour) {
  const std::vector<std::uint8_t> gray = {89, 90, 205, 206, 0, 254};
  const Image g = read_png(write_png("gray.png", 3, 2, PNG_FORMAT_GRAY, gray));
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.channels, 1);
  EXPECT_EQ(g.samples, gray);

  const std::vector<std::uint8_t> gray_alpha = {60, 255, 254, 255, 254, 0};
  const Image ga = read_png(write_png("ga.png", 3, 1, PNG_FORMAT_GA, gray_alpha));
  EXPECT_EQ(ga.channels, 2);
  EXPECT_TRUE(ga.has_alpha());
  EXPECT_EQ(ga.samples, gray_alpha);

  const std::vector<std::uint8_t> rgb = {255, 0, 0, 255, 255, 0, 255, 255, 108, 0, 0, 255};
  const Image c = read_png(write_png("rgb.png", 2, 2, PNG_FORMAT_RGB, rgb));
  EXPECT_EQ(c.channels, 3);
  EXPECT_FALSE(c.has_alpha());
  EXPECT_EQ(c.samples, rgb);

  const std::vector<std::uint8_t> rgba = {60, 60, 60, 255, 0, 0, 0, 0};
  const Image ca = read_png(write_png("rgba.png", 2, 1, PNG_FORMAT_RGBA, rgba));
  EXPECT_EQ(ca.channels, 4);
  EXPECT_EQ(ca.samples, rgba);

  // 16-bit gray keeps the high byte, as SDL_image's png_set_strip_16 does: 0x80FF -> 0x80.
  const Image deep = read_png(
      write_png("deep.png", 3, 1, PNG_FORMAT_LINEAR_Y, std::vector<png_uint_16>{0x0000, 0xFFFF, 0x80FF}));
  EXPECT_EQ(deep.channels, 1);
  EXPECT_EQ(deep.samples, (std::vector<std::uint8_t>{0, 255, 128}));
}

TEST_F(MapServerFiles, LoadsPngMaps) {
  write_png("gray.png", 3, 2, PNG_FORMAT_GRAY, std::vector<std::uint8_t>{89, 90, 205, 206, 0, 254});
  write("gray.yaml", yaml_of(with(default_keys(), "image", "gray.png")));
  EXPECT_EQ(in_picture_order(load_map_server(dir_ / "gray.yaml")),
            (std::vector<int>{100, -1, -1, 0, 100, 0}));
  // RGB, as in ColourChannelsAreAveraged, in a 2 x 2 picture.
  write_png("rgb.png", 2, 2, PNG_FORMAT_RGB,
            std::vector<std::uint8_t>{255, 0, 0, 255, 255, 0, 255, 255, 108, 0, 0, 255});
  write("rgb.yaml", yaml_of(with(default_keys(), "image", "rgb.png")));
  const OccupancyGrid rgb = load_map_server(dir_ / "rgb.yaml");
  EXPECT_EQ(rgb.at(0, 1), 100);  // top-left, (255,0,0)
  EXPECT_EQ(rgb.at(1, 1), -1);   // top-right, (255,255,0)
  EXPECT_EQ(rgb.at(0, 0), 0);    // bottom-left, (255,255,108)
  EXPECT_EQ(rgb.at(1, 0), 100);  // bottom-right, (0,0,255)
  // RGBA in trinary and in scale mode, as in TrinaryModeAveragesAlphaInLikeImageLoader.
  write_png("rgba.png", 2, 1, PNG_FORMAT_RGBA, std::vector<std::uint8_t>{60, 60, 60, 255, 0, 0, 0, 0});
  write("rgba.yaml", yaml_of(with(default_keys(), "image", "rgba.png")));
  EXPECT_EQ(in_picture_order(load_map_server(dir_ / "rgba.yaml")), (std::vector<int>{-1, 100}));
  write("rgba_scale.yaml", yaml_of(with(with(default_keys(), "image", "rgba.png"), "mode", "scale")));
  EXPECT_EQ(in_picture_order(load_map_server(dir_ / "rgba_scale.yaml")), (std::vector<int>{100, 100}));
  // The format comes from the content, not the name.
  write_png("png_named.pgm", 1, 1, PNG_FORMAT_GRAY, std::vector<std::uint8_t>{0});
  write("named.yaml", yaml_of(with(default_keys(), "image", "png_named.pgm")));
  EXPECT_EQ(in_picture_order(load_map_server(dir_ / "named.yaml")), (std::vector<int>{100}));
}

// --- malformed input ---

struct BadYaml {
  std::string name;
  std::string yaml;
  std::vector<std::string> expected;  // substrings of the message, besides the file name
};

TEST_F(MapServerFiles, MalformedYamlNamesTheFileTheKeyAndTheValue) {
  write("map.pgm", kThresholdPgm);
  const Keys keys = default_keys();
  std::vector<BadYaml> cases;
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    cases.push_back({std::string("missing ") + key,
                     yaml_of(without(keys, key)),
                     {std::string("missing key '") + key + "'"}});
  const auto value_case = [&](const std::string& key, const std::string& value, const std::string& expected) {
    cases.push_back({key + " " + value, yaml_of(with(keys, key, value)), {expected}});
  };
  value_case("resolution", "0", "resolution = 0: must be a finite number > 0");
  value_case("resolution", "-0.05", "resolution = -0.05: must be a finite number > 0");
  value_case("resolution", ".nan", "resolution = .nan: must be a finite number > 0");
  value_case("resolution", ".inf", "resolution = .inf: must be a finite number > 0");
  value_case("resolution", "fine", "resolution = fine: must be a finite number > 0");
  value_case("resolution", "[0.05]", "resolution = [0.05]: must be a finite number > 0");
  value_case("origin", "[1.0, 2.0]", "origin = [1.0, 2.0]: must be a list of 3 numbers [x, y, yaw]");
  value_case("origin", "[1, 2, 3, 4]", "origin = [1, 2, 3, 4]: must be a list of 3 numbers");
  value_case("origin", "5", "origin = 5: must be a list of 3 numbers");
  value_case("origin", "[1.0, left, 0.0]", "origin[1] = left: must be a finite number");
  value_case("origin", "[0, 0, .nan]", "origin[2] = .nan: must be a finite number");
  value_case("negate", "2", "negate = 2: must be 0, 1, true or false");
  value_case("negate", "maybe", "negate = maybe: must be 0, 1, true or false");
  value_case("occupied_thresh", "1.5", "occupied_thresh = 1.5: must be a number in [0, 1]");
  value_case("occupied_thresh", ".nan", "occupied_thresh = .nan: must be a number in [0, 1]");
  value_case("free_thresh", "-0.1", "free_thresh = -0.1: must be a number in [0, 1]");
  value_case("free_thresh", "0.7", "free_thresh = 0.7: must be < occupied_thresh = 0.65");
  value_case("free_thresh", "0.65", "free_thresh = 0.65: must be < occupied_thresh = 0.65");
  value_case("mode", "fancy", "mode = fancy: must be trinary, scale or raw");
  value_case("mode", "Trinary", "mode = Trinary: must be trinary, scale or raw");
  value_case("image", "''", "image = '': must be a non-empty file name");
  cases.push_back({"syntax", "image: map.pgm\nresolution: [0.05\n", {"invalid YAML at line"}});
  cases.push_back({"a list", "- image\n- map.pgm\n", {"expected key: value pairs"}});
  cases.push_back({"empty", "", {"empty"}});

  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write("bad.yaml", c.yaml);
    const std::string message = load_error("bad.yaml");
    ASSERT_FALSE(message.empty()) << "no error for:\n" << c.yaml;
    EXPECT_NE(message.find((dir_ / "bad.yaml").string() + ": "), std::string::npos) << message;
    for (const auto& part : c.expected) EXPECT_NE(message.find(part), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    // read_map_server_yaml alone says the same.
    EXPECT_THROW(read_map_server_yaml(dir_ / "bad.yaml"), std::runtime_error);
  }
  EXPECT_NE(load_error("absent.yaml").find("absent.yaml: cannot read"), std::string::npos);
}

TEST_F(MapServerFiles, BadImagesNameTheImageAndTheYaml) {
  struct BadImage {
    std::string name;
    std::string content;
    std::string expected;
  };
  std::string png_bytes;
  {
    const fs::path png =
        write_png("whole.png", 8, 8, PNG_FORMAT_RGB, std::vector<std::uint8_t>(8 * 8 * 3, 7));
    std::ifstream in(png, std::ios::binary);
    png_bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // The signature (8 bytes), IHDR's length and name (8), then its width: change a byte of the width and the
  // chunk's CRC no longer matches.
  std::string corrupt_png = png_bytes;
  corrupt_png[17] = static_cast<char>(corrupt_png[17] ^ 0x40);
  const std::vector<BadImage> cases = {
      {"truncated P5", "P5\n3 2\n255\n" + bytes_of({1, 2, 3, 4}), "truncated: 4 of 6 pixels"},
      {"truncated P5 16-bit", "P5\n3 2\n65535\n" + std::string(9, '\x01'), "truncated: 4 of 6 pixels"},
      {"truncated P5 header", "P5\n3 2\n255", "truncated: 0 of 6 pixels"},
      {"truncated P2", "P2\n3 2\n255\n1 2 3\n4 5", "truncated: 5 of 6 pixels"},
      {"no height", "P5\n3", "truncated header: no height"},
      {"bad height", "P5\n3 x\n255\n", "bad header: height = \"x\": must be a whole number in 1.."},
      {"zero width", "P5\n0 2\n255\n", "bad header: width = \"0\""},
      {"maxval too big", "P5\n1 1\n65536\n",
       "bad header: maxval = \"65536\": must be a whole number in 1..65535"},
      {"sample above maxval", "P2\n2 1\n100\n50 101\n",
       "pixel at row 0, column 1 = 101: must be <= maxval 100"},
      {"ASCII junk", "P2\n2 1\n255\n50 x1\n", "pixel at row 0, column 1 = \"x1\""},
      {"GIF", "GIF89a\x01\x00\x01\x00", "not a PGM or PNG image (starts with \"GIF8\")"},
      {"PPM", "P6\n1 1\n255\n\x01\x02\x03", "not a PGM or PNG image (starts with \"P6\""},
      {"binary junk", bytes_of({0, 1, 0xFF, 'A', 'B'}),
       "not a PGM or PNG image (starts with \"\\x00\\x01\\xffA\")"},
      {"empty", "", "not a PGM or PNG image (the file is empty)"},
      {"truncated PNG", png_bytes.substr(0, png_bytes.size() / 2), "truncated PNG"},
      {"corrupt PNG", corrupt_png, "bad PNG: IHDR: CRC error"},
  };
  write("map.yaml", yaml_of(default_keys()));
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write("map.pgm", c.content);
    const std::string message = load_error("map.yaml");
    EXPECT_NE(message.find((dir_ / "map.pgm").string() + ": " + c.expected), std::string::npos) << message;
    EXPECT_NE(message.find("(referenced by " + (dir_ / "map.yaml").string() + ")"), std::string::npos)
        << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // A missing picture: its path, and the YAML that named it.
  write("missing.yaml", yaml_of(with(default_keys(), "image", "nowhere/missing.pgm")));
  const std::string message = load_error("missing.yaml");
  EXPECT_NE(message.find((dir_ / "nowhere/missing.pgm").string() + ": cannot read"), std::string::npos)
      << message;
  EXPECT_NE(message.find("(referenced by " + (dir_ / "missing.yaml").string() + ")"), std::string::npos)
      << message;
  // The readers on their own name the format they expected.
  EXPECT_THROW(read_png(write("not.png", kThresholdPgm)), std::runtime_error);
  EXPECT_THROW(read_pgm(dir_ / "whole.png"), std::runtime_error);
}

// --- input that must not exhaust memory or time ---

std::string big_endian(std::uint32_t value) {
  return bytes_of({static_cast<int>(value >> 24), static_cast<int>((value >> 16) & 0xFF),
                   static_cast<int>((value >> 8) & 0xFF), static_cast<int>(value & 0xFF)});
}

std::string png_chunk(const std::string& type, const std::string& data) {
  const std::string typed = type + data;
  const auto crc = crc32(0, reinterpret_cast<const Bytef*>(typed.data()), static_cast<uInt>(typed.size()));
  return big_endian(static_cast<std::uint32_t>(data.size())) + typed +
         big_endian(static_cast<std::uint32_t>(crc));
}

// PNGs whose headers lie: the given header, and `compressed` as the one IDAT chunk.
std::string png_claiming(std::uint32_t width, std::uint32_t height, int bit_depth, int colour_type,
                         const std::string& compressed) {
  const std::string header =
      big_endian(width) + big_endian(height) + bytes_of({bit_depth, colour_type, 0, 0, 0});
  return "\x89PNG\r\n\x1a\n" + png_chunk("IHDR", header) + png_chunk("IDAT", compressed) +
         png_chunk("IEND", "");
}

// The issue's 65-byte PNG: a header claiming 40000 x 25000 gray pixels (1e9 bytes), and an empty zlib stream.
const std::string kEmptyZlibStream = bytes_of({0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

TEST(ImageLimits, APngHeaderIsCheckedAgainstItsDataBeforeAllocating) {
  const std::string lying = png_claiming(40000, 25000, 8, 0, kEmptyZlibStream);
  ASSERT_EQ(lying.size(), 65u);
  // After png_read_info: IDAT's 8 data bytes, its CRC and IEND's 12 bytes; deflate expands 24 bytes to at
  // most 24768.
  EXPECT_EQ(
      error_of([&] { decode_png(lying, "lying.png"); }),
      "lying.png: truncated PNG: 40000 x 25000 pixels need 1000000000 bytes of pixel data, more than the 24 "
      "bytes after the header can hold");
  // Past the grid's 1e9 cells, whatever the data.
  EXPECT_EQ(error_of([&] { decode_png(png_claiming(40000, 25001, 8, 0, kEmptyZlibStream), "big.png"); }),
            "big.png: bad PNG: 40000 x 25001 pixels: too large, at most 1e9 pixels");
  // 1-bit pixels: 1e9 pixels are 125e6 stored bytes, still far more than 24 bytes can hold.
  EXPECT_NE(error_of([&] {
              decode_png(png_claiming(40000, 25000, 1, 0, kEmptyZlibStream), "bits.png");
            }).find("need 125000000 bytes of pixel data"),
            std::string::npos);
}

TEST(ImageLimits, APngOfMoreThan1GiBOfSamplesIsRefusedBeforeAllocating) {
  // 20000 x 20000 RGBA: 4e8 pixels (under 1e9) but 1.6e9 bytes decoded. 1.6 MB of data (unchecked: it is
  // never inflated) passes the deflate bound, 1032 x 1.6e6 > 1.6e9 + 20000 filter bytes.
  const std::string png = png_claiming(20000, 20000, 8, 6, std::string(1'600'000, '\x55'));
  EXPECT_EQ(error_of([&] { decode_png(png, "rgba.png"); }),
            "rgba.png: bad PNG: 20000 x 20000 pixels x 4 channels: too large, at most 1073741824 bytes");
}

TEST_F(MapServerFiles, TheDeflateBoundNeverRefusesARealPng) {
  // 3000 x 3000 black pixels, compressed as hard as zlib can: about 1018 times (the bound is 1032).
  const fs::path path = dir_ / "black.png";
  {
    FILE* file = std::fopen(path.c_str(), "wb");
    ASSERT_NE(file, nullptr);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, file);
    png_set_compression_level(png, 9);
    png_set_filter(png, 0, PNG_FILTER_NONE);
    png_set_IHDR(png, info, 3000, 3000, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    std::vector<png_byte> row(3000, 0);
    for (int y = 0; y < 3000; ++y) png_write_row(png, row.data());
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
  }
  const auto size = fs::file_size(path);
  ASSERT_LT(size, 9'000'000u / 1000);  // compressed over 1000 times: near the bound
  const Image image = read_png(path);
  EXPECT_EQ(image.width, 3000);
  EXPECT_EQ(image.height, 3000);
  EXPECT_EQ(std::count(image.samples.begin(), image.samples.end(), 0), 9'000'000);
}

TEST(ImageLimits, PgmHeadersAreCheckedAgainstTheirData) {
  // A header's claim costs nothing until the data is there: no 1e9-byte raster is allocated for 5 bytes.
  EXPECT_EQ(error_of([&] { decode_pgm("P5\n40000 25000\n255\n" + std::string(5, 'x'), "a.pgm"); }),
            "a.pgm: truncated: 5 of 1000000000 pixels");
  EXPECT_EQ(error_of([&] {
              decode_pgm("P5\n# a comment\n40000 25000\n# another\n65535\n" + std::string(5, 'x'), "b.pgm");
            }),
            "b.pgm: truncated: 2 of 1000000000 pixels");
  EXPECT_EQ(error_of([&] { decode_pgm("P2\n40000 25000\n255\n1 2 3", "c.pgm"); }),
            "c.pgm: truncated: 3 of 1000000000 pixels");
  EXPECT_EQ(error_of([&] { decode_pgm("P5\n40000 25001\n255\n", "d.pgm"); }),
            "d.pgm: 40000 x 25001 pixels: too large, at most 1e9 pixels");
  EXPECT_EQ(error_of([&] { decode_pgm("P2\n99999999999 1\n255\n", "e.pgm"); }),
            "e.pgm: bad header: width = \"99999999999\": must be a whole number in 1..2147483647");
  EXPECT_EQ(error_of([&] { decode_pgm("P5\n1 1\n0\n", "f.pgm"); }),
            "f.pgm: bad header: maxval = \"0\": must be a whole number in 1..65535");
}

// Over random headers and data lengths, a binary PGM decodes exactly when its raster is all there.
TEST(ImageLimits, RandomPgmHeadersDecodeExactlyWhenTheDataIsThere) {
  std::mt19937_64 rng(2024);
  for (int i = 0; i < 300; ++i) {
    const int width = 1 + static_cast<int>(rng() % 300), height = 1 + static_cast<int>(rng() % 300);
    const bool wide = rng() % 2;  // maxval 65535: two bytes per sample
    const std::size_t needed = static_cast<std::size_t>(width) * height * (wide ? 2 : 1);
    const std::size_t length = rng() % (2 * needed + 1);
    std::string raster(length, '\0');
    for (char& byte : raster) byte = static_cast<char>(rng());
    const std::string pgm = fmt::format("P5\n{} {}\n{}\n", width, height, wide ? 65535 : 255) + raster;
    SCOPED_TRACE(
        fmt::format("{} x {}, maxval {}, {} of {} bytes", width, height, wide ? 65535 : 255, length, needed));
    if (length >= needed) {
      const Image image = decode_pgm(pgm, "random.pgm");
      ASSERT_EQ(image.width, width);
      ASSERT_EQ(image.height, height);
      ASSERT_EQ(image.samples.size(), static_cast<std::size_t>(width) * height);
      // Spot-check one sample: the raster byte (or the high byte of the pair, scaled by 255 / 65535).
      const std::size_t k = rng() % image.samples.size();
      const unsigned expected = wide ? (static_cast<unsigned char>(raster[2 * k]) * 256u +
                                        static_cast<unsigned char>(raster[2 * k + 1])) *
                                           255u / 65535u
                                     : static_cast<unsigned char>(raster[k]);
      EXPECT_EQ(image.samples[k], expected);
    } else {
      EXPECT_EQ(error_of([&] { decode_pgm(pgm, "random.pgm"); }),
                fmt::format("random.pgm: truncated: {} of {} pixels", length / (wide ? 2 : 1),
                            static_cast<std::size_t>(width) * height));
    }
  }
}

TEST_F(MapServerFiles, SpecialFilesAreRefusedAsMapsAndPictures) {
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // As the YAML: a FIFO would block until a writer came, /dev/zero and /dev/urandom never end.
  for (const auto& [path, reason] : std::vector<std::pair<fs::path, std::string>>{
           {fifo, "not a regular file (a FIFO)"},
           {"/dev/zero", "not a regular file (a character device)"},
           {"/dev/urandom", "not a regular file (a character device)"},
           {dir_, "is a directory"}}) {
    SCOPED_TRACE(path.string());
    EXPECT_EQ(error_of([&] { load_map_server(path); }), path.string() + ": cannot read: " + reason);
    // As the picture a YAML names.
    write("special.yaml", yaml_of(with(default_keys(), "image", path.string())));
    EXPECT_EQ(load_error("special.yaml"), path.string() + ": cannot read: " + reason + " (referenced by " +
                                              (dir_ / "special.yaml").string() + ")");
    EXPECT_EQ(error_of([&] { read_image(path); }), path.string() + ": cannot read: " + reason);
  }
  // A symbolic link is followed, to a regular file or not.
  fs::create_symlink(fifo, dir_ / "link");
  EXPECT_EQ(error_of([&] { read_pgm(dir_ / "link"); }),
            (dir_ / "link").string() + ": cannot read: not a regular file (a FIFO)");
  write("map.pgm", kThresholdPgm);
  fs::create_symlink(dir_ / "map.pgm", dir_ / "good_link");
  EXPECT_EQ(read_pgm(dir_ / "good_link").width, 3);
}

TEST_F(MapServerFiles, FilesAboveTheLimitsAreRefused) {
  // A YAML above 1 MiB (padded with a comment), a picture above 256 MiB (sparse: the file has a hole).
  const std::string yaml = yaml_of(default_keys()) + "#" + std::string(kMaxYamlFileBytes, ' ') + "\n";
  write("large.yaml", yaml);
  EXPECT_EQ(load_error("large.yaml"), (dir_ / "large.yaml").string() +
                                          ": cannot read: " + std::to_string(yaml.size()) +
                                          " bytes: the limit for this kind of file is 1048576 bytes");
  const fs::path huge = write("huge.pgm", "P5\n16384 16385\n255\n");
  fs::resize_file(huge, kMaxImageFileBytes + 1);
  EXPECT_EQ(
      error_of([&] { read_pgm(huge); }),
      huge.string() + ": cannot read: 268435457 bytes: the limit for this kind of file is 268435456 bytes");
}

TEST_F(MapServerFiles, DuplicateKeysAreErrorsNamingBothLines) {
  write("map.pgm", kThresholdPgm);
  write("twice.yaml", yaml_of(default_keys()) + "resolution: 0.1\n");
  EXPECT_EQ(load_error("twice.yaml"), (dir_ / "twice.yaml").string() +
                                          ": resolution: duplicate key at line 7, column 1 (first at line 2, "
                                          "column 1)");
  // In keys map_server ignores too, and at any depth.
  write("ignored.yaml", yaml_of(default_keys()) + "comment: a\ncomment: b\n");
  EXPECT_EQ(load_error("ignored.yaml"),
            (dir_ / "ignored.yaml").string() +
                ": comment: duplicate key at line 8, column 1 (first at line 7, column 1)");
  write("deep.yaml", yaml_of(default_keys()) + "extra: {a: [1, {b: 1, b: 2}]}\n");
  EXPECT_EQ(load_error("deep.yaml"),
            (dir_ / "deep.yaml").string() +
                ": extra.a[1].b: duplicate key at line 7, column 23 (first at line 7, "
                "column 17)");
  // Fuzzing found a duplicate key whose name held a line break (fuzz/regressions/map_yaml/): one line still.
  write("line_break.yaml", yaml_of(default_keys()) + "\"a\\nb\": 1\n\"a\\nb\": 2\n");
  EXPECT_EQ(load_error("line_break.yaml"),
            (dir_ / "line_break.yaml").string() +
                ": a b: duplicate key at line 8, column 1 (first at line 7, column 1)");
  write("two.yaml", yaml_of(default_keys()) + "---\n" + yaml_of(default_keys()));
  EXPECT_EQ(load_error("two.yaml"),
            (dir_ / "two.yaml").string() + ": top level: holds more than one YAML document (---)");
}

TEST_F(MapServerFiles, AnAliasBombInAMessageIsShownCut) {
  // Ten levels of ten aliases each: 10^10 scalars if the message showed them all.
  std::string yaml =
      yaml_of(without(default_keys(), "resolution")) + "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 10; ++level) {
    const std::string previous = "*l" + std::to_string(level - 1);
    yaml += fmt::format("l{0}: &l{0} [{1}, {1}, {1}, {1}, {1}, {1}, {1}, {1}, {1}, {1}]\n", level, previous);
  }
  yaml += "resolution: *l10\n";
  write("bomb.yaml", yaml);
  const std::string message = load_error("bomb.yaml");
  EXPECT_EQ(message.rfind((dir_ / "bomb.yaml").string() + ": resolution = [[[[[[[[[[[x, x, x, x,", 0), 0u)
      << message;
  EXPECT_NE(message.find("...: must be a finite number > 0"), std::string::npos) << message;
  EXPECT_LT(message.size(), 300u);
}

TEST_F(MapServerFiles, AValueThatHoldsItselfIsShownCut) {
  // An anchor inside its own list: yaml-cpp builds a cycle.
  write("cycle.yaml", yaml_of(with(default_keys(), "origin", "&o [*o, 1, 2]")));
  const std::string message = load_error("cycle.yaml");
  EXPECT_EQ(message.rfind((dir_ / "cycle.yaml").string() + ": origin[0] = [[[[", 0), 0u) << message;
  EXPECT_NE(message.find("...: must be a finite number"), std::string::npos) << message;
}

TEST_F(MapServerFiles, TheReadersFromMemoryAgreeWithTheFileReaders) {
  const std::string yaml = yaml_of(with(default_keys(), "mode", "scale"));
  write("map.yaml", yaml);
  const MapServerMetadata from_file = read_map_server_yaml(dir_ / "map.yaml");
  const MapServerMetadata from_memory = parse_map_server_yaml(yaml, dir_ / "map.yaml");
  EXPECT_EQ(from_memory.image, from_file.image);
  EXPECT_EQ(from_memory.mode, Mode::scale);
  EXPECT_EQ(from_memory.resolution, from_file.resolution);
  write("map.pgm", kThresholdPgm);
  EXPECT_EQ(decode_image(kThresholdPgm, "x.pgm").samples, read_image(dir_ / "map.pgm").samples);
  EXPECT_EQ(decode_pgm(kThresholdPgm, "x.pgm").samples, read_pgm(dir_ / "map.pgm").samples);
  const fs::path png =
      write_png("gray.png", 3, 2, PNG_FORMAT_GRAY, std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6});
  std::ifstream in(png, std::ios::binary);
  const std::string png_bytes{std::istreambuf_iterator<char>(in), {}};
  EXPECT_EQ(decode_png(png_bytes, png).samples, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(error_of([&] { decode_png(kThresholdPgm, "x.png"); }),
            "x.png: not a PNG image (starts with \"P5\\x0a3\")");
}

// --- the shared benchmark maps ---

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Compares a loaded 8-bit map with its PGM's raster, read here without the loader: the width x height bytes
// after the header's last line, "255\n", top row first (MRPB's files end with one more newline after the
// raster). `expected` gives the cell value of each grey that the map uses.
void expect_cells_match_raster(const OccupancyGrid& grid, const fs::path& pgm,
                               const std::vector<int>& expected) {
  const std::string bytes = read_bytes(pgm);
  const std::size_t cells = static_cast<std::size_t>(grid.width()) * grid.height();
  const std::size_t header_end = bytes.find("\n255\n");
  ASSERT_NE(header_end, std::string::npos) << pgm;
  const std::size_t start = header_end + 5;
  ASSERT_GE(bytes.size(), start + cells) << pgm;
  const auto* raster = reinterpret_cast<const unsigned char*>(bytes.data() + start);
  int mismatches = 0, unexpected_greys = 0;
  for (int row = 0; row < grid.height(); ++row) {
    for (int column = 0; column < grid.width(); ++column) {
      const int grey = raster[static_cast<std::size_t>(row) * grid.width() + column];
      if (expected[grey] == -2) {
        ++unexpected_greys;
        continue;
      }
      if (grid.at(column, grid.height() - 1 - row) != expected[grey]) ++mismatches;
    }
  }
  EXPECT_EQ(unexpected_greys, 0) << pgm;
  EXPECT_EQ(mismatches, 0) << pgm;
}

// Greys in map_saver's maps, with occupied_thresh 0.65 and free_thresh 0.196: 0 (occ 1) is occupied, 205
// (occ 0.19608) unknown, 254 (occ 0.0039) free. -2 marks greys no map should hold.
std::vector<int> map_saver_greys() {
  std::vector<int> expected(256, -2);
  expected[0] = 100;
  expected[205] = -1;
  expected[254] = 0;
  return expected;
}

TEST(BenchmarkMaps, EveryBarnMapLoads) {
  const fs::path maps = kBenchmarks / "barn" / "maps";
  ASSERT_TRUE(fs::exists(maps)) << "no BARN maps at " << maps.string();
  const std::vector<int> greys = map_saver_greys();
  for (int world = 0; world < 300; ++world) {
    SCOPED_TRACE("world " + std::to_string(world));
    const fs::path yaml = maps / ("world_" + std::to_string(world) + ".yaml");
    const OccupancyGrid grid = load_map_server(yaml);
    ASSERT_EQ(grid.width(), 110);
    ASSERT_EQ(grid.height(), 320);
    EXPECT_EQ(grid.resolution(), 0.05);
    EXPECT_EQ(grid.info().origin.x, -5.0);
    EXPECT_EQ(grid.info().origin.y, -1.0);
    EXPECT_EQ(grid.info().origin.theta, 0.0);
    expect_cells_match_raster(grid, maps / ("world_" + std::to_string(world) + ".pgm"), greys);
  }
}

// The cylinder centres of a BARN world, from its CSV (header "x,y").
std::vector<std::pair<double, double>> read_cylinders(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, double>> centres;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream fields(line);
    double x = 0.0, y = 0.0;
    char comma = 0;
    fields >> x >> comma >> y;
    centres.emplace_back(x, y);
  }
  return centres;
}

TEST(BenchmarkMaps, BarnMapsMatchTheirCylinders) {
  const fs::path barn = kBenchmarks / "barn";
  ASSERT_TRUE(fs::exists(barn / "worlds")) << "no BARN worlds at " << (barn / "worlds").string();
  constexpr double kRadius = 0.075, kMargin = 0.02;
  for (int world : {0, 150, 299}) {
    SCOPED_TRACE("world " + std::to_string(world));
    const auto centres = read_cylinders(barn / "worlds" / ("world_" + std::to_string(world) + ".csv"));
    ASSERT_GT(centres.size(), 100u);
    const OccupancyGrid grid = load_map_server(barn / "maps" / ("world_" + std::to_string(world) + ".yaml"));
    int inside = 0, outside = 0, wrong = 0;
    for (int y = 0; y < grid.height(); ++y) {
      for (int x = 0; x < grid.width(); ++x) {
        double cx = 0.0, cy = 0.0;
        grid.cell_centre(x, y, cx, cy);
        double nearest = INFINITY;
        for (const auto& [px, py] : centres) nearest = std::min(nearest, std::hypot(cx - px, cy - py));
        if (nearest < kRadius - kMargin) {
          ++inside;
          if (grid.at(x, y) != 100) ++wrong;
        } else if (nearest > kRadius + kMargin) {
          ++outside;
          if (grid.at(x, y) != 0) ++wrong;
        }
      }
    }
    EXPECT_EQ(wrong, 0);
    // Each cylinder covers a few cells deep inside (r - margin = 0.055 m, about 3.8 cells of 0.05 m each).
    EXPECT_GT(inside, static_cast<int>(centres.size()));
    EXPECT_GT(outside, grid.width() * grid.height() / 2);
  }
}

TEST(BenchmarkMaps, EveryMrpbMapLoads) {
  const fs::path mrpb = kBenchmarks / "mrpb";
  ASSERT_TRUE(fs::exists(mrpb)) << "no MRPB maps at " << mrpb.string();
  const std::vector<int> greys = map_saver_greys();
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(mrpb)) {
    const fs::path yaml = entry.path() / "map.yaml";
    if (!fs::exists(yaml)) continue;
    SCOPED_TRACE(yaml.string());
    ++scenes;
    const OccupancyGrid grid = load_map_server(yaml);
    ASSERT_EQ(grid.width(), 380);
    ASSERT_EQ(grid.height(), 380);
    EXPECT_EQ(grid.resolution(), 0.1);
    EXPECT_EQ(grid.info().origin.x, -19.0);
    EXPECT_EQ(grid.info().origin.y, -19.0);
    EXPECT_EQ(grid.info().origin.theta, 0.0);
    expect_cells_match_raster(grid, entry.path() / "map.pgm", greys);
  }
  EXPECT_EQ(scenes, 7);  // the README's seven scenes
}

}  // namespace
}  // namespace tentacles::io
