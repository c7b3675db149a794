#include "mavi/collision_monitor/collision_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace mavi::collision_monitor {

void CollisionMonitorParams::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("collision monitor: ") + what);
  };
  require(
      std::isfinite(half_length) && half_length > 0 && std::isfinite(half_width) && half_width > 0,
      "footprint must be positive");
  require(std::isfinite(stop_margin) && stop_margin >= 0, "stop_margin must be >= 0");
  require(std::isfinite(slow_margin) && slow_margin >= stop_margin,
          "slow_margin must be >= stop_margin");
  require(std::isfinite(slow_factor) && slow_factor > 0 && slow_factor <= 1,
          "slow_factor must be in (0, 1]");
  require(std::isfinite(horizon_s) && horizon_s > 0 && horizon_s <= 10,
          "horizon_s must be in (0, 10]");
  require(std::isfinite(min_scale) && min_scale >= 0 && min_scale < 1,
          "min_scale must be in [0, 1)");
}

double footprint_distance(const CollisionMonitorParams& p, double margin, double x, double y) {
  // Distance to a box of half sizes (a, b): outside, the length of the excess; inside, minus the
  // distance to the nearest side.
  const double dx = std::abs(x) - (p.half_length + margin),
               dy = std::abs(y) - (p.half_width + margin);
  const double outside = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  return outside > 0 ? outside : std::max(dx, dy);
}

namespace {

// The base after moving for t at the twist: its pose is (R(wz·t), p(t)) with
// p(t) = ∫ R(wz·s)·v ds, and a point q given in base_link now is seen from there at
// R(−wz·t)·(q − p(t)). Built once per instant and applied to every point: the sines and cosines
// belong to the step, not to each of the scan's points.
class BaseMotion {
 public:
  BaseMotion(const Twist2D& c, double t) {
    const double th = c.wz * t;
    if (std::abs(c.wz) < 1e-9) {
      px_ = c.vx * t, py_ = c.vy * t;
    } else {
      // ∫₀ᵗ R(w s) v ds = (1/w)·[sin θ, cos θ − 1; 1 − cos θ, sin θ]·v
      const double s = std::sin(th), k = 1 - std::cos(th);
      px_ = (s * c.vx - k * c.vy) / c.wz;
      py_ = (k * c.vx + s * c.vy) / c.wz;
    }
    cs_ = std::cos(th), sn_ = std::sin(th);
  }
  void point(double qx, double qy, double& x, double& y) const {
    const double dx = qx - px_, dy = qy - py_;
    x = cs_ * dx + sn_ * dy;
    y = -sn_ * dx + cs_ * dy;
  }

 private:
  double cs_, sn_, px_, py_;
};

std::string describe(const char* what, const ObstaclePoint& p, double distance) {
  char text[160];
  std::snprintf(text, sizeof text,
                "%s: obstacle at (%.2f, %.2f) m from %s, %.2f m from the footprint", what, p.x, p.y,
                p.source, std::max(distance, 0.0));
  return text;
}

}  // namespace

MonitorResult monitor_command(const CollisionMonitorParams& params,
                              const std::vector<ObstaclePoint>& points, const Twist2D& command) {
  MonitorResult result;
  result.command = command;
  if (!std::isfinite(command.vx) || !std::isfinite(command.vy) || !std::isfinite(command.wz)) {
    result.command = {};
    result.action = MonitorResult::Action::kStop;
    result.scale = 0;
    result.reason = "stop: the command is not finite";
    return result;
  }
  const bool moving = command.vx != 0 || command.vy != 0 || command.wz != 0;
  if (!moving || points.empty()) return result;

  // Now: the nearest point, and whether the base is already inside the stop zone.
  double nearest = std::numeric_limits<double>::infinity();
  const ObstaclePoint* nearest_point = nullptr;
  for (const ObstaclePoint& p : points) {
    const double d = footprint_distance(params, 0, p.x, p.y);
    if (d < nearest) nearest = d, nearest_point = &p;
  }
  double scale = 1;
  if (nearest < params.slow_margin) {
    scale = params.slow_factor;
    result.action = MonitorResult::Action::kSlow;
    result.reason = describe("slow", *nearest_point, nearest);
  }

  // The step: the footprint's corners move at most 1 cm per step.
  const double corner =
      std::hypot(params.half_length + params.slow_margin, params.half_width + params.slow_margin);
  const double speed = std::hypot(command.vx, command.vy) + std::abs(command.wz) * corner;
  const double dt = std::min(0.05, 0.01 / speed);
  const int steps = static_cast<int>(std::ceil(params.horizon_s / dt));

  if (nearest < params.stop_margin) {
    // Inside the stop zone: only a move that opens the clearance of the closest points is let
    // through, slowly.
    double before = std::numeric_limits<double>::infinity(), after = before;
    const BaseMotion motion(command, dt);
    for (const ObstaclePoint& p : points) {
      double x, y;
      motion.point(p.x, p.y, x, y);
      before = std::min(before, footprint_distance(params, 0, p.x, p.y));
      after = std::min(after, footprint_distance(params, 0, x, y));
    }
    if (after > before) {
      result.scale = std::min(scale, params.slow_factor);
      result.command = {command.vx * result.scale, command.vy * result.scale,
                        command.wz * result.scale};
      result.action = MonitorResult::Action::kSlow;
      result.reason = describe("slow, moving away", *nearest_point, nearest);
      return result;
    }
    result.command = {};
    result.scale = 0;
    result.action = MonitorResult::Action::kStop;
    result.reason = describe("stop", *nearest_point, nearest);
    return result;
  }

  // Time to contact along the command.
  for (int k = 1; k <= steps; ++k) {
    const double t = std::min(k * dt, params.horizon_s);
    const BaseMotion motion(command, t);
    for (const ObstaclePoint& p : points) {
      double x, y;
      motion.point(p.x, p.y, x, y);
      // Farther than the margin along one axis is clear (footprint_distance() is at least
      // |x| − half_length and |y| − half_width there, exactly, hypot never being below its larger
      // argument): most points are, and skip the hypot.
      if (std::abs(x) - params.half_length >= params.stop_margin ||
          std::abs(y) - params.half_width >= params.stop_margin)
        continue;
      // Within the stop margin of the footprint, measured as a distance: the margin's zone has
      // round corners (the footprint grown as a rectangle would stop a base whose corner moves
      // away from a door frame, the frame diagonal to it and 0.07 m off).
      const double d = footprint_distance(params, 0, x, y) - params.stop_margin;
      if (d >= 0) continue;
      const double s = t / params.horizon_s;
      if (s < params.min_scale) {
        result.command = {};
        result.scale = 0;
        result.action = MonitorResult::Action::kStop;
        result.reason = describe("stop", p, footprint_distance(params, 0, p.x, p.y));
        return result;
      }
      if (s < scale) {
        scale = s;
        result.action = MonitorResult::Action::kSlow;
        result.reason = describe("slow, approaching", p, footprint_distance(params, 0, p.x, p.y));
      }
      k = steps + 1;  // the first contact decides
      break;
    }
  }
  result.scale = scale;
  result.command = {command.vx * scale, command.vy * scale, command.wz * scale};
  return result;
}

}  // namespace mavi::collision_monitor
