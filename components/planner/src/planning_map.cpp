#include "mavi/planner/planning_map.hpp"

#include <cmath>
#include <deque>
#include <stdexcept>

#include "mavi/planner/distance_transform.hpp"

namespace mavi::planner {
namespace {

// sqrt(x² + y²): std::hypot's care against overflow is not needed for metres on a map, and it
// is several times slower in glibc; these are the hot paths.
double norm(double x, double y) { return std::sqrt(x * x + y * y); }

}  // namespace

PlanningMap::PlanningMap(const mapping::OccupancyGrid& grid, const PlanningMapParams& params)
    : params_(params),
      width_(grid.width),
      height_(grid.height),
      resolution_(grid.resolution),
      origin_x_(grid.origin_x),
      origin_y_(grid.origin_y),
      origin_yaw_(grid.origin_yaw) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.data.size() != std::size_t(grid.width) * std::size_t(grid.height))
    throw std::invalid_argument("PlanningMap: the grid's data is not width × height");
  if (!std::isfinite(grid.resolution) || grid.resolution <= 0)
    throw std::invalid_argument("PlanningMap: the resolution must be finite and > 0");
  if (!std::isfinite(grid.origin_x) || !std::isfinite(grid.origin_y) ||
      !std::isfinite(grid.origin_yaw))
    throw std::invalid_argument("PlanningMap: the origin must be finite");
  const Footprint& fp = params.footprint;
  if (!(fp.length_m > 0) || !(fp.width_m > 0) || !(fp.margin_m >= 0) ||
      !std::isfinite(fp.length_m) || !std::isfinite(fp.width_m) || !std::isfinite(fp.margin_m))
    throw std::invalid_argument(
        "PlanningMap: the footprint needs finite sides > 0 and a margin >= 0");
  if (!(params.preferred_gap_m > 0) || !std::isfinite(params.preferred_gap_m))
    throw std::invalid_argument("PlanningMap: preferred_gap_m must be finite and > 0");

  rho_ = resolution_ / std::sqrt(2.0);
  r_in_ = fp.inscribed_radius();
  r_circ_ = fp.circumscribed_radius();
  margin_ = fp.margin_m;

  const int pw = width_ + 2, ph = height_ + 2;
  obstacle_.assign(std::size_t(pw) * ph, 1);  // the ring stays an obstacle
  unknown_.assign(std::size_t(pw) * ph, 1);
  for (int iy = 0; iy < height_; ++iy)
    for (int ix = 0; ix < width_; ++ix) {
      const int v = grid.at(ix, iy);
      const bool unknown = v < 0;
      const std::size_t i = padded_index(ix, iy);
      unknown_[i] = unknown;
      obstacle_[i] = v >= params.occupied_threshold || (unknown && params.unknown_is_obstacle);
    }
  distance_ = euclidean_distance_transform(obstacle_, pw, ph);
  for (float& d : distance_) d *= float(resolution_);
  label_components();
}

Pose2D PlanningMap::to_grid(const Pose2D& p) const {
  const double c = std::cos(origin_yaw_), s = std::sin(origin_yaw_);
  const double dx = p.x - origin_x_, dy = p.y - origin_y_;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(p.yaw - origin_yaw_)};
}

Pose2D PlanningMap::to_map(const Pose2D& p) const {
  const double c = std::cos(origin_yaw_), s = std::sin(origin_yaw_);
  return {origin_x_ + c * p.x - s * p.y, origin_y_ + s * p.x + c * p.y,
          wrap_angle(p.yaw + origin_yaw_)};
}

bool PlanningMap::contains(double x, double y) const {
  return x >= 0 && y >= 0 && x < size_x() && y < size_y();  // false for NaN too
}

bool PlanningMap::obstacle(int ix, int iy) const {
  if (ix < -1 || iy < -1 || ix > width_ || iy > height_) return true;
  return obstacle_[padded_index(ix, iy)];
}

bool PlanningMap::unknown(int ix, int iy) const {
  if (ix < -1 || iy < -1 || ix > width_ || iy > height_) return true;
  return unknown_[padded_index(ix, iy)];
}

double PlanningMap::center_distance(int ix, int iy) const {
  if (ix < -1 || iy < -1 || ix > width_ || iy > height_) return 0;
  return distance_[padded_index(ix, iy)];
}

bool PlanningMap::possibly_free(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return false;
  return component_[padded_index(ix, iy)] >= 0;
}

bool PlanningMap::valid(double x, double y, double yaw) const {
  if (!contains(x, y) || !std::isfinite(yaw)) return false;
  const int ix = std::min(int(x / resolution_), width_ - 1);
  const int iy = std::min(int(y / resolution_), height_ - 1);
  const double e = distance_[padded_index(ix, iy)];
  const double delta = norm(x - (ix + 0.5) * resolution_, y - (iy + 0.5) * resolution_);
  if (e - delta - rho_ >= r_circ_ + margin_) return true;
  if (e + delta - rho_ < r_in_ + margin_) return false;
  return exact_footprint_free(x, y, yaw);
}

double PlanningMap::free_radius(double x, double y) const {
  if (!contains(x, y)) return -1;
  const int ix = std::min(int(x / resolution_), width_ - 1);
  const int iy = std::min(int(y / resolution_), height_ - 1);
  const double delta = norm(x - (ix + 0.5) * resolution_, y - (iy + 0.5) * resolution_);
  return distance_[padded_index(ix, iy)] - delta - rho_ - (r_circ_ + margin_);
}

// Every obstacle centre q that could come within m + ρ of the rectangle, i.e. |q − p| < r_c + m
// + ρ, seen in the footprint's frame: the rectangle's distance to q is the box distance.
bool PlanningMap::exact_footprint_free(double x, double y, double yaw) const {
  const double reach = r_circ_ + margin_ + rho_;
  const double clear = margin_ + rho_;
  const double half_l = 0.5 * params_.footprint.length_m, half_w = 0.5 * params_.footprint.width_m;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const int k = int(std::ceil(reach / resolution_)) + 1;
  const int cx = int(x / resolution_), cy = int(y / resolution_);
  for (int iy = cy - k; iy <= cy + k; ++iy) {
    const double qy = (iy + 0.5) * resolution_ - y;
    if (std::abs(qy) >= reach) continue;
    for (int ix = cx - k; ix <= cx + k; ++ix) {
      if (!obstacle(ix, iy)) continue;
      const double qx = (ix + 0.5) * resolution_ - x;
      if (qx * qx + qy * qy >= reach * reach) continue;
      const double u = std::max(std::abs(c * qx + s * qy) - half_l, 0.0);
      const double v = std::max(std::abs(-s * qx + c * qy) - half_w, 0.0);
      if (u * u + v * v < clear * clear) return false;
    }
  }
  return true;
}

double PlanningMap::clearance(double x, double y) const {
  // Bilinear between the centres around (x, y); the ring's centres lie beyond the edges, so
  // every point of the grid has its four neighbours in the padded arrays.
  const double u = std::clamp(x / resolution_ - 0.5, -1.0, double(width_));
  const double v = std::clamp(y / resolution_ - 0.5, -1.0, double(height_));
  const int i0 = std::min(int(std::floor(u)), width_ - 1),
            j0 = std::min(int(std::floor(v)), height_ - 1);
  const double a = u - i0, b = v - j0;
  const double d00 = distance_[padded_index(i0, j0)], d10 = distance_[padded_index(i0 + 1, j0)];
  const double d01 = distance_[padded_index(i0, j0 + 1)],
               d11 = distance_[padded_index(i0 + 1, j0 + 1)];
  const double e = (1 - b) * ((1 - a) * d00 + a * d10) + b * ((1 - a) * d01 + a * d11);
  return std::max(e - rho_, 0.0);
}

namespace {

// max(0, (g − gap)/g)², capped at 1.
double cost_of_gap(double gap, double g) {
  if (gap >= g) return 0;
  const double t = std::min((g - gap) / g, 1.0);
  return t * t;
}

}  // namespace

double PlanningMap::cost(double x, double y) const {
  if (!contains(x, y)) return 1;
  const int ix = std::min(int(x / resolution_), width_ - 1),
            iy = std::min(int(y / resolution_), height_ - 1);
  return cost_of_gap(distance_[padded_index(ix, iy)] - rho_ - r_in_, params_.preferred_gap_m);
}

double PlanningMap::cost_integral(double x0, double y0, double x1, double y1) const {
  const double length = norm(x1 - x0, y1 - y0);
  if (length <= 0) return 0;
  const double piece = 2 * resolution_;
  const double ux = (x1 - x0) / length, uy = (y1 - y0) / length;
  const double g = params_.preferred_gap_m;
  double sum = 0;
  for (double s = 0; s < length;) {
    const double ds = std::min(piece, length - s);
    const double mx = x0 + ux * (s + ds / 2), my = y0 + uy * (s + ds / 2);
    if (!contains(mx, my)) {
      sum += ds;
      s += ds;
      continue;
    }
    const int ix = std::min(int(mx / resolution_), width_ - 1),
              iy = std::min(int(my / resolution_), height_ - 1);
    const double gap = distance_[padded_index(ix, iy)] - rho_ - r_in_;
    const double free = gap - g - 2 * rho_;  // no cost within this of the midpoint
    if (free > 0) {
      s += std::max(ds, ds / 2 + free);
      continue;
    }
    sum += cost_of_gap(gap, g) * ds;
    s += ds;
  }
  return sum;
}

bool PlanningMap::may_connect(double x1, double y1, double x2, double y2) const {
  if (!contains(x1, y1) || !contains(x2, y2)) return false;
  const auto label = [&](double x, double y) {
    return component_[padded_index(std::min(int(x / resolution_), width_ - 1),
                                   std::min(int(y / resolution_), height_ - 1))];
  };
  const std::int32_t a = label(x1, y1);
  return a >= 0 && a == label(x2, y2);
}

void PlanningMap::label_components() {
  const int pw = width_ + 2, ph = height_ + 2;
  const float need = float(r_in_ + margin_);
  component_.assign(std::size_t(pw) * ph, -1);
  std::vector<std::uint8_t> seen(component_.size(), 0);
  std::deque<std::size_t> open;
  std::int32_t next = 0;
  for (std::size_t start = 0; start < component_.size(); ++start) {
    if (seen[start] || distance_[start] < need) continue;
    seen[start] = 1;
    open.push_back(start);
    while (!open.empty()) {
      const std::size_t i = open.front();
      open.pop_front();
      component_[i] = next;
      const int ix = int(i % pw), iy = int(i / pw);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = ix + dx, ny = iy + dy;
          if (nx < 0 || ny < 0 || nx >= pw || ny >= ph) continue;
          const std::size_t j = std::size_t(ny) * pw + nx;
          if (!seen[j] && distance_[j] >= need) {
            seen[j] = 1;
            open.push_back(j);
          }
        }
    }
    ++next;
  }
}

}  // namespace mavi::planner
