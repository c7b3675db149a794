#include "mavi/mapping/scan_matcher.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace mavi::mapping {
namespace {

// Occupancy at a world point on a level, bilinear between the centres of that level's cells,
// with its gradient in world coordinates.
double interpolate(const TiledMap& map, int level, double x, double y, double& gx, double& gy) {
  const double inv = 1.0 / (map.resolution() * (1 << level));
  const double u = x * inv - 0.5, v = y * inv - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const int i = static_cast<int>(fu), j = static_cast<int>(fv);
  const double a = u - fu, b = v - fv;
  const double m00 = map.value(level, i, j), m10 = map.value(level, i + 1, j);
  const double m01 = map.value(level, i, j + 1), m11 = map.value(level, i + 1, j + 1);
  gx = ((1 - b) * (m10 - m00) + b * (m11 - m01)) * inv;
  gy = ((1 - a) * (m01 - m00) + a * (m11 - m10)) * inv;
  return (1 - b) * ((1 - a) * m00 + a * m10) + b * ((1 - a) * m01 + a * m11);
}

double cost_at(const TiledMap& map, int level, const std::vector<ScanPoint>& points,
               const Pose2D& pose) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  double cost = 0, gx, gy;
  for (const ScanPoint& p : points) {
    const double r = 1.0 - interpolate(map, level, pose.x + c * p.x - s * p.y,
                                       pose.y + s * p.x + c * p.y, gx, gy);
    cost += r * r;
  }
  return cost;
}

// JᵀJ and Jᵀr at a pose.
double normal_equations(const TiledMap& map, int level, const std::vector<ScanPoint>& points,
                        const Pose2D& pose, Eigen::Matrix3d& jtj, Eigen::Vector3d& jtr) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  jtj.setZero();
  jtr.setZero();
  double cost = 0, gx, gy;
  for (const ScanPoint& p : points) {
    const double rx = c * p.x - s * p.y, ry = s * p.x + c * p.y;  // the point turned into the world
    const double r = 1.0 - interpolate(map, level, pose.x + rx, pose.y + ry, gx, gy);
    // J = −∇M · [1 0 −ry; 0 1 rx]
    const Eigen::Vector3d j(-gx, -gy, gx * ry - gy * rx);
    jtj.noalias() += j * j.transpose();
    jtr += j * r;
    cost += r * r;
  }
  return cost;
}

}  // namespace

double scan_cost(const TiledMap& map, const std::vector<ScanPoint>& points, const Pose2D& pose) {
  return cost_at(map, 0, points, pose);
}

MatchResult match_scan(const TiledMap& map, const std::vector<ScanPoint>& points,
                       const Pose2D& guess, const MatcherParams& params, const MatchPrior* prior) {
  auto prior_offset = [&](const Pose2D& x) {
    return Eigen::Vector3d(x.x - prior->mean.x, x.y - prior->mean.y,
                           wrap_angle(x.yaw - prior->mean.yaw));
  };
  auto prior_cost = [&](const Pose2D& x) {
    if (prior == nullptr) return 0.0;
    const Eigen::Vector3d e = prior_offset(x);
    return prior->weight * e.dot(prior->information * e);
  };
  // The prior's rows of the normal equations: J = 1, so JᵀJ += w·I and Jᵀr += w·I·e.
  auto add_prior = [&](const Pose2D& x, Eigen::Matrix3d& a, Eigen::Vector3d& b) {
    if (prior == nullptr) return;
    a += prior->weight * prior->information;
    b += prior->weight * prior->information * prior_offset(x);
  };
  MatchResult result;
  result.pose = guess;
  result.points = static_cast<int>(points.size());
  Eigen::Matrix3d jtj;
  Eigen::Vector3d jtr;
  for (int level = kLevels - 1; level >= 0; --level) {
    double lambda = 1e-3;
    double cost = normal_equations(map, level, points, result.pose, jtj, jtr);
    double total = cost + prior_cost(result.pose);
    for (int it = 0; it < params.iterations_per_level[level]; ++it) {
      Eigen::Matrix3d a = jtj;
      Eigen::Vector3d b = jtr;
      add_prior(result.pose, a, b);
      a.diagonal() += lambda * a.diagonal() + Eigen::Vector3d::Constant(1e-9);
      const Eigen::Vector3d step = a.ldlt().solve(-b);
      if (!step.allFinite()) break;
      const Pose2D trial{result.pose.x + step.x(), result.pose.y + step.y(),
                         wrap_angle(result.pose.yaw + step.z())};
      const double trial_total = cost_at(map, level, points, trial) + prior_cost(trial);
      if (trial_total < total) {
        result.pose = trial;
        cost = normal_equations(map, level, points, result.pose, jtj, jtr);
        total = cost + prior_cost(result.pose);
        lambda = std::max(lambda * 0.3, 1e-6);
        if (step.head<2>().norm() < params.min_step && std::abs(step.z()) < params.min_step) break;
      } else {
        lambda *= 10;
        if (lambda > 1e4) break;
      }
    }
    if (level == 0) {
      result.cost = cost;
      result.jtj = jtj;
    }
  }
  return result;
}

}  // namespace mavi::mapping
