#pragma once
// The simulated world's floor plan: a map_server map (ROS map_server / nav2 format), an image plus
// a YAML file:
//
//   image: flat.pgm            # PGM (P5 or P2), relative to the YAML file
//   resolution: 0.05           # m per pixel
//   origin: [-1.0, -1.0, 0.0]  # world pose of the lower-left pixel (x, y, yaw; yaw must be 0)
//   negate: 0
//   occupied_thresh: 0.65
//   free_thresh: 0.196
//
// As map_server reads it: a pixel p in 0..255 has occupancy (255 − p)/255 (p/255 with negate),
// occupied above occupied_thresh, free below free_thresh, unknown between. Image row 0 is the top
// of the map (largest y). Unknown cells count as obstacles for the simulated robot and its sensors:
// the simulator has no notion of "unknown" ground.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mavi::sim {

class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OccupancyMap {
 public:
  enum class Cell : std::uint8_t { kFree, kOccupied, kUnknown };

  // Throws MapError naming the file (and line for YAML) and what is wrong.
  static OccupancyMap load(const std::string& yaml_path);
  OccupancyMap(int width, int height, double resolution, double origin_x, double origin_y);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double origin_x() const { return origin_x_; }
  double origin_y() const { return origin_y_; }
  double size_x() const { return width_ * resolution_; }
  double size_y() const { return height_ * resolution_; }

  // Cell (ix, iy): ix to the right, iy up from the lower-left corner. Each cell is read and
  // written atomically, so one thread may set cells (an obstacle placed in a running simulation)
  // while others read them; a reader sees each cell either before or after.
  Cell cell(int ix, int iy) const;
  void set(int ix, int iy, Cell c);
  // Anything outside the map is occupied: the robot cannot leave it.
  bool blocked(double x, double y) const;
  // Every cell, row-major from iy = 0, each read atomically as cell() reads it: a copy to render
  // one frame from (stereo_renderer.hpp), at a fraction of the cost of cell() per cell.
  void copy_cells(std::vector<Cell>& out) const;

  // Distance from (x, y) along `angle` to the first blocked cell, or `max_range` if none is closer.
  // Exact grid traversal (Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing",
  // Eurographics 1987): every cell the ray crosses is visited once, in order.
  double raycast(double x, double y, double angle, double max_range) const;
  struct RayHit {
    double distance = 0;  // max_range when nothing was hit
    bool hit = false;
    int face_axis = 0;  // the hit cell's face is perpendicular to x (0) or to y (1)
  };
  RayHit cast(double x, double y, double angle, double max_range) const;

  // The grid traversal behind cast(): calls visit(distance_m, ix, iy, face_axis) for every cell the
  // ray enters after the start cell, in order, until visit returns false (then true is returned)
  // or the ray passes `max_range` (false). face_axis: the face crossed is perpendicular to x (0)
  // or y (1).
  template <class Visit>
  bool walk(double x, double y, double angle, double max_range, Visit&& visit) const;

 private:
  int width_, height_;
  double resolution_, origin_x_, origin_y_;
  std::vector<Cell> cells_;  // row-major, iy = 0 first
};

template <class Visit>
bool OccupancyMap::walk(double x, double y, double angle, double max_range, Visit&& visit) const {
  // In cell units, from the map's lower-left corner. t: distance along the ray in cells; t_max:
  // where it crosses the next cell boundary in x (resp. y); t_delta: how far between two of those.
  const double gx = (x - origin_x_) / resolution_, gy = (y - origin_y_) / resolution_;
  const double dx = std::cos(angle), dy = std::sin(angle);
  int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  constexpr double kInf = 1e300;
  const double t_delta_x = dx != 0 ? std::fabs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0 ? std::fabs(1.0 / dy) : kInf;
  double t_max_x = dx != 0 ? ((dx > 0 ? ix + 1 - gx : gx - ix) * t_delta_x) : kInf;
  double t_max_y = dy != 0 ? ((dy > 0 ? iy + 1 - gy : gy - iy) * t_delta_y) : kInf;
  const double t_end = max_range / resolution_;
  for (;;) {
    double t;
    int axis;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_delta_x;
      ix += step_x;
      axis = 0;
    } else {
      t = t_max_y;
      t_max_y += t_delta_y;
      iy += step_y;
      axis = 1;
    }
    if (t >= t_end) return false;
    if (!visit(t * resolution_, ix, iy, axis)) return true;
  }
}

// Reads a binary (P5) or ASCII (P2) PGM with maxval ≤ 255; row 0 is the image's top row.
struct Gray8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
};
Gray8Image read_pgm(const std::string& path);  // throws MapError

}  // namespace mavi::sim
