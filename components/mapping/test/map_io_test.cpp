#include "mavi/mapping/map_io.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace mavi::mapping {
namespace {

namespace fs = std::filesystem;

const char* const kValidYamlBody =
    "resolution: 0.05\n"
    "origin: [1.5, -2.0, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

class MapIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("mavi_map_io_test_" + std::string(info->name()) + "_" +
                                        std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write(const std::string& name, const std::string& contents) const {
    const fs::path p = dir_ / name;
    if (p.has_parent_path()) fs::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary);
    out << contents;
    return p.string();
  }

  static std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  // A P5 image from raw bytes (row 0 = top).
  static std::string p5(int w, int h, const std::vector<std::uint8_t>& px, int maxval = 255) {
    std::string s =
        "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
    s.append(px.begin(), px.end());
    return s;
  }

  // Writes map.yaml with `image: map.pgm`, `extra` lines, and (unless `body` is given) the valid
  // default keys.
  std::string write_yaml(const std::string& extra, const char* body = kValidYamlBody,
                         const std::string& name = "map.yaml") const {
    return write(name, "image: map.pgm\n" + std::string(body) + extra);
  }

  fs::path dir_;
};

// Expects `fn` to throw a std::runtime_error whose message contains every needle.
void expect_error(const std::function<void()>& fn, std::initializer_list<std::string> needles) {
  try {
    fn();
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    for (const std::string& n : needles) {
      EXPECT_NE(msg.find(n), std::string::npos)
          << "message \"" << msg << "\" lacks \"" << n << "\"";
    }
    return;
  } catch (...) {
    ADD_FAILURE() << "threw something other than std::runtime_error";
    return;
  }
  ADD_FAILURE() << "did not throw";
}

OccupancyGrid make_grid(int w, int h, std::int8_t fill) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.data.assign(static_cast<std::size_t>(w) * h, fill);
  return g;
}

void set(OccupancyGrid& g, int ix, int iy, std::int8_t v) {
  g.data[static_cast<std::size_t>(iy) * g.width + ix] = v;
}

// Pixel bytes of a P5 file written by save_map (fixed header layout).
std::vector<std::uint8_t> pixels_of(const std::string& pgm, std::size_t count) {
  EXPECT_GE(pgm.size(), count);
  std::vector<std::uint8_t> out(pgm.end() - static_cast<std::ptrdiff_t>(count), pgm.end());
  return out;
}

// ─────────────────────────────────────── round trips ─────────────────────────────────────────

TEST_F(MapIoTest, RoundTripFreeOccupiedUnknownWithOrigin) {
  OccupancyGrid g = make_grid(5, 4, -1);
  g.resolution = 0.025;
  g.origin_x = -12.375;
  g.origin_y = 3.1415926535897931;
  g.origin_yaw = 0.7;
  set(g, 0, 0, 0);
  set(g, 1, 0, 100);
  set(g, 4, 3, 100);
  set(g, 2, 1, 0);
  set(g, 3, 2, 0);

  const std::string yaml = path("map.yaml");
  save_map(g, yaml);
  ASSERT_TRUE(fs::exists(path("map.pgm")));
  EXPECT_FALSE(fs::exists(path("map.pgm.tmp")));
  EXPECT_FALSE(fs::exists(path("map.yaml.tmp")));

  const std::string text = read(yaml);
  EXPECT_NE(text.find("image: map.pgm\n"), std::string::npos) << text;  // relative, bare name
  EXPECT_NE(text.find("negate: 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("occupied_thresh: 0.65\n"), std::string::npos) << text;
  EXPECT_NE(text.find("free_thresh: 0.196\n"), std::string::npos) << text;

  const OccupancyGrid l = load_map(yaml);
  EXPECT_EQ(l.width, g.width);
  EXPECT_EQ(l.height, g.height);
  EXPECT_EQ(l.resolution, g.resolution);  // exact: shortest round-trip formatting
  EXPECT_EQ(l.origin_x, g.origin_x);
  EXPECT_EQ(l.origin_y, g.origin_y);
  EXPECT_EQ(l.origin_yaw, g.origin_yaw);
  EXPECT_EQ(l.data, g.data);
}

TEST_F(MapIoTest, RoundTripLoadsFromAnotherWorkingDirectoryAndYmlExtension) {
  OccupancyGrid g = make_grid(3, 3, 0);
  set(g, 1, 1, 100);
  fs::create_directories(dir_ / "sub");
  save_map(g, path("sub/room.yml"));
  EXPECT_TRUE(fs::exists(dir_ / "sub" / "room.pgm"));
  EXPECT_EQ(load_map(path("sub/room.yml")).data, g.data);
}

TEST_F(MapIoTest, SaveOverwritesExistingMap) {
  save_map(make_grid(2, 2, 0), path("map.yaml"));
  save_map(make_grid(3, 1, 100), path("map.yaml"));
  const OccupancyGrid l = load_map(path("map.yaml"));
  EXPECT_EQ(l.width, 3);
  EXPECT_EQ(l.height, 1);
  EXPECT_EQ(l.data, std::vector<std::int8_t>(3, 100));
}

TEST_F(MapIoTest, SaveThresholdsLikeMapSaver) {
  // Cells: -1, 0, 19, 20, 64, 65, 100 → with 0.196/0.65: 205 254 254 205 205 0 0.
  OccupancyGrid g = make_grid(7, 1, 0);
  g.data = {-1, 0, 19, 20, 64, 65, 100};
  save_map(g, path("map.yaml"));
  EXPECT_EQ(pixels_of(read(path("map.pgm")), 7),
            (std::vector<std::uint8_t>{205, 254, 254, 205, 205, 0, 0}));
  EXPECT_EQ(load_map(path("map.yaml")).data,
            (std::vector<std::int8_t>{-1, 0, 0, -1, -1, 100, 100}));

  // Other thresholds are written to the YAML and used for classification.
  save_map(g, path("other.yaml"), {.occupied_thresh = 0.5, .free_thresh = 0.1, .negate = false});
  EXPECT_EQ(pixels_of(read(path("other.pgm")), 7),
            (std::vector<std::uint8_t>{205, 254, 205, 205, 0, 0, 0}));
  const std::string text = read(path("other.yaml"));
  EXPECT_NE(text.find("occupied_thresh: 0.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("free_thresh: 0.1\n"), std::string::npos) << text;
}

TEST_F(MapIoTest, SaveThresholdsTolerateBinaryRounding) {
  // 0.55 * 100 == 55.00000000000001 in binary floating point: 55 must still count as occupied.
  OccupancyGrid g = make_grid(3, 1, 0);
  g.data = {54, 55, 14};
  save_map(g, path("map.yaml"), {.occupied_thresh = 0.55, .free_thresh = 0.14, .negate = false});
  EXPECT_EQ(pixels_of(read(path("map.pgm")), 3), (std::vector<std::uint8_t>{205, 0, 254}));
}

TEST_F(MapIoTest, PgmHeaderWrittenByMapSaverLayout) {
  save_map(make_grid(3, 2, 0), path("map.yaml"));
  const std::string pgm = read(path("map.pgm"));
  EXPECT_EQ(pgm.rfind("P5\n# CREATOR: ", 0), 0u);
  EXPECT_NE(pgm.find("\n3 2\n255\n"), std::string::npos);
  EXPECT_EQ(pgm.size(), pgm.find("\n3 2\n255\n") + 9 + 6);
}

// ───────────────────────────────────────── orientation ───────────────────────────────────────

TEST_F(MapIoTest, FirstImageRowIsTopGridRow) {
  OccupancyGrid g = make_grid(3, 2, 0);
  set(g, 0, g.height - 1, 100);  // top-left cell
  save_map(g, path("map.yaml"));
  EXPECT_EQ(pixels_of(read(path("map.pgm")), 6),
            (std::vector<std::uint8_t>{0, 254, 254, 254, 254, 254}));

  // And the other direction: the first pixel of a hand-written image is cell (0, height-1).
  write("map.pgm", p5(3, 2, {0, 254, 254, 205, 254, 254}));
  write_yaml("");
  const OccupancyGrid l = load_map(path("map.yaml"));
  EXPECT_EQ(l.at(0, 1), 100);
  EXPECT_EQ(l.at(0, 0), -1);
  EXPECT_EQ(l.at(1, 1), 0);
  EXPECT_EQ(l.data, (std::vector<std::int8_t>{-1, 0, 0, 100, 0, 0}));
  EXPECT_DOUBLE_EQ(l.origin_x, 1.5);
  EXPECT_DOUBLE_EQ(l.origin_y, -2.0);
  EXPECT_DOUBLE_EQ(l.resolution, 0.05);
}

// ─────────────────────────────────────────── loading ─────────────────────────────────────────

TEST_F(MapIoTest, LoadsPlainP2WithCommentsAndCrLf) {
  write("map.pgm",
        "P2\r\n# written by hand\r\n3 # width\r\n2\r\n# maxval next\r\n255\r\n"
        "0 254 205\r\n# a comment between rows\r\n  255\t128 10\r\n");
  write_yaml("");
  const OccupancyGrid l = load_map(path("map.yaml"));
  ASSERT_EQ(l.width, 3);
  ASSERT_EQ(l.height, 2);
  // Top row (iy = 1): 0 → 100, 254 → 0, 205 → -1.  Bottom row: 255 → 0, 128 → -1 (p = 0.498),
  // 10 → 100 (p = 0.96).
  EXPECT_EQ(l.data, (std::vector<std::int8_t>{0, -1, 100, 100, 0, -1}));
}

TEST_F(MapIoTest, TrinaryBoundariesAreStrictLikeMapServer) {
  // p = (255 - v) / 255; with occupied 0.6 and free 0.2: v = 102 → p = 0.6 (not > 0.6) → -1;
  // v = 204 → p = 0.2 (not < 0.2) → -1; v = 101 → 100; v = 205 → 0.
  write("map.pgm", p5(4, 1, {102, 204, 101, 205}));
  write_yaml("",
             "resolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.6\n"
             "free_thresh: 0.2\n");
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{-1, -1, 100, 0}));
}

TEST_F(MapIoTest, NegateInvertsInterpretation) {
  write("map.pgm", p5(3, 1, {0, 255, 205}));
  write_yaml("",
             "resolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\n"
             "free_thresh: 0.196\n");
  // negate: p = v / 255 → 0 free, 255 occupied, 205 (p = 0.80) occupied.
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{0, 100, 100}));

  write_yaml("",
             "resolution: 0.1\norigin: [0, 0, 0]\nnegate: true\noccupied_thresh: 0.65\n"
             "free_thresh: 0.196\n");
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{0, 100, 100}));
}

TEST_F(MapIoTest, SaveWithNegateWritesMirroredPixelsAndRoundTrips) {
  OccupancyGrid g = make_grid(3, 1, 0);
  g.data = {0, 100, -1};
  save_map(g, path("map.yaml"), {.occupied_thresh = 0.65, .free_thresh = 0.196, .negate = true});
  EXPECT_EQ(pixels_of(read(path("map.pgm")), 3), (std::vector<std::uint8_t>{1, 255, 50}));
  EXPECT_NE(read(path("map.yaml")).find("negate: 1\n"), std::string::npos);
  EXPECT_EQ(load_map(path("map.yaml")).data, g.data);
}

TEST_F(MapIoTest, ScaleModeMapsInBetweenLinearly) {
  // free 0.2, occupied 0.8. v = 153 → p = 0.4 → rint(1/3 * 100) = 33; v = 102 → p = 0.6 → 67;
  // v = 204 → p = 0.2 → 0 (boundary, rint(0)); v = 51 → p = 0.8 → 100 (boundary, ratio 1);
  // v = 0 → 100 (occupied); v = 255 → 0 (free).
  write("map.pgm", p5(6, 1, {153, 102, 204, 51, 0, 255}));
  write_yaml("mode: scale\n",
             "resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
             "occupied_thresh: 0.8\nfree_thresh: 0.2\n");
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{33, 67, 0, 100, 100, 0}));
}

TEST_F(MapIoTest, RawModeKeepsValues) {
  write("map.pgm", p5(5, 1, {0, 37, 100, 101, 255}));
  write_yaml("mode: raw\n");
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{0, 37, 100, -1, -1}));
}

TEST_F(MapIoTest, ExplicitTrinaryMode) {
  write("map.pgm", p5(3, 1, {0, 254, 205}));
  write_yaml("mode: trinary\n");
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{100, 0, -1}));
}

TEST_F(MapIoTest, SmallMaxvalIsScaled) {
  // maxval 1: 0 black (p = 1) → 100, 1 white (p = 0) → 0.  maxval 15: 3 → p = 0.8 → 100,
  // 12 → p = 0.2 → -1, 15 → 0.
  write("map.pgm", "P2\n2 1\n1\n0 1\n");
  write_yaml("");
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{100, 0}));

  write("map.pgm", p5(3, 1, {3, 12, 15}, 15));
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{100, -1, 0}));
}

TEST_F(MapIoTest, AbsoluteAndSubdirectoryImagePaths) {
  const std::string img = write("images/floor.pgm", p5(2, 1, {0, 254}));
  write("abs.yaml", "image: " + img + "\n" + kValidYamlBody);
  EXPECT_EQ(load_map(path("abs.yaml")).data, (std::vector<std::int8_t>{100, 0}));

  write("rel.yaml", std::string("image: images/floor.pgm\n") + kValidYamlBody);
  EXPECT_EQ(load_map(path("rel.yaml")).data, (std::vector<std::int8_t>{100, 0}));
}

TEST_F(MapIoTest, CommentAfterMaxvalInBinaryPgm) {
  write("map.pgm", std::string("P5 2 1 255#c\n") + '\0' + '\xfe');
  write_yaml("");
  EXPECT_EQ(load_map(path("map.yaml")).data, (std::vector<std::int8_t>{100, 0}));
}

// ───────────────────────────────────────── bad input: YAML ───────────────────────────────────

TEST_F(MapIoTest, MissingYamlFile) {
  const std::string p = path("nope.yaml");
  expect_error([&] { load_map(p); }, {p, "not found"});
}

TEST_F(MapIoTest, YamlIsADirectory) {
  fs::create_directories(dir_ / "d.yaml");
  expect_error([&] { load_map(path("d.yaml")); }, {path("d.yaml"), "directory"});
}

TEST_F(MapIoTest, MissingImageFile) {
  const std::string yaml = write_yaml("");
  expect_error([&] { load_map(yaml); }, {path("map.pgm"), yaml, "not found"});
}

TEST_F(MapIoTest, UnknownKeyListsKnownKeys) {
  write("map.pgm", p5(1, 1, {0}));
  const std::string yaml = write("map.yaml",
                                 "image: map.pgm\nresolutoin: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expect_error([&] { load_map(yaml); }, {yaml, "'resolutoin'", "unknown",
                                         "image, resolution, origin, negate, "
                                         "occupied_thresh, free_thresh, mode"});
}

TEST_F(MapIoTest, DuplicateKey) {
  write("map.pgm", p5(1, 1, {0}));
  const std::string yaml = write_yaml("resolution: 0.1\n");
  expect_error([&] { load_map(yaml); }, {yaml, "'resolution'", "duplicate"});
}

TEST_F(MapIoTest, EachMissingRequiredKey) {
  write("map.pgm", p5(1, 1, {0}));
  const std::vector<std::pair<std::string, std::string>> lines = {
      {"image", "image: map.pgm\n"},
      {"resolution", "resolution: 0.05\n"},
      {"origin", "origin: [0, 0, 0]\n"},
      {"negate", "negate: 0\n"},
      {"occupied_thresh", "occupied_thresh: 0.65\n"},
      {"free_thresh", "free_thresh: 0.196\n"}};
  for (std::size_t skip = 0; skip < lines.size(); ++skip) {
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (i != skip) text += lines[i].second;
    }
    const std::string yaml = write("map.yaml", text);
    SCOPED_TRACE(lines[skip].first);
    expect_error([&] { load_map(yaml); }, {yaml, "'" + lines[skip].first + "'", "missing"});
  }
}

TEST_F(MapIoTest, EmptyAndNonMappingYaml) {
  const std::string empty = write("empty.yaml", "");
  expect_error([&] { load_map(empty); }, {empty, "mapping"});
  const std::string seq = write("seq.yaml", "- 1\n- 2\n");
  expect_error([&] { load_map(seq); }, {seq, "mapping"});
}

TEST_F(MapIoTest, MalformedYamlSyntax) {
  const std::string yaml = write("bad.yaml", "image: map.pgm\norigin: [0, 0\nresolution: 1\n");
  expect_error([&] { load_map(yaml); }, {yaml, "invalid YAML", "line"});
}

TEST_F(MapIoTest, EmptyImageName) {
  const std::string yaml = write("map.yaml", std::string("image: \"\"\n") + kValidYamlBody);
  expect_error([&] { load_map(yaml); }, {yaml, "'image'"});
}

TEST_F(MapIoTest, BadResolution) {
  write("map.pgm", p5(1, 1, {0}));
  const char* bodies[] = {"0", "-0.05", ".nan", ".inf", "abc", "[1]", ""};
  for (const char* value : bodies) {
    SCOPED_TRACE(value);
    const std::string yaml = write("map.yaml", std::string("image: map.pgm\nresolution: ") + value +
                                                   "\norigin: [0, 0, 0]\nnegate: 0\n"
                                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expect_error([&] { load_map(yaml); }, {yaml, "'resolution'"});
  }
  const std::string nan =
      write("map.yaml", std::string("image: map.pgm\nresolution: .nan\n"
                                    "origin: [0, 0, 0]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  expect_error([&] { load_map(nan); }, {"'resolution'", "NaN"});
}

TEST_F(MapIoTest, ThresholdsOutOfRange) {
  write("map.pgm", p5(1, 1, {0}));
  struct Case {
    const char* occ;
    const char* free;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"1.5", "0.196", {"'occupied_thresh'", "[0, 1]"}},
      {"-0.1", "0.196", {"'occupied_thresh'", "[0, 1]"}},
      {"0.65", "-0.01", {"'free_thresh'", "[0, 1]"}},
      {"0.65", "1.01", {"'free_thresh'", "[0, 1]"}},
      {".nan", "0.196", {"'occupied_thresh'", "NaN"}},
      {"0.65", ".nan", {"'free_thresh'", "NaN"}},
      {"0.5", "0.5", {"'free_thresh'", "'occupied_thresh'", "less than"}},
      {"0.3", "0.6", {"'free_thresh'", "'occupied_thresh'", "less than"}},
      {"high", "0.196", {"'occupied_thresh'", "number"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.occ) + " / " + c.free);
    const std::string yaml = write("map.yaml", std::string("image: map.pgm\nresolution: 1\n"
                                                           "origin: [0, 0, 0]\nnegate: 0\n"
                                                           "occupied_thresh: ") +
                                                   c.occ + "\nfree_thresh: " + c.free + "\n");
    try {
      load_map(yaml);
      ADD_FAILURE() << "did not throw";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(yaml), std::string::npos) << msg;
      for (const std::string& n : c.needles) EXPECT_NE(msg.find(n), std::string::npos) << msg;
    }
  }
}

TEST_F(MapIoTest, BadOrigin) {
  write("map.pgm", p5(1, 1, {0}));
  const char* origins[] = {"[0, 0]",      "[0, 0, 0, 0]", "3",
                           "{x: 1}",      "[0, .nan, 0]", "[0, a, 0]",
                           "[0, [1], 0]", "[.inf, 0, 0]", ""};
  for (const char* origin : origins) {
    SCOPED_TRACE(origin);
    const std::string yaml = write("map.yaml", std::string("image: map.pgm\nresolution: 1\n"
                                                           "origin: ") +
                                                   origin +
                                                   "\nnegate: 0\n"
                                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expect_error([&] { load_map(yaml); }, {yaml, "'origin'"});
  }
  const std::string yaml =
      write("map.yaml", std::string("image: map.pgm\nresolution: 1\n"
                                    "origin: [1, 2]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  expect_error([&] { load_map(yaml); }, {"3 numbers", "2 elements"});
}

TEST_F(MapIoTest, BadNegateAndMode) {
  write("map.pgm", p5(1, 1, {0}));
  const std::string body =
      "image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  for (const char* negate : {"2", "maybe", "[0]", "0.5"}) {
    SCOPED_TRACE(negate);
    const std::string yaml = write("map.yaml", body + "negate: " + negate + "\n");
    expect_error([&] { load_map(yaml); }, {yaml, "'negate'"});
  }
  for (const char* mode : {"ternary", "Trinary", "[raw]", ""}) {
    SCOPED_TRACE(mode);
    const std::string yaml = write("map.yaml", body + "negate: 0\nmode: " + mode + "\n");
    expect_error([&] { load_map(yaml); }, {yaml, "'mode'", "trinary, scale or raw"});
  }
}

// ───────────────────────────────────────── bad input: PGM ────────────────────────────────────

TEST_F(MapIoTest, BadPgmFiles) {
  const std::string yaml = write_yaml("");
  const std::string img = path("map.pgm");
  struct Case {
    std::string name;
    std::string contents;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"empty file", "", {"not a PGM"}},
      {"png", "\x89PNG\r\n\x1a\n", {"not a PGM", "0x89"}},
      {"ppm", "P6\n1 1\n255\n\x01\x02\x03", {"not a PGM", "'6'"}},
      {"plain pbm", "P1\n1 1\n0\n", {"not a PGM"}},
      {"no space after magic", "P52 1 255\n\x01\x02", {"whitespace after the magic"}},
      {"letters in width", "P5\nab 1\n255\n\x01", {"width"}},
      {"junk after height", "P5\n1 1x\n255\n\x01", {"height"}},
      {"header cut", "P5\n3 2\n", {"maxval"}},
      {"maxval 0", "P5\n1 1\n0\n\x00", {"maxval 0"}},
      {"maxval 256", "P5\n1 1\n256\n\x00\x00", {"maxval 256", "16-bit"}},
      {"maxval 65535", "P5\n1 1\n65535\n\x00\x00", {"maxval 65535"}},
      {"zero width", "P5\n0 1\n255\n", {"0x1"}},
      {"too large", "P5\n20001 10\n255\n", {"20001x10", "20000x20000"}},
      {"way too large", "P5\n99999999999999999999 1\n255\n", {"larger than the maximum"}},
      {"truncated P5",
       "P5\n3 2\n255\n\x01\x02\x03\x04",
       {"truncated", "expected 6 bytes", "file has only 4"}},
      {"no raster separator", "P5\n1 1\n255", {"whitespace after maxval"}},
      {"truncated P2", "P2\n3 2\n255\n1 2 3 4 5", {"truncated"}},
      {"truncated P2 short", "P2\n3 2\n255\n1 2 3 4 5 ", {"truncated", "found only 5"}},
      {"P2 sample > maxval", "P2\n2 1\n100\n50 101\n", {"101", "maxval 100", "col 1"}},
      {"P5 sample > maxval", std::string("P5\n2 1\n15\n") + '\x0f' + '\x10', {"16", "maxval 15"}},
      {"P2 garbage sample", "P2\n2 1\n255\n1 x\n", {"pixel value"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    write("map.pgm", c.contents);
    std::vector<std::string> needles = c.needles;
    try {
      load_map(yaml);
      ADD_FAILURE() << "did not throw";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(img), std::string::npos) << msg;
      for (const std::string& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << msg;
    }
  }
}

// ───────────────────────────────────────── bad input: save ───────────────────────────────────

TEST_F(MapIoTest, SaveRejectsBadGrids) {
  const std::string yaml = path("map.yaml");
  OccupancyGrid g = make_grid(3, 2, 0);
  g.data.pop_back();
  expect_error([&] { save_map(g, yaml); }, {yaml, "5 cells", "6"});

  expect_error([&] { save_map(make_grid(0, 2, 0), yaml); }, {yaml, "0x2"});
  expect_error([&] { save_map(make_grid(20001, 1, 0), yaml); }, {yaml, "20001x1"});

  g = make_grid(3, 2, 0);
  set(g, 2, 1, 101);
  expect_error([&] { save_map(g, yaml); }, {yaml, "(2, 1)", "101"});
  set(g, 2, 1, -2);
  expect_error([&] { save_map(g, yaml); }, {yaml, "-2"});

  g = make_grid(3, 2, 0);
  g.resolution = 0;
  expect_error([&] { save_map(g, yaml); }, {yaml, "resolution"});
  g.resolution = std::numeric_limits<double>::quiet_NaN();
  expect_error([&] { save_map(g, yaml); }, {yaml, "resolution"});
  g.resolution = 0.05;
  g.origin_y = std::numeric_limits<double>::infinity();
  expect_error([&] { save_map(g, yaml); }, {yaml, "origin"});

  EXPECT_FALSE(fs::exists(yaml));
  EXPECT_FALSE(fs::exists(path("map.pgm")));
}

TEST_F(MapIoTest, SaveRejectsThresholdsThatWouldNotRoundTrip) {
  const std::string yaml = path("map.yaml");
  const OccupancyGrid g = make_grid(2, 2, 0);
  // nav2's default free_thresh 0.25 would make unknown (205, p = 0.196) load as free.
  expect_error([&] { save_map(g, yaml, {.occupied_thresh = 0.65, .free_thresh = 0.25}); },
               {yaml, "free_thresh"});
  expect_error([&] { save_map(g, yaml, {.occupied_thresh = 0.65, .free_thresh = 0.0}); },
               {yaml, "free_thresh"});
  expect_error([&] { save_map(g, yaml, {.occupied_thresh = 1.0, .free_thresh = 0.196}); },
               {yaml, "occupied_thresh"});
  expect_error([&] { save_map(g, yaml, {.occupied_thresh = 0.1, .free_thresh = 0.05}); },
               {yaml, "occupied_thresh"});
  expect_error(
      [&] {
        save_map(g, yaml,
                 {.occupied_thresh = std::numeric_limits<double>::quiet_NaN(), .free_thresh = 0.1});
      },
      {yaml, "occupied_thresh"});
}

TEST_F(MapIoTest, SaveRejectsBadPaths) {
  const OccupancyGrid g = make_grid(2, 2, 0);
  expect_error([&] { save_map(g, path("map.pgm")); }, {path("map.pgm"), ".yaml"});
  expect_error([&] { save_map(g, path("map")); }, {path("map"), ".yaml"});
  expect_error([&] { save_map(g, path(".yaml")); }, {".yaml"});
  const std::string missing_dir = path("no/such/dir/map.yaml");
  expect_error([&] { save_map(g, missing_dir); }, {missing_dir, "does not exist"});
}

}  // namespace
}  // namespace mavi::mapping
