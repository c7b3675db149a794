#pragma once
// The reference the OMPL paths are measured against: the shortest path on the grid, made
// any-angle. An 8-connected A* (Hart, Nilsson & Raphael 1968) over the cells whose centre is a
// valid state (PlanningMap::valid) for at least one of 16 headings in [0, π) — the base is
// holonomic and may turn where it likes, so a cell is passable if the footprint fits there in
// some heading; diagonal steps may not cut a blocked corner. Then line-of-sight shortcutting
// ("string pulling", as in the post-processing Botea, Müller & Schaeffer 2004 and Nash et al.
// 2007 compare Theta* with): from each kept point, advance along the A* path while the straight
// segment to the next point crosses only passable cells (Amanatides & Woo 1987 traversal).
//
// The start's and the goal's own cells count as passable (their exact poses are the caller's
// business), and the path runs from the exact start to the exact goal position. It ignores the
// turning between cells, so it is optimistic — a slightly short yardstick, never a long one
// for a path through the same cells — and the OMPL path's length over it is an upper bound of
// how far OMPL is from the shortest.
#include <cstddef>
#include <vector>

#include "mavi/planner/planning_map.hpp"
#include "mavi/planner/pose2d.hpp"

namespace mavi::planner {

struct ReferenceResult {
  bool found = false;
  std::vector<Pose2D> path;   // map frame; the headings are the start's, then the goal's
  double length_m = 0;        // of `path`
  double grid_length_m = 0;   // of the 8-connected A* path, before shortcutting
  std::size_t expanded = 0;   // A* expansions
  double ms = 0;              // wall time
};

// Poses in the map frame. Not found: a pose outside the grid or no passable chain of cells.
ReferenceResult grid_reference(const PlanningMap& map, const Pose2D& start, const Pose2D& goal);

}  // namespace mavi::planner
