#pragma once
// A world of wall segments for the SLAM tests: a loop corridor around a block, with pillars and
// alcoves so that no stretch of it is a featureless corridor, and a 360° laser ray-cast in it.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/rbpf_slam.hpp"

namespace mavi::mapping::testing {

struct Segment {
  double x0, y0, x1, y1;
};

inline void add_box(std::vector<Segment>& w, double x0, double y0, double x1, double y1) {
  w.push_back({x0, y0, x1, y0});
  w.push_back({x1, y0, x1, y1});
  w.push_back({x1, y1, x0, y1});
  w.push_back({x0, y1, x0, y0});
}

// Outer walls 20 m × 12 m, an inner block 14 m × 6 m: a corridor 3 m wide all round.
inline std::vector<Segment> loop_world() {
  std::vector<Segment> w;
  add_box(w, 0, 0, 20, 12);
  add_box(w, 3, 3, 17, 9);
  // Pillars along the corridor and alcoves in the block's walls.
  for (double x : {5.0, 9.5, 14.0})
    add_box(w, x, 0.6, x + 0.4, 1.0), add_box(w, x + 1, 11.0, x + 1.4, 11.4);
  for (double y : {4.5, 7.5})
    add_box(w, 0.6, y, 1.0, y + 0.4), add_box(w, 19.0, y - 1, 19.4, y - 0.6);
  add_box(w, 6, 3, 7, 3.5);
  add_box(w, 12, 8.5, 13.5, 9);
  add_box(w, 3, 5, 3.5, 6);
  add_box(w, 16.5, 6, 17, 7.2);
  return w;
}

inline double cast(const std::vector<Segment>& world, double ox, double oy, double angle,
                   double max_range) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = max_range;
  for (const Segment& s : world) {
    const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
    const double den = dx * ey - dy * ex;
    if (std::abs(den) < 1e-12) continue;
    const double t = ((s.x0 - ox) * ey - (s.y0 - oy) * ex) / den;  // along the ray
    const double u = ((s.x0 - ox) * dy - (s.y0 - oy) * dx) / den;  // along the segment
    if (t > 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  return best;
}

// The path: once round the corridor's centre line (1.5 m from the outer wall) and on past the
// start for a quarter, so that the loop must close; a pose every 0.1 m, turning 0.1 rad a step at
// the corners.
inline std::vector<Pose2D> loop_path() {
  std::vector<Pose2D> path;
  const double corners[][2] = {{1.5, 1.5},  {18.5, 1.5}, {18.5, 10.5},
                               {1.5, 10.5}, {1.5, 1.5},  {18.5, 1.5}};
  double heading = 0;
  for (int leg = 0; leg < 5; ++leg) {
    const double ax = corners[leg][0], ay = corners[leg][1], bx = corners[leg + 1][0],
                 by = corners[leg + 1][1];
    const double target = std::atan2(by - ay, bx - ax);
    while (std::abs(wrap_angle(target - heading)) > 1e-9) {
      const double turn = std::clamp(wrap_angle(target - heading), -0.1, 0.1);
      heading = wrap_angle(heading + turn);
      path.push_back({ax, ay, heading});
    }
    const double length = std::hypot(bx - ax, by - ay) * (leg == 4 ? 0.35 : 1.0);
    for (double s = 0.1; s <= length + 1e-9; s += 0.1)
      path.push_back({ax + s * std::cos(target), ay + s * std::sin(target), target});
  }
  return path;
}

// Scans along the path with 1 cm range noise, and odometry that drifts: 3 % of each step's
// length in scale and noise, and 0.3° of heading per metre, so that it is a metre off by the end.
struct SyntheticRun {
  std::vector<ScanInput> scans;
  std::vector<Pose2D> truth;
};

inline SyntheticRun simulate(const std::vector<Segment>& world, const std::vector<Pose2D>& path,
                             unsigned seed) {
  SyntheticRun run;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Pose2D odom = path.front();
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const Pose2D step = between(path[i - 1], path[i]);
      const double d = std::hypot(step.x, step.y);
      const Pose2D noisy{step.x * 1.03 + 0.01 * d * normal(rng), step.y + 0.01 * d * normal(rng),
                         step.yaw + d * 0.3 * M_PI / 180 + 0.003 * normal(rng)};
      odom = compose(odom, noisy);
    }
    ScanInput scan;
    scan.stamp = 0.1 * static_cast<double>(i);
    scan.odom = odom;
    scan.angle_min = -M_PI;
    scan.angle_increment = 2 * M_PI / 360;
    scan.max_range = 12;
    for (int b = 0; b < 360; ++b) {
      const double r = cast(world, path[i].x, path[i].y,
                            path[i].yaw + scan.angle_min + b * scan.angle_increment, 12);
      scan.ranges.push_back(static_cast<float>(r >= 12 ? 12 : r + 0.01 * normal(rng)));
    }
    run.scans.push_back(std::move(scan));
    run.truth.push_back(path[i]);
  }
  return run;
}

}  // namespace mavi::mapping::testing
