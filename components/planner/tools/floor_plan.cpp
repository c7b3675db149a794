#include "floor_plan.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace mavi::planner::floor_plan {

mapping::OccupancyGrid empty_grid(double size_x, double size_y, double resolution) {
  mapping::OccupancyGrid grid;
  grid.resolution = resolution;
  grid.width = int(std::lround(size_x / resolution));
  grid.height = int(std::lround(size_y / resolution));
  grid.data.assign(std::size_t(grid.width) * grid.height, 0);
  return grid;
}

void fill(mapping::OccupancyGrid& grid, double x0, double y0, double x1, double y1,
          std::int8_t value) {
  // Centre (i + 0.5)·res in [x0, x1)  ⇔  i in [x0/res − 0.5, x1/res − 0.5); the 1e-9 keeps sides
  // on cell boundaries from being lost to rounding.
  const double r = grid.resolution;
  const int i0 = std::max(0, int(std::ceil(x0 / r - 0.5 - 1e-9))),
            i1 = std::min(grid.width, int(std::ceil(x1 / r - 0.5 - 1e-9)));
  const int j0 = std::max(0, int(std::ceil(y0 / r - 0.5 - 1e-9))),
            j1 = std::min(grid.height, int(std::ceil(y1 / r - 0.5 - 1e-9)));
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) grid.data[std::size_t(j) * grid.width + i] = value;
}

namespace {

struct Rect {
  double x0, y0, x1, y1;
};

struct Door {  // a gap in a wall: centre and half-width along the wall, the wall's axis
  double cx, cy, half;
};

class Builder {
 public:
  Builder(std::uint64_t seed, double size, double res) : rng_(seed), size_(size), res_(res) {}

  mapping::OccupancyGrid build() {
    const double wall = 0.15, corridor = 2.0;
    walls_.push_back({0, 0, size_, wall});
    walls_.push_back({0, size_ - wall, size_, size_});
    walls_.push_back({0, 0, wall, size_});
    walls_.push_back({size_ - wall, 0, size_, size_});
    // The corridors: one across (y in [cy, cy + 2]) and one along (x in [cx, cx + 2]).
    const double cy = snap(uniform(0.35, 0.55) * size_), cx = snap(uniform(0.3, 0.6) * size_);
    const double t = kWall;
    const Rect quarters[4] = {{wall, wall, cx - t, cy - t},
                              {cx + corridor + t, wall, size_ - wall, cy - t},
                              {wall, cy + corridor + t, cx - t, size_ - wall},
                              {cx + corridor + t, cy + corridor + t, size_ - wall, size_ - wall}};
    for (const Rect& q : quarters) {
      std::vector<Rect> rooms;
      split(q, rooms);
      bool opened = false;
      std::vector<std::pair<Rect, int>> facing;  // a room and which of its sides faces a corridor
      for (const Rect& r : rooms) {
        if (std::abs(r.y1 - (cy - t)) < 1e-6) facing.push_back({r, 0});
        if (std::abs(r.y0 - (cy + corridor + t)) < 1e-6) facing.push_back({r, 1});
        if (std::abs(r.x1 - (cx - t)) < 1e-6) facing.push_back({r, 2});
        if (std::abs(r.x0 - (cx + corridor + t)) < 1e-6) facing.push_back({r, 3});
      }
      for (std::size_t k = 0; k < facing.size(); ++k) {
        const bool last = k + 1 == facing.size();
        if (uniform(0, 1) < 0.7 || (last && !opened)) {
          door_in_side(facing[k].first, facing[k].second);
          opened = true;
        }
      }
      for (const Rect& r : rooms) rooms_.push_back(r);
    }
    // Below and above the corridor across, open where the corridor along crosses it.
    walls_.push_back({wall, cy - t, cx, cy});
    walls_.push_back({cx + corridor, cy - t, size_ - wall, cy});
    walls_.push_back({wall, cy + corridor, cx, cy + corridor + t});
    walls_.push_back({cx + corridor, cy + corridor, size_ - wall, cy + corridor + t});
    walls_.push_back({cx - t, wall, cx, cy - t});  // the corridor along, below
    walls_.push_back({cx + corridor, wall, cx + corridor + t, cy - t});
    walls_.push_back({cx - t, cy + corridor + t, cx, size_ - wall});  // and above
    walls_.push_back({cx + corridor, cy + corridor + t, cx + corridor + t, size_ - wall});

    mapping::OccupancyGrid grid = empty_grid(size_, size_, res_);
    for (const Rect& w : walls_) fill(grid, w.x0, w.y0, w.x1, w.y1, 100);
    for (const Rect& d : door_cuts_) fill(grid, d.x0, d.y0, d.x1, d.y1, 0);
    for (const Rect& r : rooms_) furnish(grid, r);
    return grid;
  }

 private:
  static constexpr double kWall = 0.1, kMinRoom = 3.5, kMaxRoom = 9.0;

  double uniform(double a, double b) { return a + (b - a) * double(rng_() >> 11) * 0x1.0p-53; }
  double snap(double v) const { return std::round(v / res_) * res_; }

  bool near_door(double x, double y, double reach) const {
    for (const Door& d : doors_)
      if (std::hypot(x - d.cx, y - d.cy) < d.half + reach) return true;
    return false;
  }

  // A door in the wall on side `side` (0 top, 1 bottom, 2 right, 3 left) of room r, cut through
  // the wall's thickness beyond that side.
  void door_in_side(const Rect& r, int side) {
    const double width = snap(uniform(0.9, 1.2));
    if (side <= 1) {
      const double lo = r.x0 + 0.5, hi = r.x1 - 0.5 - width;
      if (hi <= lo) return;
      const double x = snap(uniform(lo, hi));
      const double y0 = side == 0 ? r.y1 : r.y0 - kWall, y1 = side == 0 ? r.y1 + kWall : r.y0;
      door_cuts_.push_back({x, y0 - 1e-3, x + width, y1 + 1e-3});
      doors_.push_back({x + width / 2, (y0 + y1) / 2, width / 2});
    } else {
      const double lo = r.y0 + 0.5, hi = r.y1 - 0.5 - width;
      if (hi <= lo) return;
      const double y = snap(uniform(lo, hi));
      const double x0 = side == 2 ? r.x1 : r.x0 - kWall, x1 = side == 2 ? r.x1 + kWall : r.x0;
      door_cuts_.push_back({x0 - 1e-3, y, x1 + 1e-3, y + width});
      doors_.push_back({(x0 + x1) / 2, y + width / 2, width / 2});
    }
  }

  // Binary space partition: split across the longer side at a seeded place that keeps both
  // parts >= kMinRoom and the new wall clear of the doors already in the walls it meets.
  void split(const Rect& r, std::vector<Rect>& rooms) {
    const double w = r.x1 - r.x0, h = r.y1 - r.y0;
    const bool can_x = w >= 2 * kMinRoom + kWall, can_y = h >= 2 * kMinRoom + kWall;
    const bool small = w <= kMaxRoom && h <= kMaxRoom;
    if ((!can_x && !can_y) || (small && uniform(0, 1) < 0.4)) {
      rooms.push_back(r);
      return;
    }
    const bool across_x = can_x && (!can_y || w > h || (w == h && uniform(0, 1) < 0.5));
    for (int attempt = 0; attempt < 20; ++attempt) {
      if (across_x) {  // a wall x in [s, s + kWall), from y0 to y1
        const double s = snap(uniform(r.x0 + kMinRoom, r.x1 - kMinRoom - kWall));
        if (near_door(s, r.y0, 0.6) || near_door(s, r.y1, 0.6) || near_door(s + kWall, r.y0, 0.6) ||
            near_door(s + kWall, r.y1, 0.6))
          continue;
        walls_.push_back({s, r.y0, s + kWall, r.y1});
        const Rect a{r.x0, r.y0, s, r.y1}, b{s + kWall, r.y0, r.x1, r.y1};
        door_in_side(a, 2);
        if (h > 8 && uniform(0, 1) < 0.3) door_in_side(a, 2);
        split(a, rooms);
        split(b, rooms);
      } else {
        const double s = snap(uniform(r.y0 + kMinRoom, r.y1 - kMinRoom - kWall));
        if (near_door(r.x0, s, 0.6) || near_door(r.x1, s, 0.6) || near_door(r.x0, s + kWall, 0.6) ||
            near_door(r.x1, s + kWall, 0.6))
          continue;
        walls_.push_back({r.x0, s, r.x1, s + kWall});
        const Rect a{r.x0, r.y0, r.x1, s}, b{r.x0, s + kWall, r.x1, r.y1};
        door_in_side(a, 0);
        if (w > 8 && uniform(0, 1) < 0.3) door_in_side(a, 0);
        split(a, rooms);
        split(b, rooms);
      }
      return;
    }
    rooms.push_back(r);
  }

  // Blocks against a wall (desks, shelves) or free-standing (tables), clear of the doors.
  void furnish(mapping::OccupancyGrid& grid, const Rect& r) {
    const int count = int(uniform(0, 4.999));
    for (int k = 0; k < count; ++k) {
      for (int attempt = 0; attempt < 10; ++attempt) {
        const double a = snap(uniform(0.6, 2.0)), b = snap(uniform(0.4, 1.0));
        const bool rotate = uniform(0, 1) < 0.5;
        const double bw = rotate ? b : a, bh = rotate ? a : b;
        if (bw > r.x1 - r.x0 - 2.5 || bh > r.y1 - r.y0 - 2.5) continue;
        double x, y;
        const double place = uniform(0, 1);
        if (place < 0.25)
          x = r.x0, y = snap(uniform(r.y0, r.y1 - bh));
        else if (place < 0.5)
          x = r.x1 - bw, y = snap(uniform(r.y0, r.y1 - bh));
        else if (place < 0.75)
          x = snap(uniform(r.x0, r.x1 - bw)), y = r.y0;
        else
          x = snap(uniform(r.x0 + 1.2, r.x1 - 1.2 - bw)),
          y = snap(uniform(r.y0 + 1.2, r.y1 - 1.2 - bh));
        bool clear = true;
        for (const Door& d : doors_)
          if (d.cx > x - 1.3 - d.half && d.cx < x + bw + 1.3 + d.half && d.cy > y - 1.3 - d.half &&
              d.cy < y + bh + 1.3 + d.half)
            clear = false;
        if (!clear) continue;
        fill(grid, x, y, x + bw, y + bh, 100);
        break;
      }
    }
  }

  std::mt19937_64 rng_;
  double size_, res_;
  std::vector<Rect> walls_, door_cuts_, rooms_;
  std::vector<Door> doors_;
};

}  // namespace

mapping::OccupancyGrid office_floor(std::uint64_t seed, double size, double resolution) {
  return Builder(seed, size, resolution).build();
}

}  // namespace mavi::planner::floor_plan
