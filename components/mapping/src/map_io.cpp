// ROS map_server map files (PGM + YAML). Behaviour and the reasons for it: see map_io.hpp.
#include "mavi/mapping/map_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace mavi::mapping {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, 7> kKnownKeys = {
    "image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"};
constexpr std::array<std::string_view, 6> kRequiredKeys = {
    "image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"};

// Pixel values map_saver writes (before negation).
constexpr std::uint8_t kPixelOccupied = 0;
constexpr std::uint8_t kPixelFree = 254;
constexpr std::uint8_t kPixelUnknown = 205;

enum class MapMode { kTrinary, kScale, kRaw };

[[noreturn]] void fail(const std::string& message) { throw MapIoError(message); }

std::string known_keys_list() {
  std::string out;
  for (std::string_view k : kKnownKeys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

// Shortest representation that parses back to the same double; always contains a '.', so that
// YAML 1.1 readers (PyYAML) also see a float. `v` must be finite.
std::string format_double(double v) {
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s = ec == std::errc() ? std::string(buf.data(), end) : std::to_string(v);
  if (s.find('.') == std::string::npos) {
    const std::size_t e = s.find_first_of("eE");
    s.insert(e == std::string::npos ? s.size() : e, ".0");
  }
  return s;
}

std::string errno_text() { return std::generic_category().message(errno); }

// ───────────────────────────────────────── files ─────────────────────────────────────────────

// Opens `path` for binary reading; `ctx` prefixes error messages. Returns the file size.
std::uintmax_t open_input(const fs::path& path, std::ifstream& in, const std::string& ctx) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(ctx + ": file not found");
  if (fs::is_directory(st)) fail(ctx + ": is a directory, not a file");
  in.open(path, std::ios::binary);
  if (!in) fail(ctx + ": cannot open file: " + errno_text());
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(ctx + ": cannot determine file size: " + ec.message());
  return size;
}

std::string read_text_file(const fs::path& path, const std::string& ctx) {
  std::ifstream in;
  open_input(path, in, ctx);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(ctx + ": error reading file: " + errno_text());
  return std::move(ss).str();
}

// Writes `bytes` to "<path>.tmp" and renames it onto `path`.
void write_file_atomically(const fs::path& path, std::string_view bytes, const std::string& ctx) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(ctx + ": cannot create file " + tmp.string() + ": " + errno_text());
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      const std::string why = errno_text();
      std::error_code ignored;
      fs::remove(tmp, ignored);
      fail(ctx + ": error writing file " + tmp.string() + ": " + why);
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail(ctx + ": cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

// ────────────────────────────────────────── PGM ──────────────────────────────────────────────

struct PgmImage {
  int width = 0, height = 0, maxval = 255;
  std::vector<std::uint8_t> pixels;  // row-major, first row = top of the image
};

bool is_pgm_space(int c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

std::string describe_char(int c) {
  if (c == std::char_traits<char>::eof()) return "end of file";
  if (c >= 0x21 && c <= 0x7e) return std::string("'") + static_cast<char>(c) + "'";
  std::array<char, 16> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%02x", static_cast<unsigned>(c));
  return std::string("byte ") + buf.data();
}

class PgmParser {
 public:
  PgmParser(std::streambuf* sb, std::uintmax_t file_size, std::string ctx)
      : sb_(sb), file_size_(file_size), ctx_(std::move(ctx)) {}

  PgmImage parse() {
    const int m0 = get(), m1 = get();
    if (m0 != 'P' || (m1 != '5' && m1 != '2')) {
      fail(ctx_ + ": not a PGM file (expected magic \"P5\" or \"P2\", found " + describe_char(m0) +
           ", " + describe_char(m1) + ")");
    }
    const bool plain = m1 == '2';
    const int next = peek();
    if (!is_pgm_space(next) && next != '#') {
      fail(ctx_ + ": malformed PGM header: expected whitespace after the magic number, found " +
           describe_char(next));
    }

    PgmImage img;
    img.width = static_cast<int>(header_number("width"));
    img.height = static_cast<int>(header_number("height"));
    img.maxval = static_cast<int>(header_number("maxval"));
    if (img.width < 1 || img.height < 1) {
      fail(ctx_ + ": invalid PGM size " + std::to_string(img.width) + "x" +
           std::to_string(img.height) + " (width and height must be >= 1)");
    }
    if (img.width > kMaxMapDimension || img.height > kMaxMapDimension) {
      fail(ctx_ + ": PGM image " + std::to_string(img.width) + "x" + std::to_string(img.height) +
           " is larger than the maximum " + std::to_string(kMaxMapDimension) + "x" +
           std::to_string(kMaxMapDimension));
    }
    if (img.maxval < 1 || img.maxval > 255) {
      fail(ctx_ + ": unsupported PGM maxval " + std::to_string(img.maxval) +
           " (must be 1..255; 16-bit PGMs are not supported)");
    }
    const std::size_t count = static_cast<std::size_t>(img.width) * img.height;
    if (plain) {
      read_plain_raster(img, count);
    } else {
      read_binary_raster(img, count);
    }
    return img;
  }

 private:
  static constexpr int kEof = std::char_traits<char>::eof();
  static constexpr std::uint64_t kNumberCap = 1'000'000'000;

  int peek() { return sb_->sgetc(); }
  int get() {
    const int c = sb_->sbumpc();
    if (c != kEof) ++consumed_;
    return c;
  }
  void skip_comment() {  // at '#': up to and including the end of line
    for (int c = get(); c != kEof && c != '\n' && c != '\r'; c = get()) {
    }
  }
  void skip_space_and_comments() {
    for (int c = peek(); c != kEof; c = peek()) {
      if (c == '#') {
        skip_comment();
      } else if (is_pgm_space(c)) {
        get();
      } else {
        break;
      }
    }
  }

  // Reads a decimal number after optional whitespace/comments. Returns false at end of file.
  bool number(const char* what, std::uint64_t& value) {
    skip_space_and_comments();
    int c = peek();
    if (c == kEof) return false;
    if (c < '0' || c > '9') {
      fail(ctx_ + ": malformed PGM: expected " + what + ", found " + describe_char(c));
    }
    value = 0;
    while (c >= '0' && c <= '9') {
      get();
      if (value < kNumberCap) value = value * 10 + static_cast<std::uint64_t>(c - '0');
      c = peek();
    }
    if (c != kEof && !is_pgm_space(c) && c != '#') {
      fail(ctx_ + ": malformed PGM: unexpected " + describe_char(c) + " after " + what);
    }
    return true;
  }

  std::uint64_t header_number(const char* what) {
    std::uint64_t v = 0;
    if (!number(what, v)) {
      fail(ctx_ + ": malformed PGM header: file ends before the " + std::string(what));
    }
    return std::min(v, kNumberCap);
  }

  void check_sample(const PgmImage& img, std::size_t index, unsigned v) {
    if (v > static_cast<unsigned>(img.maxval)) {
      fail(ctx_ + ": pixel value " + std::to_string(v) + " at (col " +
           std::to_string(index % img.width) + ", row " + std::to_string(index / img.width) +
           ") exceeds maxval " + std::to_string(img.maxval));
    }
  }

  void read_binary_raster(PgmImage& img, std::size_t count) {
    // Exactly one whitespace character separates maxval from the raster.
    const int sep = get();
    if (sep == '#') {
      skip_comment();
    } else if (!is_pgm_space(sep)) {
      fail(ctx_ + ": malformed PGM header: expected a single whitespace after maxval, found " +
           describe_char(sep));
    }
    const std::uintmax_t available = file_size_ > consumed_ ? file_size_ - consumed_ : 0;
    if (available < count) {
      fail(ctx_ + ": truncated PGM pixel data: expected " + std::to_string(count) +
           " bytes, file has only " + std::to_string(available));
    }
    img.pixels.resize(count);
    const std::streamsize got =
        sb_->sgetn(reinterpret_cast<char*>(img.pixels.data()), static_cast<std::streamsize>(count));
    if (got != static_cast<std::streamsize>(count)) {
      fail(ctx_ + ": truncated PGM pixel data: expected " + std::to_string(count) +
           " bytes, read only " + std::to_string(got));
    }
    if (img.maxval < 255) {
      for (std::size_t i = 0; i < count; ++i) check_sample(img, i, img.pixels[i]);
    }
  }

  void read_plain_raster(PgmImage& img, std::size_t count) {
    // Each sample needs at least one digit and one separator: reject before allocating.
    const std::uintmax_t available = file_size_ > consumed_ ? file_size_ - consumed_ : 0;
    if (available + 1 < 2 * static_cast<std::uintmax_t>(count)) {
      fail(ctx_ + ": truncated PGM pixel data: " + std::to_string(count) +
           " ASCII samples cannot fit in the remaining " + std::to_string(available) + " bytes");
    }
    img.pixels.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint64_t v = 0;
      if (!number("pixel value", v)) {
        fail(ctx_ + ": truncated PGM pixel data: expected " + std::to_string(count) +
             " samples, found only " + std::to_string(i));
      }
      check_sample(img, i, static_cast<unsigned>(std::min<std::uint64_t>(v, kNumberCap)));
      img.pixels[i] = static_cast<std::uint8_t>(v);
    }
  }

  std::streambuf* sb_;
  std::uintmax_t file_size_;
  std::uintmax_t consumed_ = 0;
  std::string ctx_;
};

PgmImage read_pgm(const fs::path& path, const std::string& ctx) {
  std::ifstream in;
  const std::uintmax_t size = open_input(path, in, ctx);
  return PgmParser(in.rdbuf(), size, ctx).parse();
}

// ────────────────────────────────────────── YAML ─────────────────────────────────────────────

std::string node_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    default:
      return "an undefined value";
  }
}

double parse_number(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) fail(where + ": expected a number, got " + node_kind(n));
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(where + ": expected a number, got " + node_kind(n));
  }
  if (std::isnan(v)) fail(where + ": is NaN");
  if (!std::isfinite(v)) fail(where + ": must be finite (got " + n.Scalar() + ")");
  return v;
}

std::string key_ctx(const std::string& ctx, std::string_view key) {
  return ctx + ": key '" + std::string(key) + "'";
}

double get_number(const YAML::Node& doc, std::string_view key, const std::string& ctx) {
  return parse_number(doc[std::string(key)], key_ctx(ctx, key));
}

struct MapYaml {
  fs::path image;
  double resolution = 0;
  double origin[3] = {0, 0, 0};
  bool negate = false;
  double occupied_thresh = 0, free_thresh = 0;
  MapMode mode = MapMode::kTrinary;
};

MapYaml parse_map_yaml(const std::string& yaml_path, const std::string& ctx) {
  const std::string text = read_text_file(yaml_path, ctx);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(ctx + ": invalid YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
         std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  const YAML::Node& doc = root;
  if (!doc.IsMap()) {
    fail(ctx + ": expected a YAML mapping with the keys " + known_keys_list() + ", got " +
         node_kind(doc));
  }

  std::set<std::string, std::less<>> seen;
  for (const auto& kv : doc) {
    if (!kv.first.IsScalar()) fail(ctx + ": non-scalar key " + node_kind(kv.first));
    const std::string& key = kv.first.Scalar();
    bool known = false;
    for (std::string_view k : kKnownKeys) known = known || k == key;
    if (!known) fail(key_ctx(ctx, key) + ": unknown key (known keys: " + known_keys_list() + ")");
    if (!seen.insert(key).second) fail(key_ctx(ctx, key) + ": duplicate key");
  }
  for (std::string_view k : kRequiredKeys) {
    if (!seen.contains(k)) {
      fail(key_ctx(ctx, k) +
           ": missing required key (required: image, resolution, origin, "
           "negate, occupied_thresh, free_thresh; optional: mode)");
    }
  }

  MapYaml y;

  const YAML::Node image = doc["image"];
  if (!image.IsScalar() || image.Scalar().empty()) {
    fail(key_ctx(ctx, "image") + ": expected a non-empty file name, got " + node_kind(image));
  }
  y.image = fs::path(image.Scalar());
  if (y.image.is_relative()) y.image = fs::path(yaml_path).parent_path() / y.image;

  y.resolution = get_number(doc, "resolution", ctx);
  if (y.resolution <= 0) {
    fail(key_ctx(ctx, "resolution") + ": must be > 0 (got " + doc["resolution"].Scalar() + ")");
  }

  const YAML::Node origin = doc["origin"];
  if (!origin.IsSequence() || origin.size() != 3) {
    fail(key_ctx(ctx, "origin") + ": expected a sequence of 3 numbers [x, y, yaw], got " +
         (origin.IsSequence() ? "a sequence of " + std::to_string(origin.size()) + " elements"
                              : node_kind(origin)));
  }
  for (std::size_t i = 0; i < 3; ++i) {
    y.origin[i] =
        parse_number(origin[i], key_ctx(ctx, "origin") + ": element " + std::to_string(i));
  }

  const YAML::Node negate = doc["negate"];
  bool negate_ok = negate.IsScalar();
  if (negate_ok) {
    if (negate.Scalar() == "0" || negate.Scalar() == "1") {
      y.negate = negate.Scalar() == "1";
    } else {
      try {
        y.negate = negate.as<bool>();
      } catch (const YAML::Exception&) {
        negate_ok = false;
      }
    }
  }
  if (!negate_ok) {
    fail(key_ctx(ctx, "negate") + ": expected 0, 1, true or false, got " + node_kind(negate));
  }

  for (std::string_view key : {"occupied_thresh", "free_thresh"}) {
    const double v = get_number(doc, key, ctx);
    if (v < 0 || v > 1) {
      fail(key_ctx(ctx, key) + ": must be in [0, 1] (got " + doc[std::string(key)].Scalar() + ")");
    }
    (key == "occupied_thresh" ? y.occupied_thresh : y.free_thresh) = v;
  }
  if (y.free_thresh >= y.occupied_thresh) {
    fail(ctx + ": keys 'free_thresh' (" + doc["free_thresh"].Scalar() +
         ") and 'occupied_thresh' (" + doc["occupied_thresh"].Scalar() +
         "): free_thresh must be less than occupied_thresh");
  }

  if (seen.contains("mode")) {
    const YAML::Node mode = doc["mode"];
    const std::string m = mode.IsScalar() ? mode.Scalar() : std::string();
    if (m == "trinary") {
      y.mode = MapMode::kTrinary;
    } else if (m == "scale") {
      y.mode = MapMode::kScale;
    } else if (m == "raw") {
      y.mode = MapMode::kRaw;
    } else {
      fail(key_ctx(ctx, "mode") + ": unknown mode " + node_kind(mode) +
           " (expected trinary, scale or raw)");
    }
  }
  return y;
}

// Occupancy value for each possible sample 0..maxval (map_server semantics, see header).
std::vector<std::int8_t> build_lut(const MapYaml& y, int maxval) {
  std::vector<std::int8_t> lut(static_cast<std::size_t>(maxval) + 1);
  const double m = maxval;
  for (int v = 0; v <= maxval; ++v) {
    std::int8_t cell = -1;
    if (y.mode == MapMode::kRaw) {
      const long q = maxval == 255 ? v : std::lround(v * 255.0 / m);
      cell = q <= 100 ? static_cast<std::int8_t>(q) : std::int8_t{-1};
    } else {
      const double p = y.negate ? v / m : (m - v) / m;
      if (p > y.occupied_thresh) {
        cell = 100;
      } else if (p < y.free_thresh) {
        cell = 0;
      } else if (y.mode == MapMode::kScale) {
        const double ratio = (p - y.free_thresh) / (y.occupied_thresh - y.free_thresh);
        cell = static_cast<std::int8_t>(std::rint(ratio * 100.0));
      }
    }
    lut[static_cast<std::size_t>(v)] = cell;
  }
  return lut;
}

bool has_yaml_extension(const fs::path& p) {
  return p.extension() == ".yaml" || p.extension() == ".yml";
}

}  // namespace

// ─────────────────────────────────────────── API ─────────────────────────────────────────────

void save_map(const OccupancyGrid& grid, const std::string& yaml_path,
              const MapFileOptions& options) {
  const std::string ctx = "save_map: " + yaml_path;
  const fs::path yaml_file(yaml_path);
  if (!has_yaml_extension(yaml_file) || yaml_file.stem().empty()) {
    fail(ctx +
         ": the map file name must end in \".yaml\" or \".yml\" (the image is written next "
         "to it as <stem>.pgm)");
  }

  if (grid.width < 1 || grid.height < 1 || grid.width > kMaxMapDimension ||
      grid.height > kMaxMapDimension) {
    fail(ctx + ": grid size " + std::to_string(grid.width) + "x" + std::to_string(grid.height) +
         " is not within 1x1 .. " + std::to_string(kMaxMapDimension) + "x" +
         std::to_string(kMaxMapDimension));
  }
  const std::size_t w = static_cast<std::size_t>(grid.width);
  const std::size_t h = static_cast<std::size_t>(grid.height);
  if (grid.data.size() != w * h) {
    fail(ctx + ": grid data has " + std::to_string(grid.data.size()) +
         " cells, but width*height = " + std::to_string(w * h));
  }
  if (!std::isfinite(grid.resolution) || grid.resolution <= 0) {
    fail(ctx + ": resolution must be finite and > 0 (got " + std::to_string(grid.resolution) + ")");
  }
  if (!std::isfinite(grid.origin_x) || !std::isfinite(grid.origin_y) ||
      !std::isfinite(grid.origin_yaw)) {
    fail(ctx + ": origin must be finite");
  }
  // The file must load back as written: free pixel p = 1/255 < free_thresh, unknown pixel
  // p = 50/255 in [free_thresh, occupied_thresh], occupied pixel p = 1 > occupied_thresh.
  const double p_free = 1.0 / 255.0, p_unknown = 50.0 / 255.0;
  const MapFileOptions& o = options;
  if (!(o.free_thresh > p_free && o.free_thresh <= p_unknown)) {
    fail(ctx + ": free_thresh " + format_double(o.free_thresh) + " must be in (1/255, 50/255] = (" +
         format_double(p_free) + ", " + format_double(p_unknown) +
         "], or the saved free/unknown pixels (254/205) would not load back as free/unknown");
  }
  if (!(o.occupied_thresh >= p_unknown && o.occupied_thresh < 1.0)) {
    fail(ctx + ": occupied_thresh " + format_double(o.occupied_thresh) +
         " must be in [50/255, 1) = [" + format_double(p_unknown) +
         ", 1), or the saved unknown/occupied pixels (205/0) would not load back as such");
  }
  if (o.free_thresh >= o.occupied_thresh) {
    fail(ctx + ": free_thresh must be less than occupied_thresh");
  }

  // Percent thresholds with slack for binary rounding (0.65 * 100 = 65.00000000000001).
  const double occ_pct = o.occupied_thresh * 100.0 - 1e-9;
  const double free_pct = o.free_thresh * 100.0 + 1e-9;

  fs::path pgm_file = yaml_file;
  pgm_file.replace_extension(".pgm");
  const fs::path dir = yaml_file.parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) fail(ctx + ": directory " + dir.string() + " does not exist");
  }

  std::string pgm = "P5\n# CREATOR: mavi map_io " + format_double(grid.resolution) + " m/pix\n" +
                    std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  const std::size_t header_size = pgm.size();
  pgm.resize(header_size + w * h);
  for (std::size_t row = 0; row < h; ++row) {  // image row 0 = grid row h-1 (top)
    const std::size_t iy = h - 1 - row;
    for (std::size_t ix = 0; ix < w; ++ix) {
      const int cell = grid.data[iy * w + ix];
      std::uint8_t px = kPixelUnknown;
      if (cell < -1 || cell > 100) {
        fail(ctx + ": cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ") has value " +
             std::to_string(cell) + "; expected -1 (unknown) or 0..100");
      } else if (cell >= 0 && cell <= free_pct) {
        px = kPixelFree;
      } else if (cell >= occ_pct) {
        px = kPixelOccupied;
      }
      if (o.negate) px = static_cast<std::uint8_t>(255 - px);
      pgm[header_size + row * w + ix] = static_cast<char>(px);
    }
  }

  YAML::Emitter image_name;  // quotes the file name if YAML needs it
  image_name << pgm_file.filename().string();
  std::string yaml;
  yaml += "image: " + std::string(image_name.c_str()) + "\n";
  yaml += "mode: trinary\n";
  yaml += "resolution: " + format_double(grid.resolution) + "\n";
  yaml += "origin: [" + format_double(grid.origin_x) + ", " + format_double(grid.origin_y) + ", " +
          format_double(grid.origin_yaw) + "]\n";
  yaml += std::string("negate: ") + (o.negate ? "1" : "0") + "\n";
  yaml += "occupied_thresh: " + format_double(o.occupied_thresh) + "\n";
  yaml += "free_thresh: " + format_double(o.free_thresh) + "\n";

  // Image first, so that a YAML file never names an image that is not there.
  write_file_atomically(pgm_file, pgm, "save_map: " + pgm_file.string());
  write_file_atomically(yaml_file, yaml, ctx);
}

OccupancyGrid load_map(const std::string& yaml_path) {
  const std::string ctx = "load_map: " + yaml_path;
  const MapYaml y = parse_map_yaml(yaml_path, ctx);

  const PgmImage img =
      read_pgm(y.image, "load_map: " + y.image.string() + " (image of " + yaml_path + ")");

  OccupancyGrid grid;
  grid.resolution = y.resolution;
  grid.origin_x = y.origin[0];
  grid.origin_y = y.origin[1];
  grid.origin_yaw = y.origin[2];
  grid.width = img.width;
  grid.height = img.height;

  const std::vector<std::int8_t> lut = build_lut(y, img.maxval);
  const std::size_t w = static_cast<std::size_t>(img.width);
  const std::size_t h = static_cast<std::size_t>(img.height);
  grid.data.resize(w * h);
  for (std::size_t row = 0; row < h; ++row) {
    const std::size_t iy = h - 1 - row;  // image row 0 is the grid's top row
    for (std::size_t ix = 0; ix < w; ++ix) {
      grid.data[iy * w + ix] = lut[img.pixels[row * w + ix]];
    }
  }
  return grid;
}

}  // namespace mavi::mapping
