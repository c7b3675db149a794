// Today's renderer, kept as the test's reference (reference_stereo_renderer.hpp).
#include "reference_stereo_renderer.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::sim::testing {
namespace {

// A hash of integer coordinates to 0..255, for textures (Squirrel-style integer noise).
inline std::uint32_t hash3(std::int32_t a, std::int32_t b, std::int32_t c) {
  std::uint32_t h = static_cast<std::uint32_t>(a) * 0x8DA6B343u ^
                    static_cast<std::uint32_t>(b) * 0xD8163841u ^
                    static_cast<std::uint32_t>(c) * 0xCB1AB31Fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return h;
}

// floor() without the library call (the build does not assume SSE4.1's roundsd).
inline std::int32_t fast_floor(double x) {
  const auto i = static_cast<std::int32_t>(x);
  return i - (x < i);
}

// Texture detail: two octaves of 2 cm and 8 cm blocks, -40..+40 around the base colour.
inline int detail(double u, double v) {
  const auto fine = hash3(fast_floor(u * 50.0), fast_floor(v * 50.0), 7) & 0xFF;
  const auto coarse = hash3(fast_floor(u * 12.5), fast_floor(v * 12.5), 11) & 0xFF;
  return (static_cast<int>(fine) + static_cast<int>(coarse)) * 80 / 510 - 40;
}

// A "diamond angle": a monotonic stand-in for atan2 over [0, 4) with one division and no
// trigonometry — the walls are looked up per pixel, so this is the hot path. The bins are uniform
// in this measure (not quite in angle: they are up to 1.41 × finer along the diagonals).
inline double diamond_angle(double dx, double dy) {
  if (dy >= 0) return dx >= 0 ? dy / (dx + dy + 1e-300) : 1 - dx / (-dx + dy);
  return dx < 0 ? 2 - dy / (-dx - dy) : 3 + dx / (dx - dy);
}

// The direction of a diamond angle (the inverse of the above, not normalised).
inline void diamond_direction(double p, double& dx, double& dy) {
  if (p < 1) {
    dx = 1 - p, dy = p;
  } else if (p < 2) {
    dx = 1 - p, dy = 2 - p;
  } else if (p < 3) {
    dx = p - 3, dy = 2 - p;
  } else {
    dx = p - 3, dy = p - 4;
  }
}

constexpr std::array<std::array<int, 3>, 8> kPalette{{{200, 190, 170},
                                                      {170, 190, 210},
                                                      {210, 180, 160},
                                                      {180, 210, 180},
                                                      {220, 210, 150},
                                                      {190, 170, 200},
                                                      {160, 160, 160},
                                                      {210, 200, 190}}};

inline void put(std::uint8_t* px, const std::array<int, 3>& base, int d) {
  for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(std::clamp(base[k] + d, 0, 255));
}

}  // namespace

ReferenceStereoRenderer::ReferenceStereoRenderer(const OccupancyMap& map, SceneOptions scene,
                                                 CameraModel camera, double baseline_m,
                                                 std::vector<WorldRegion> regions)
    : map_(map),
      scene_(scene),
      camera_(camera),
      baseline_(baseline_m),
      regions_(std::move(regions)) {
  const double f = camera_.focal_px(), cx = camera_.width / 2.0 - 0.5,
               cy = camera_.height / 2.0 - 0.5;
  rays_.resize(static_cast<std::size_t>(camera_.width) * camera_.height);
  for (int v = 0; v < camera_.height; ++v) {
    for (int u = 0; u < camera_.width; ++u) {
      double x = (u - cx) / f, y = (v - cy) / f, z = 1.0;
      if (camera_.kind == CameraModel::Kind::kFisheye) {
        // Equidistant: the distance from the centre is the angle from the axis. Outside the
        // image circle (the corners of a wide lens) there is no light: a zero ray, drawn black.
        const double theta = std::hypot(x, y), phi = std::atan2(y, x);
        if (theta > camera_.horizontal_fov / 2) {
          rays_[static_cast<std::size_t>(v) * camera_.width + u] = {0, 0, 0};
          continue;
        }
        x = std::sin(theta) * std::cos(phi);
        y = std::sin(theta) * std::sin(phi);
        z = std::cos(theta);
      }
      const double n = std::sqrt(x * x + y * y + z * z);
      rays_[static_cast<std::size_t>(v) * camera_.width + u] = {
          static_cast<float>(x / n), static_cast<float>(y / n), static_cast<float>(z / n)};
    }
  }
  surfaces_.resize(static_cast<std::size_t>(scene_.azimuth_bins));
  surface_count_.resize(surfaces_.size());
}

void ReferenceStereoRenderer::walk(double x, double y, double angle,
                                   std::array<Surface, kSurfaces>& out, std::uint8_t& count) const {
  // Along the ray (OccupancyMap::walk), every entry into an obstacle and the exit that follows,
  // until a full-height wall, kSurfaces obstacles or the range.
  count = 0;
  if (map_.blocked(x, y)) {  // the camera inside an obstacle: it sees only that
    out[0] = {0, 0, 0, static_cast<float>(scene_.wall_height), kPalette[0]};
    count = 1;
    return;
  }
  const double res = map_.resolution();
  const double dx = std::cos(angle), dy = std::sin(angle);
  bool inside = false;
  const bool stopped =
      map_.walk(x, y, angle, scene_.max_range, [&](double d, int ix, int iy, int axis) {
        const bool blocked = map_.cell(ix, iy) != OccupancyMap::Cell::kFree;
        if (blocked == inside) return true;
        if (inside) {  // leaving an obstacle
          out[count - 1].d_out = static_cast<float>(d);
          inside = false;
          return count < kSurfaces;
        }
        const double hx = x + dx * d, hy = y + dy * d;
        Surface f;
        f.d_in = f.d_out = static_cast<float>(d);
        f.s = static_cast<float>(axis == 0 ? hy : hx);
        f.height = static_cast<float>(scene_.wall_height);
        f.colour = kPalette[hash3(fast_floor((hx - map_.origin_x()) / 4.0),
                                  fast_floor((hy - map_.origin_y()) / 4.0), axis) %
                            kPalette.size()];
        // The region is the one the obstacle's cell lies in (the entry point itself is on the
        // cell's edge, and rounding may put it just outside a region's box).
        const double cx = map_.origin_x() + (ix + 0.5) * res,
                     cy = map_.origin_y() + (iy + 0.5) * res;
        for (const WorldRegion& r : regions_) {
          if (r.contains(cx, cy)) {
            f.height = static_cast<float>(r.wall_height);
            f.colour = r.colour;
            break;
          }
        }
        out[count++] = f;
        inside = true;
        return f.height < scene_.wall_height;  // a full wall: nothing behind it shows
      });
  if (!stopped && inside) out[count - 1].d_out = static_cast<float>(scene_.max_range);
}

void ReferenceStereoRenderer::render(const Transform3& head, RgbImage& left, RgbImage& right) {
  render_one(head, +baseline_ / 2, left);
  render_one(head, -baseline_ / 2, right);
}

void ReferenceStereoRenderer::render_one(const Transform3& head, double y_offset, RgbImage& out) {
  out.width = camera_.width;
  out.height = camera_.height;
  out.data.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const auto& R = head.r;
  // The camera centre: the head point moved along the head's y axis.
  const double px = head.t[0] + R[1] * y_offset, py = head.t[1] + R[4] * y_offset,
               pz = head.t[2] + R[7] * y_offset;
  // Optical axes in the head frame: x_opt = −y_head, y_opt = −z_head, z_opt = x_head; so a ray
  // (a, b, c) in the optical frame is (c, −a, −b) in the head frame, then R into the world.
  const int bins = scene_.azimuth_bins;
  const double bin_width = 4.0 / bins;  // in diamond angle
  for (int i = 0; i < bins; ++i) {
    double ux, uy;
    diamond_direction((i + 0.5) * bin_width, ux, uy);
    walk(px, py, std::atan2(uy, ux), surfaces_[static_cast<std::size_t>(i)],
         surface_count_[static_cast<std::size_t>(i)]);
  }
  const double H = scene_.wall_height;
  std::uint8_t* px_out = out.data.data();
  for (const auto& ray : rays_) {
    const double a = ray[0], b = ray[1], c = ray[2];
    if (a == 0 && b == 0 && c == 0) {  // outside a fisheye's image circle
      px_out[0] = px_out[1] = px_out[2] = 0;
      px_out += 3;
      continue;
    }
    const double hx = c, hy = -a, hz = -b;
    const double dx = R[0] * hx + R[1] * hy + R[2] * hz, dy = R[3] * hx + R[4] * hy + R[5] * hz,
                 dz = R[6] * hx + R[7] * hy + R[8] * hz;
    const double horizontal = std::hypot(dx, dy);
    const auto bin = static_cast<std::size_t>(
        std::clamp(static_cast<int>(diamond_angle(dx, dy) / bin_width), 0, bins - 1));
    const double slope =
        horizontal > 1e-9 ? dz / horizontal : (dz > 0 ? 1e9 : -1e9);  // height gained per m
    bool drawn = false;
    for (int k = 0; k < surface_count_[bin] && !drawn; ++k) {
      const Surface& f = surfaces_[bin][static_cast<std::size_t>(k)];
      const double z_in = pz + f.d_in * slope;
      if (z_in < 0) break;  // the floor comes first
      if (z_in <= f.height) {
        put(px_out, f.colour, detail(f.s, z_in));  // the side facing the camera
        drawn = true;
      } else if (pz + f.d_out * slope <= f.height) {
        // Over the side, down onto the top: where the ray comes down to the top's height.
        const double d = (f.height - pz) / slope, tx = px + dx / horizontal * d,
                     ty = py + dy / horizontal * d;
        std::array<int, 3> top = f.colour;
        for (auto& c : top) c = c * 9 / 10;
        put(px_out, top, detail(tx, ty));
        drawn = true;
      }
    }
    if (drawn) {
    } else if (dz < 0) {
      const double t = -pz / dz, fx = px + t * dx, fy = py + t * dy;
      const bool dark = (fast_floor(fx * 2.0) + fast_floor(fy * 2.0)) & 1;
      put(px_out, dark ? std::array<int, 3>{120, 95, 70} : std::array<int, 3>{160, 130, 95},
          detail(fx, fy));
    } else {
      const double t = (H - pz) / dz, fx = px + t * dx, fy = py + t * dy;
      put(px_out, {235, 235, 230}, detail(fx, fy) / 4);
    }
    px_out += 3;
  }
}

}  // namespace mavi::sim::testing
