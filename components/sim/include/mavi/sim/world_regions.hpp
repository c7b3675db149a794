#pragma once
// What the cameras see of the map's obstacles, per region of the world: a wall height and a
// colour. Read from the world's YAML beside the map_server keys (which map_server ignores):
//
//   regions:
//     - {name: sofa, box: [2.0, 12.0, 5.0, 13.0], wall_height: 0.8, colour: [120, 60, 60]}
//
// `box` is [x0, y0, x1, y1] in m; the first region containing a point decides; elsewhere the
// obstacles are walls of the default height, coloured by 4 m blocks.
#include <array>
#include <string>
#include <vector>

namespace mavi::sim {

struct WorldRegion {
  std::string name;
  std::array<double, 4> box{};  // x0, y0, x1, y1
  double wall_height = 2.5;
  std::array<int, 3> colour{200, 200, 200};
  bool contains(double x, double y) const {
    return x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3];
  }
};

// Throws MapError naming the file and line of a bad entry; no `regions` key: none.
std::vector<WorldRegion> load_world_regions(const std::string& yaml_path);

}  // namespace mavi::sim
