#include "mavi/sim/occupancy_map.hpp"

#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace mavi::sim {
namespace {

std::string where(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1);
}

// PGM header tokens, skipping '#' comments.
std::string next_token(std::istream& in) {
  std::string token;
  while (in >> token) {
    if (token[0] != '#') return token;
    std::string rest;
    std::getline(in, rest);
  }
  return "";
}

}  // namespace

Gray8Image read_pgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(path + ": cannot open");
  const std::string magic = next_token(in);
  if (magic != "P5" && magic != "P2") throw MapError(path + ": not a PGM (P5 or P2) image");
  Gray8Image image;
  int maxval = 0;
  try {
    image.width = std::stoi(next_token(in));
    image.height = std::stoi(next_token(in));
    maxval = std::stoi(next_token(in));
  } catch (const std::exception&) {
    throw MapError(path + ": bad PGM header");
  }
  if (image.width <= 0 || image.height <= 0 || image.width > 20000 || image.height > 20000) {
    throw MapError(path + ": image size " + std::to_string(image.width) + "x" +
                   std::to_string(image.height) + " out of range");
  }
  if (maxval <= 0 || maxval > 255)
    throw MapError(path + ": maxval " + std::to_string(maxval) + " (only 8-bit PGM)");
  const std::size_t n =
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  image.pixels.resize(n);
  if (magic == "P5") {
    in.get();  // the single whitespace after maxval
    in.read(reinterpret_cast<char*>(image.pixels.data()), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in.gcount()) != n) throw MapError(path + ": truncated image data");
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      int v = -1;
      if (!(in >> v) || v < 0 || v > maxval)
        throw MapError(path + ": bad or missing pixel " + std::to_string(i));
      image.pixels[i] = static_cast<std::uint8_t>(v);
    }
  }
  if (maxval != 255) {
    for (auto& p : image.pixels) p = static_cast<std::uint8_t>(p * 255 / maxval);
  }
  return image;
}

OccupancyMap::OccupancyMap(int width, int height, double resolution, double origin_x,
                           double origin_y)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_x_(origin_x),
      origin_y_(origin_y),
      cells_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), Cell::kFree) {
  if (width <= 0 || height <= 0 || !(resolution > 0))
    throw MapError("map: size and resolution must be positive");
}

OccupancyMap OccupancyMap::load(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    throw MapError(yaml_path + ": " + e.what());
  }
  if (!root.IsMap())
    throw MapError(yaml_path + ": a map file is a YAML map (image, resolution, origin, ...)");
  // `regions` is MAVI's own (world_regions.hpp); map_server ignores it.
  static const std::set<std::string> known = {"image",  "resolution",      "origin",
                                              "negate", "occupied_thresh", "free_thresh",
                                              "mode",   "regions"};
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (!known.count(key))
      throw MapError(where(yaml_path, kv.first) + ": unknown key '" + key + "'");
  }
  for (const char* required : {"image", "resolution", "origin"}) {
    if (!root[required]) throw MapError(yaml_path + ": missing '" + required + "'");
  }
  auto number = [&](const char* key, double fallback) {
    if (!root[key]) return fallback;
    try {
      return root[key].as<double>();
    } catch (const YAML::Exception&) {
      throw MapError(where(yaml_path, root[key]) + ": " + key + " is not a number");
    }
  };
  const double resolution = number("resolution", 0);
  if (!(resolution > 0 && resolution < 10))
    throw MapError(where(yaml_path, root["resolution"]) + ": resolution must be in (0, 10) m");
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3)
    throw MapError(where(yaml_path, origin) + ": origin is [x, y, yaw]");
  const double ox = origin[0].as<double>(), oy = origin[1].as<double>(),
               yaw = origin[2].as<double>();
  if (yaw != 0.0)
    throw MapError(where(yaml_path, origin) + ": a rotated origin (yaw != 0) is not supported");
  const double occupied = number("occupied_thresh", 0.65), free = number("free_thresh", 0.196);
  if (!(0 <= free && free < occupied && occupied <= 1)) {
    throw MapError(yaml_path + ": thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  }
  const bool negate = number("negate", 0) != 0;
  std::filesystem::path image_path = root["image"].as<std::string>();
  if (image_path.is_relative())
    image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  const Gray8Image image = read_pgm(image_path.string());
  OccupancyMap map(image.width, image.height, resolution, ox, oy);
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      const double p = image.pixels[static_cast<std::size_t>(row) * image.width + col] / 255.0;
      const double occupancy = negate ? p : 1.0 - p;
      const Cell c = occupancy > occupied ? Cell::kOccupied
                     : occupancy < free   ? Cell::kFree
                                          : Cell::kUnknown;
      map.set(col, image.height - 1 - row, c);
    }
  }
  return map;
}

OccupancyMap::Cell OccupancyMap::cell(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return Cell::kOccupied;
  // atomic_ref: obstacles placed while the simulation runs change cells that the lidar's, the
  // cameras' and the bus's threads read (occupancy_map.hpp).
  return std::atomic_ref<Cell>(
             const_cast<Cell&>(cells_[static_cast<std::size_t>(iy) * width_ + ix]))
      .load(std::memory_order_relaxed);
}

void OccupancyMap::set(int ix, int iy, Cell c) {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return;
  std::atomic_ref<Cell>(cells_[static_cast<std::size_t>(iy) * width_ + ix])
      .store(c, std::memory_order_relaxed);
}

void OccupancyMap::copy_cells(std::vector<Cell>& out) const {
  out.resize(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    out[i] = std::atomic_ref<Cell>(const_cast<Cell&>(cells_[i])).load(std::memory_order_relaxed);
  }
}

bool OccupancyMap::blocked(double x, double y) const {
  const int ix = static_cast<int>(std::floor((x - origin_x_) / resolution_));
  const int iy = static_cast<int>(std::floor((y - origin_y_) / resolution_));
  return cell(ix, iy) != Cell::kFree;
}

double OccupancyMap::raycast(double x, double y, double angle, double max_range) const {
  return cast(x, y, angle, max_range).distance;
}

OccupancyMap::RayHit OccupancyMap::cast(double x, double y, double angle, double max_range) const {
  if (blocked(x, y)) return {0.0, true, 0};
  RayHit hit{max_range, false, 0};
  walk(x, y, angle, max_range, [&](double d, int ix, int iy, int axis) {
    if (cell(ix, iy) == Cell::kFree) return true;
    hit = {d, true, axis};
    return false;
  });
  return hit;
}

}  // namespace mavi::sim
