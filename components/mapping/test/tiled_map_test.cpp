#include "mavi/mapping/tiled_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mavi::mapping;

TEST(TiledMap, ABeamVisitsTheCellsItCrossesAndHitsItsEnd) {
  TiledMap map(0.1);
  map.add_beam(0.05, 0.05, 1.05, 0.05, true);
  map.finish_update();
  for (int i = 0; i < 10; ++i) EXPECT_EQ(map.counts(i, 0), std::make_pair(0, 1)) << i;
  EXPECT_EQ(map.counts(10, 0), std::make_pair(1, 1));
  EXPECT_EQ(map.counts(11, 0), std::make_pair(0, 0));
  EXPECT_FLOAT_EQ(map.value(0, 10, 0), 1.0f);
  EXPECT_FLOAT_EQ(map.value(0, 5, 0), 0.0f);
}

TEST(TiledMap, CoarseLevelsHoldTheMaximumOfTheirCells) {
  TiledMap map(0.1);
  map.add_beam(0.05, 0.05, 0.55, 0.35, true);  // ends in cell (5, 3)
  map.finish_update();
  EXPECT_FLOAT_EQ(map.value(1, 2, 1), 1.0f);  // level 1 cell (2, 1) covers cells 4…5 × 2…3
  EXPECT_FLOAT_EQ(map.value(2, 1, 0), 1.0f);  // level 2 cell (1, 0) covers cells 4…7 × 0…3
  EXPECT_FLOAT_EQ(map.value(2, 0, 0), 0.0f);
}

TEST(TiledMap, NegativeCoordinatesAndGrowthKeepWhatWasThere) {
  TiledMap map(0.05);
  map.add_beam(0, 0, -3.0, -2.0, true);
  map.add_beam(0, 0, 40.0, 25.0, true);  // far outside the first window: it grows
  map.finish_update();
  EXPECT_EQ(map.counts(-60, -40).first, 1);
  EXPECT_EQ(map.counts(800, 500).first, 1);
}

TEST(TiledMap, ACopySharesItsTilesUntilItWrites) {
  TiledMap a(0.1);
  a.add_beam(0.05, 0.05, 1.05, 0.05, true);
  a.add_beam(0.05, 0.05, 0.05, 8.05, true);  // a second tile
  a.finish_update();
  const std::size_t tiles = a.tile_count();
  ASSERT_GE(tiles, 2u);
  TiledMap b = a;
  EXPECT_EQ(a.unique_tile_count(), 0u);
  b.add_beam(0.05, 0.05, 1.05, 0.05, true);  // only the first tile changes
  b.finish_update();
  EXPECT_EQ(b.unique_tile_count(), 1u);
  EXPECT_EQ(a.counts(10, 0), std::make_pair(1, 1)) << "the copy's write reached the original";
  EXPECT_EQ(b.counts(10, 0), std::make_pair(2, 2));
  EXPECT_EQ(a.counts(0, 80), b.counts(0, 80));
}

TEST(TiledMap, TheGridShowsOccupiedFreeAndUnknown) {
  TiledMap map(0.1);
  for (int k = 0; k < 3; ++k) map.add_beam(0.05, 0.05, 1.05, 0.05, true);
  map.finish_update();
  const OccupancyGrid grid = map.to_grid(0.25);
  ASSERT_GT(grid.width, 0);
  const int ox = static_cast<int>(std::lround(-grid.origin_x / 0.1)),
            oy = static_cast<int>(std::lround(-grid.origin_y / 0.1));
  EXPECT_EQ(grid.at(ox + 10, oy), 100);
  EXPECT_EQ(grid.at(ox + 5, oy), 0);
  EXPECT_EQ(grid.at(ox + 5, oy + 5), -1);
}
