#include "mavi/sim/world_regions.hpp"

#include <yaml-cpp/yaml.h>

#include <set>

#include "mavi/sim/occupancy_map.hpp"

namespace mavi::sim {

std::vector<WorldRegion> load_world_regions(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw MapError(path + ": " + e.what());
  }
  std::vector<WorldRegion> regions;
  const YAML::Node list = root["regions"];
  if (!list) return regions;
  auto fail = [&](const YAML::Node& n, const std::string& what) -> void {
    throw MapError(path + ":" + std::to_string(n.Mark().line + 1) + ": " + what);
  };
  if (!list.IsSequence()) fail(list, "regions is a list of {name, box, wall_height, colour}");
  static const std::set<std::string> keys = {"name", "box", "wall_height", "colour"};
  for (const auto& n : list) {
    if (!n.IsMap()) fail(n, "a region is a map {name, box, wall_height, colour}");
    for (const auto& kv : n) {
      if (!keys.count(kv.first.Scalar()))
        fail(kv.first, "unknown key '" + kv.first.Scalar() + "' in a region");
    }
    WorldRegion r;
    try {
      r.name = n["name"] ? n["name"].as<std::string>() : "";
      if (!n["box"] || !n["box"].IsSequence() || n["box"].size() != 4)
        fail(n, "a region needs box: [x0, y0, x1, y1]");
      for (int i = 0; i < 4; ++i) r.box[static_cast<std::size_t>(i)] = n["box"][i].as<double>();
      if (!(r.box[0] < r.box[2] && r.box[1] < r.box[3]))
        fail(n["box"], "box needs x0 < x1 and y0 < y1");
      if (n["wall_height"]) r.wall_height = n["wall_height"].as<double>();
      if (!(r.wall_height > 0 && r.wall_height < 20))
        fail(n["wall_height"], "wall_height must be in (0, 20) m");
      if (n["colour"]) {
        if (!n["colour"].IsSequence() || n["colour"].size() != 3)
          fail(n["colour"], "colour is [r, g, b]");
        for (int i = 0; i < 3; ++i) {
          r.colour[static_cast<std::size_t>(i)] = n["colour"][i].as<int>();
          if (r.colour[static_cast<std::size_t>(i)] < 0 ||
              r.colour[static_cast<std::size_t>(i)] > 255)
            fail(n["colour"], "colour values are 0..255");
        }
      }
    } catch (const YAML::Exception& e) {
      fail(n, std::string("bad region: ") + e.what());
    }
    regions.push_back(r);
  }
  return regions;
}

}  // namespace mavi::sim
