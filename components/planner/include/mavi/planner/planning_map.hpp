#pragma once
// The planning map: an occupancy grid turned into what the planner asks of it — is the footprint
// free at (x, y, yaw), how far is the nearest obstacle, what does it cost to pass here.
//
// Obstacles: cells >= occupied_threshold, unknown cells (−1) when unknown_is_obstacle, and
// everything beyond the map (the planner never leaves it: a virtual ring of obstacle cells is put
// around the grid).
//
// The collision model. Each obstacle cell counts as the disc of radius ρ = resolution/√2 around
// its centre — the smallest disc containing the cell, so the model is conservative, by at most
// ρ − resolution/2 ≈ 0.21 · resolution against a straight wall (1 cm at 0.05 m). A state
// (x, y, yaw) is valid iff the footprint rectangle at that pose is at least margin_m from every
// obstacle disc. With E the exact Euclidean distance transform between cell centres
// (distance_transform.hpp), δ the distance of (x, y) from its cell's centre, r_i / r_c the
// footprint's inscribed / circumscribed radius and m the margin:
//   E − δ − ρ ≥ r_c + m   → valid at every heading (the circumscribed disc is clear);
//   E + δ − ρ < r_i + m   → invalid at every heading (an obstacle reaches the inscribed disc);
//   otherwise             → the rectangle itself, at this yaw, against the obstacle cells around.
// The two tests are bounds of the third, so the result is exactly the model's, decided in one
// look-up for most states. Why the rectangle and not a disc: the circumscribed disc would need a
// 0.69 m gap where the square passes 0.54 m square-on, the inscribed disc would let its corners
// into walls. The holonomic base may take any heading, so a gap of Footprint::inflated_width()
// (0.52 m; in the model 2 × 0.21 cells more) is the narrowest it could pass, and only square-on.
//
// The cost: with g the gap between an obstacle and the side of a square-on footprint (the centre's
// clearance − r_i), cost = max(0, (g_pref − g)/g_pref)²: 0 where there is room, (1 − m/g_pref)²
// at the margin. The planner's objective integrates it along the path (clearance_objective), so
// paths keep away from walls where that costs little length.
//
// Frames: the map frame is the OccupancyGrid's; the grid frame has its origin at the lower-left
// corner of cell (0, 0) and its axes along the rows and columns (they differ by origin_x/y/yaw).
// Everything below takes grid-frame metres; to_grid / to_map convert poses.
#include <cstdint>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/occupancy_grid.hpp"
#include "mavi/planner/footprint.hpp"

namespace mavi::planner {

struct PlanningMapParams {
  Footprint footprint;
  int occupied_threshold = 50;  // cells >= this are obstacles
  bool unknown_is_obstacle = true;
  double preferred_gap_m = 0.3;  // no cost once the footprint's side is this far from obstacles
};

class PlanningMap {
 public:
  // Throws std::invalid_argument on a malformed grid or parameters.
  explicit PlanningMap(const mapping::OccupancyGrid& grid, const PlanningMapParams& params = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double size_x() const { return width_ * resolution_; }  // grid-frame extent, m
  double size_y() const { return height_ * resolution_; }
  const PlanningMapParams& params() const { return params_; }
  double obstacle_radius() const { return rho_; }  // ρ above

  Pose2D to_grid(const Pose2D& in_map) const;
  Pose2D to_map(const Pose2D& in_grid) const;
  bool contains(double x, double y) const;  // inside the grid (grid frame)

  // Cells; outside the grid counts as an obstacle and as unknown.
  bool obstacle(int ix, int iy) const;
  bool unknown(int ix, int iy) const;
  // E: distance from the cell's centre to the nearest obstacle cell's centre, m.
  double center_distance(int ix, int iy) const;
  // Whether the cell may hold a valid state at all (E >= r_i + m; see may_connect).
  bool possibly_free(int ix, int iy) const;

  // The collision model above (grid frame). False outside the grid.
  bool valid(double x, double y, double yaw) const;
  // A radius within which every pose, at any heading, is valid: E − δ − ρ − (r_c + m), from the
  // first test above; negative when that test does not hold. Motions use it to skip poses that
  // are valid for certain (path_check.hpp).
  double free_radius(double x, double y) const;
  // Distance from (x, y) to the nearest obstacle disc, bilinear between cell centres, m.
  double clearance(double x, double y) const;
  // The cost above, in [0, 1], of the cell holding (x, y) (its clearance taken at its centre,
  // E − ρ): constant over a cell, so that the integral below costs one look-up per piece.
  double cost(double x, double y) const;
  // ∫ cost ds along the straight segment (x0, y0) → (x1, y1), by the midpoint rule on pieces of
  // at most two cells. Stretches where the cost is zero for certain are skipped: E is
  // 1-Lipschitz, so from a point whose cell has E − ρ − r_i − g_pref = R + 2ρ > 2ρ, every point
  // within R lies in a cell without cost.
  double cost_integral(double x0, double y0, double x1, double y1) const;
  // False if no valid motion can join the two points: a cell holding a valid state has
  // E >= r_i + m, so the points' cells must share a component of those cells (8-connected).
  // True does not promise a path.
  bool may_connect(double x1, double y1, double x2, double y2) const;

 private:
  std::size_t padded_index(int ix, int iy) const {  // the grid plus its ring of obstacles
    return std::size_t(iy + 1) * std::size_t(width_ + 2) + std::size_t(ix + 1);
  }
  bool exact_footprint_free(double x, double y, double yaw) const;
  void label_components();

  PlanningMapParams params_;
  int width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0, origin_y_ = 0, origin_yaw_ = 0;
  double rho_ = 0, r_in_ = 0, r_circ_ = 0, margin_ = 0;
  std::vector<std::uint8_t> obstacle_;   // padded
  std::vector<std::uint8_t> unknown_;    // padded
  std::vector<float> distance_;          // padded, m
  std::vector<std::int32_t> component_;  // padded, −1 where no valid state can be
};

}  // namespace mavi::planner
