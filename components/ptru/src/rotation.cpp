#include "mavi/ptru/rotation.hpp"

#include <cmath>

namespace mavi::ptru {

Eigen::Quaterniond canonical(const Eigen::Quaterniond& q) {
  const double s = (q.w() < 0 ? -1.0 : 1.0) / q.norm();
  return Eigen::Quaterniond(q.coeffs() * s);
}

Vec3 rotate(const Eigen::Quaterniond& q, const Vec3& v) {
  const Eigen::Vector3d r = q * Eigen::Vector3d(v[0], v[1], v[2]);
  return {r.x(), r.y(), r.z()};
}

Eigen::Quaterniond exp_map(const Vec3& r) {
  const double angle = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (angle < 1e-12) return canonical({1, r[0] / 2, r[1] / 2, r[2] / 2});
  const double s = std::sin(angle / 2) / angle;
  return {std::cos(angle / 2), r[0] * s, r[1] * s, r[2] * s};
}

Vec3 log_map(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = canonical(q_in);
  const double v = q.vec().norm();
  if (v < 1e-12) return {2 * q.x(), 2 * q.y(), 2 * q.z()};
  const double angle = 2 * std::atan2(v, q.w());
  return {q.x() / v * angle, q.y() / v * angle, q.z() / v * angle};
}

double view_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Vec3 u = rotate(a, {1, 0, 0}), v = rotate(b, {1, 0, 0});
  const double c = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const Vec3 x{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return std::atan2(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), c);
}

Eigen::Quaterniond about_z(double a) { return {std::cos(a / 2), 0, 0, std::sin(a / 2)}; }
Eigen::Quaterniond about_y(double a) { return {std::cos(a / 2), 0, std::sin(a / 2), 0}; }
Eigen::Quaterniond about_x(double a) { return {std::cos(a / 2), std::sin(a / 2), 0, 0}; }

}  // namespace mavi::ptru
