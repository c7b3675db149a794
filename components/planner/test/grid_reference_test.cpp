#include "mavi/planner/grid_reference.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "floor_plan.hpp"
#include "test_maps.hpp"

namespace mavi::planner {
namespace {

TEST(GridReference, StraightWhereNothingIsInTheWay) {
  const PlanningMap map(floor_plan::empty_grid(10, 6, 0.05));
  const ReferenceResult r = grid_reference(map, {1.0, 3.0, 0}, {9.0, 4.0, 0});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length_m, std::hypot(8.0, 1.0), 1e-9);
  EXPECT_EQ(r.path.size(), 2u);
}

// Around a disc, the footprint that may turn as it likes keeps its centre r + r_i + margin from
// the disc's centre (it faces the disc square-on), so the shortest path is two tangents and an arc
// of that circle.
TEST(GridReference, WithinTwoPercentOfTheShortestPathAroundADisc) {
  const double r = 1.0;
  const PlanningMap map(test::disc_map(r));
  const double rc = r + 0.21 + 0.05, d = 5.0;  // start and goal 5 m either side of the centre
  const double analytic = 2 * std::sqrt(d * d - rc * rc) + rc * (M_PI - 2 * std::acos(rc / d));
  const ReferenceResult ref = grid_reference(map, {1.0, 3.0, 0}, {11.0, 3.0, 0});
  ASSERT_TRUE(ref.found);
  EXPECT_NEAR(ref.length_m, analytic, 0.02 * analytic);
  EXPECT_GT(ref.length_m, 10.0 + 1e-3);  // it did go round
  RecordProperty("analytic_m", std::to_string(analytic));
  RecordProperty("reference_m", std::to_string(ref.length_m));
  std::printf("disc: analytic %.4f m, reference %.4f m (%+.2f %%)\n", analytic, ref.length_m,
              100 * (ref.length_m / analytic - 1));
}

TEST(GridReference, NothingThroughAClosedWall) {
  const ReferenceResult r =
      grid_reference(PlanningMap(test::doorway_map(0.42)), {1.0, 1.5, 0}, {3.0, 1.5, 0});
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.path.empty());
}

TEST(GridReference, ThroughADoorwaySquareOn) {
  const ReferenceResult r =
      grid_reference(PlanningMap(test::doorway_map(0.62)), {1.0, 1.51, 0}, {3.0, 1.51, 0});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length_m, 2.0, 0.02);
}

}  // namespace
}  // namespace mavi::planner
