#include "mavi/mapping/tiled_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace mavi::mapping {

void MapTile::refresh_levels() {
  constexpr int n1 = kTileSize / 2, n2 = kTileSize / 4;
  for (int y = 0; y < n1; ++y)
    for (int x = 0; x < n1; ++x) {
      const int i = 2 * y * kTileSize + 2 * x;
      level1[y * n1 + x] = std::max(std::max(level0[i], level0[i + 1]),
                                    std::max(level0[i + kTileSize], level0[i + kTileSize + 1]));
    }
  for (int y = 0; y < n2; ++y)
    for (int x = 0; x < n2; ++x) {
      const int i = 2 * y * n1 + 2 * x;
      level2[y * n2 + x] = std::max(std::max(level1[i], level1[i + 1]),
                                    std::max(level1[i + n1], level1[i + n1 + 1]));
    }
  dirty = false;
}

TiledMap::TiledMap(double resolution) : resolution_(resolution) {}

std::pair<int, int> TiledMap::counts(int ix, int iy) const {
  const int tx = (ix >> kTileShift) - tx0_, ty = (iy >> kTileShift) - ty0_;
  if (tx < 0 || ty < 0 || tx >= ntx_ || ty >= nty_) return {0, 0};
  const MapTile* tile = tiles_[static_cast<std::size_t>(ty) * ntx_ + tx].get();
  if (tile == nullptr) return {0, 0};
  const int local = ((iy & (kTileSize - 1)) << kTileShift) | (ix & (kTileSize - 1));
  return {tile->hits[local], tile->visits[local]};
}

void TiledMap::grow_to(int tx, int ty) {
  if (ntx_ == 0) {
    tx0_ = tx - 4, ty0_ = ty - 4, ntx_ = 9, nty_ = 9;
    tiles_.assign(81, nullptr);
    return;
  }
  // Grow by at least 8 tiles on the side that needs it, so that a robot driving off the map
  // re-allocates the (small) pointer window rarely.
  const int nx0 = std::min(tx0_, tx < tx0_ ? tx - 8 : tx0_);
  const int ny0 = std::min(ty0_, ty < ty0_ ? ty - 8 : ty0_);
  const int nx1 = std::max(tx0_ + ntx_, tx >= tx0_ + ntx_ ? tx + 9 : tx0_ + ntx_);
  const int ny1 = std::max(ty0_ + nty_, ty >= ty0_ + nty_ ? ty + 9 : ty0_ + nty_);
  std::vector<std::shared_ptr<MapTile>> grown(static_cast<std::size_t>(nx1 - nx0) * (ny1 - ny0));
  for (int y = 0; y < nty_; ++y)
    for (int x = 0; x < ntx_; ++x)
      grown[static_cast<std::size_t>(y + ty0_ - ny0) * (nx1 - nx0) + (x + tx0_ - nx0)] =
          std::move(tiles_[static_cast<std::size_t>(y) * ntx_ + x]);
  tiles_ = std::move(grown);
  tx0_ = nx0, ty0_ = ny0, ntx_ = nx1 - nx0, nty_ = ny1 - ny0;
}

MapTile& TiledMap::writable_tile(int tx, int ty) {
  if (tx < tx0_ || ty < ty0_ || tx >= tx0_ + ntx_ || ty >= ty0_ + nty_) grow_to(tx, ty);
  std::shared_ptr<MapTile>& slot = tiles_[static_cast<std::size_t>(ty - ty0_) * ntx_ + (tx - tx0_)];
  if (!slot) {
    slot = std::make_shared<MapTile>();
  } else if (slot.use_count() > 1) {
    // Shared with another particle's map: this map gets its own copy. Particles are updated on
    // several threads; a copy made by another thread ends with its release of the old tile, and
    // the acquire fence below orders this map's later writes after that copy's reads.
    slot = std::make_shared<MapTile>(*slot);
    slot->dirty = false;
  }
  std::atomic_thread_fence(std::memory_order_acquire);
  MapTile& tile = *slot;
  if (!tile.dirty) {
    tile.dirty = true;
    dirty_.push_back(&tile);
  }
  return tile;
}

namespace {
void count(MapTile& tile, int local, bool hit) {
  if (tile.visits[local] == std::numeric_limits<std::uint16_t>::max()) {
    // Saturated: halve both counts, which keeps the ratio and lets new evidence count.
    tile.visits[local] /= 2;
    tile.hits[local] /= 2;
  }
  ++tile.visits[local];
  if (hit) ++tile.hits[local];
  tile.level0[local] = static_cast<float>(tile.hits[local]) / tile.visits[local];
}
}  // namespace

void TiledMap::touch(int ix, int iy, bool hit) {
  MapTile& tile = writable_tile(ix >> kTileShift, iy >> kTileShift);
  count(tile, ((iy & (kTileSize - 1)) << kTileShift) | (ix & (kTileSize - 1)), hit);
}

void TiledMap::add_beam(double sx, double sy, double ex, double ey, bool hit) {
  const int x0 = static_cast<int>(std::floor(sx / resolution_)),
            y0 = static_cast<int>(std::floor(sy / resolution_));
  const int x1 = static_cast<int>(std::floor(ex / resolution_)),
            y1 = static_cast<int>(std::floor(ey / resolution_));
  // Bresenham's line from the sensor's cell to the end's, the end excluded; the tile in use is
  // kept so that the common case, the next cell in the same tile, costs no lookup.
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int step_x = x0 < x1 ? 1 : -1, step_y = y0 < y1 ? 1 : -1;
  int err = dx + dy, x = x0, y = y0;
  int cached_tx = std::numeric_limits<int>::min(), cached_ty = 0;
  MapTile* cached = nullptr;
  while (x != x1 || y != y1) {
    const int tx = x >> kTileShift, ty = y >> kTileShift;
    if (tx != cached_tx || ty != cached_ty) {
      cached = &writable_tile(tx, ty);
      cached_tx = tx, cached_ty = ty;
    }
    count(*cached, ((y & (kTileSize - 1)) << kTileShift) | (x & (kTileSize - 1)), false);
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x += step_x;
    if (e2 <= dx) err += dx, y += step_y;
  }
  if (hit) touch(x1, y1, true);
}

void TiledMap::finish_update() {
  for (MapTile* tile : dirty_) tile->refresh_levels();
  dirty_.clear();
}

void TiledMap::set_cell(int ix, int iy, int hits, int visits) {
  MapTile& tile = writable_tile(ix >> kTileShift, iy >> kTileShift);
  const int local = ((iy & (kTileSize - 1)) << kTileShift) | (ix & (kTileSize - 1));
  visits = std::clamp(visits, 0, 65535);
  tile.visits[local] = static_cast<std::uint16_t>(visits);
  tile.hits[local] = static_cast<std::uint16_t>(std::clamp(hits, 0, visits));
  tile.level0[local] = visits > 0 ? static_cast<float>(tile.hits[local]) / visits : 0.0f;
}

OccupancyGrid TiledMap::to_grid(double occupied_above) const {
  OccupancyGrid grid;
  grid.resolution = resolution_;
  int min_tx = std::numeric_limits<int>::max(), min_ty = min_tx,
      max_tx = std::numeric_limits<int>::min(), max_ty = max_tx;
  for (int y = 0; y < nty_; ++y)
    for (int x = 0; x < ntx_; ++x)
      if (tiles_[static_cast<std::size_t>(y) * ntx_ + x]) {
        min_tx = std::min(min_tx, x), max_tx = std::max(max_tx, x);
        min_ty = std::min(min_ty, y), max_ty = std::max(max_ty, y);
      }
  if (min_tx > max_tx) return grid;
  grid.width = (max_tx - min_tx + 1) * kTileSize;
  grid.height = (max_ty - min_ty + 1) * kTileSize;
  grid.origin_x = (min_tx + tx0_) * kTileSize * resolution_;
  grid.origin_y = (min_ty + ty0_) * kTileSize * resolution_;
  grid.data.assign(static_cast<std::size_t>(grid.width) * grid.height, -1);
  for (int ty = min_ty; ty <= max_ty; ++ty)
    for (int tx = min_tx; tx <= max_tx; ++tx) {
      const MapTile* tile = tiles_[static_cast<std::size_t>(ty) * ntx_ + tx].get();
      if (tile == nullptr) continue;
      for (int cy = 0; cy < kTileSize; ++cy)
        for (int cx = 0; cx < kTileSize; ++cx) {
          const int local = cy * kTileSize + cx;
          if (tile->visits[local] == 0) continue;
          const std::size_t gx = static_cast<std::size_t>(tx - min_tx) * kTileSize + cx;
          const std::size_t gy = static_cast<std::size_t>(ty - min_ty) * kTileSize + cy;
          grid.data[gy * grid.width + gx] = tile->level0[local] > occupied_above ? 100 : 0;
        }
    }
  return grid;
}

std::size_t TiledMap::tile_count() const {
  return static_cast<std::size_t>(
      std::count_if(tiles_.begin(), tiles_.end(), [](const auto& t) { return t != nullptr; }));
}

std::size_t TiledMap::unique_tile_count() const {
  return static_cast<std::size_t>(std::count_if(tiles_.begin(), tiles_.end(), [](const auto& t) {
    return t != nullptr && t.use_count() == 1;
  }));
}

}  // namespace mavi::mapping
