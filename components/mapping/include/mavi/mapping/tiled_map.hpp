#pragma once
// The per-particle occupancy map of the particle filter: a grid of 32 × 32-cell tiles held by
// shared pointers, so that a particle copied by resampling shares every tile with its parent and
// copies a tile only when it writes to it (copy on write). A map of Intel's lab is some 600 tiles;
// a particle's scan touches a few dozen, so the particles together hold a few times one map rather
// than one map each (Grisetti et al. 2007 §V share the map in a tree for the same reason).
//
// Each cell counts the beams that ended in it (hits) and the beams that reached it (visits);
// its occupancy is hits / visits, the "reflection map" Gmapping uses, 0 where never seen. Each tile
// keeps two coarser levels, the maximum over 2 × 2 and 4 × 4 cells, for the scan matcher's
// coarse-to-fine search (a wall smeared over four cells pulls a pose from four cells away).
//
// Cells are indexed from the world origin (cell i spans [i·r, (i+1)·r)), so indices are signed
// and the map grows in any direction without moving what it holds.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mavi/mapping/occupancy_grid.hpp"

namespace mavi::mapping {

inline constexpr int kTileShift = 5;
inline constexpr int kTileSize = 1 << kTileShift;  // cells per tile side
inline constexpr int kLevels = 3;                  // 1, 2 and 4 cells per matcher cell

struct MapTile {
  std::array<std::uint16_t, kTileSize * kTileSize> hits{};
  std::array<std::uint16_t, kTileSize * kTileSize> visits{};
  // level 0: hits / visits; level 1: max over 2 × 2; level 2: max over 4 × 4.
  std::array<float, kTileSize * kTileSize> level0{};
  std::array<float, kTileSize * kTileSize / 4> level1{};
  std::array<float, kTileSize * kTileSize / 16> level2{};
  bool dirty = false;  // level 1 and 2 are out of date

  void refresh_levels();
};

class TiledMap {
 public:
  explicit TiledMap(double resolution = 0.05);

  double resolution() const { return resolution_; }

  // Occupancy at a level (0 finest) for a cell index of that level; 0 outside what was seen.
  float value(int level, int ix, int iy) const {
    const int shift = kTileShift - level;
    const int tx = (ix >> shift) - tx0_, ty = (iy >> shift) - ty0_;
    if (tx < 0 || ty < 0 || tx >= ntx_ || ty >= nty_) return 0.0f;
    const MapTile* tile = tiles_[static_cast<std::size_t>(ty) * ntx_ + tx].get();
    if (tile == nullptr) return 0.0f;
    const int mask = (1 << shift) - 1;
    const int local = ((iy & mask) << shift) | (ix & mask);
    return level == 0   ? tile->level0[local]
           : level == 1 ? tile->level1[local]
                        : tile->level2[local];
  }
  // Hits and visits of a finest-level cell (0, 0 outside).
  std::pair<int, int> counts(int ix, int iy) const;

  // A beam from the sensor at (sx, sy) (world, m): the cells it crosses get a visit; if `hit`,
  // the cell of its end gets a visit and a hit. Levels 1 and 2 are refreshed by finish_update().
  void add_beam(double sx, double sy, double ex, double ey, bool hit);
  void finish_update();

  // Marks a cell as seen `visits` times with `hits` hits (for loading a fixed map).
  void set_cell(int ix, int iy, int hits, int visits);

  // The seen part of the map as an occupancy grid: a cell seen at least once is occupied when
  // hits / visits exceeds `occupied_above`, else free.
  OccupancyGrid to_grid(double occupied_above = 0.25) const;

  std::size_t tile_count() const;         // tiles this map holds
  std::size_t unique_tile_count() const;  // of them, held by no other map

 private:
  MapTile& writable_tile(int tx, int ty);  // world tile index; grows the window, copies if shared
  void grow_to(int tx, int ty);
  void touch(int ix, int iy, bool hit);

  double resolution_;
  int tx0_ = 0, ty0_ = 0, ntx_ = 0, nty_ = 0;  // the window of tiles held, in world tile indices
  std::vector<std::shared_ptr<MapTile>> tiles_;
  std::vector<MapTile*> dirty_;
};

}  // namespace mavi::mapping
