#pragma once
// How far the robot still has to go along the navigator's plan (PROTOCOL.md `nav`:
// distance_left): from the point of the polyline nearest the robot, the length of the rest of it.
// Pure (x, y in map).
#include <optional>
#include <vector>

namespace mavi::station {

struct PathPoint {
  double x, y;
};

// nullopt for an empty path. A single point: the straight distance to it. Of two segments equally
// near, the later one counts (a path that comes back past its own start: the robot is ahead).
std::optional<double> distance_left(const std::vector<PathPoint>& path, double x, double y);

}  // namespace mavi::station
