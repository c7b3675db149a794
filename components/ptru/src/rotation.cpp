#include "mavi/ptru/rotation.hpp"

#include <algorithm>

namespace mavi::ptru {

Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }

double norm(const Quat& q) { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }

Quat normalized(const Quat& q) {
  const double n = norm(q);
  const double s = (q.w < 0 ? -1.0 : 1.0) / n;
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}

bool finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

Vec3 rotate(const Quat& q, const Vec3& v) {
  const Quat p = q * Quat{0, v[0], v[1], v[2]} * conjugate(q);
  return {p.x, p.y, p.z};
}

Quat exp_map(const Vec3& r) {
  const double angle = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (angle < 1e-12) return normalized({1, r[0] / 2, r[1] / 2, r[2] / 2});
  const double s = std::sin(angle / 2) / angle;
  return {std::cos(angle / 2), r[0] * s, r[1] * s, r[2] * s};
}

Vec3 log_map(const Quat& q_in) {
  const Quat q = normalized(q_in);
  const double v = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  if (v < 1e-12) return {2 * q.x, 2 * q.y, 2 * q.z};
  const double angle = 2 * std::atan2(v, q.w);
  return {q.x / v * angle, q.y / v * angle, q.z / v * angle};
}

double angle_between(const Quat& a, const Quat& b) {
  const Quat d = normalized(conjugate(a) * b);
  return 2 * std::atan2(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z), d.w);
}

double view_angle(const Quat& a, const Quat& b) {
  const Vec3 u = rotate(a, {1, 0, 0}), v = rotate(b, {1, 0, 0});
  const double c = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const Vec3 x{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return std::atan2(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), c);
}

Quat slerp(const Quat& a, const Quat& b_in, double s) {
  Quat b = b_in;
  if (a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z < 0) b = {-b.w, -b.x, -b.y, -b.z};
  const Vec3 r = log_map(conjugate(a) * b);
  return normalized(a * exp_map({r[0] * s, r[1] * s, r[2] * s}));
}

Quat about_z(double a) { return {std::cos(a / 2), 0, 0, std::sin(a / 2)}; }
Quat about_y(double a) { return {std::cos(a / 2), 0, std::sin(a / 2), 0}; }
Quat about_x(double a) { return {std::cos(a / 2), std::sin(a / 2), 0, 0}; }

}  // namespace mavi::ptru
