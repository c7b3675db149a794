#pragma once
// A coarse route from start to goal, which the planner's samplers favour (guided_sampler): in a
// building the hard part of sampling-based planning is finding which doors to take, and a grid
// search over blocks of cells settles that in a few milliseconds, where uniform samples take
// thousands of iterations. The route only biases where samples fall (a share of them, the rest
// uniform, so the planners keep their guarantees); OMPL still finds and optimises the path.
//
// The blocks are about block_m square (a whole number of cells); a block is passable when some
// cell in it may hold a valid state (PlanningMap::possibly_free), and two neighbouring blocks
// are joined when a possibly-free cell of one touches (8-connected) one of the other. So a
// passage as narrow as the base itself has a route through it: requiring every cell of a block
// to be possibly free closed the flat's 0.9 m doors, and a corridor beside a box, to the
// 0.66 × 0.60 m base (its centre's free strip is 2 cells wide there), and the guide led the
// planner the long way round. Sound, since possibly-free cells lie at least r_i + m from every
// obstacle, more than a block's diagonal for any base that matters here: two of them in one block
// see each other. 8-connected A* (Hart, Nilsson & Raphael 1968) on the blocks; the start's and
// the goal's blocks count as passable. Grid frame throughout.
#include <utility>
#include <vector>

#include "mavi/planner/planning_map.hpp"

namespace mavi::planner {

class GuideRoute {
 public:
  GuideRoute() = default;
  explicit GuideRoute(std::vector<std::pair<double, double>> points);

  bool empty() const { return points_.size() < 2; }
  double length() const { return cumulative_.empty() ? 0 : cumulative_.back(); }
  const std::vector<std::pair<double, double>>& points() const { return points_; }
  // The point at arc length s along the route (clamped to [0, length]).
  std::pair<double, double> at(double s) const;

 private:
  std::vector<std::pair<double, double>> points_;
  std::vector<double> cumulative_;
};

// Empty when there is no route over passable blocks.
GuideRoute guide_route(const PlanningMap& map, double start_x, double start_y, double goal_x,
                       double goal_y, double block_m = 0.2);

}  // namespace mavi::planner
