#pragma once
// The reference the OMPL paths are measured against: the shortest any-angle path on the grid.
// Lazy Theta* (Nash, Koenig & Tovey 2010, the lazy form of Theta*: Nash, Daniel, Koenig & Felner
// 2007), i.e. A* on the 8-connected grid in which a cell may take its parent's parent as parent
// when the straight segment between them is clear, over the cells whose centre is a valid state
// (PlanningMap::valid) for at least one of 16 headings in [0, π) — the base is holonomic and may
// turn where it likes, so a cell is passable if the footprint fits there in some heading. A step
// may not cut a blocked corner; a segment is clear if every cell it crosses is passable
// (Amanatides & Woo 1987 traversal, both cells beside a lattice point it passes exactly). Then one
// pass of line-of-sight shortcuts from the exact start and goal positions.
//
// The start's and the goal's own cells count as passable (their exact poses are the caller's
// business), and the path runs from the exact start to the exact goal position. It ignores the
// turning between cells, and Theta*'s paths come close to the true any-angle shortest ones
// (grid_reference_test: 0.25 % over the analytic shortest path around a disc, most of it the
// model's conservatism), so it is a fair to slightly optimistic yardstick for OMPL's lengths.
#include <cstddef>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner {

struct ReferenceResult {
  bool found = false;
  std::vector<Pose2D> path;  // map frame; the headings are the start's, then the goal's
  double length_m = 0;       // of `path`
  std::size_t expanded = 0;  // Theta* expansions
  double ms = 0;             // wall time
};

// Poses in the map frame. Not found: a pose outside the grid or no passable chain of cells.
ReferenceResult grid_reference(const PlanningMap& map, const Pose2D& start, const Pose2D& goal);

}  // namespace mavi::planner
