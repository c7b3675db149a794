#include "mavi/manipulator/tool_frame.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::manipulator {
namespace {

bool finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

Vec3 to_arm_frame(const ArmMount& m, const Vec3& v) {
  const double c = std::cos(m.yaw), s = std::sin(m.yaw);
  return {c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]};
}

Vec3 to_base_frame(const ArmMount& m, const Vec3& v) {
  const double c = std::cos(m.yaw), s = std::sin(m.yaw);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}

std::optional<ArmPose> arm_pose_from_base(const ArmMount& m, const Vec3& position,
                                          const Eigen::Quaterniond& q) {
  if (!finite(position) || !q.coeffs().allFinite()) return std::nullopt;
  const double n = q.norm();
  if (n < 0.9 || n > 1.1) return std::nullopt;
  const double w = q.w() / n, x = q.x() / n, y = q.y() / n, z = q.z() / n;
  // The rotation matrix's entries that the angles need.
  const double r00 = 1 - 2 * (y * y + z * z), r10 = 2 * (x * y + w * z);
  const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  const Vec3 p = to_arm_frame(m, {position[0] - m.x, position[1] - m.y, position[2] - m.z});
  ArmPose out;
  out.x = p[0];
  out.y = p[1];
  out.z = p[2];
  // R = Rz(φ) Ry(β) Rx(ψ) with β = −θ: R₂₀ = −sin β = sin θ.
  out.pitch = std::asin(std::clamp(r20, -1.0, 1.0));
  out.yaw = wrap_angle(std::atan2(r10, r00) - m.yaw);
  out.roll = std::atan2(r21, r22);
  return out;
}

void base_from_arm_pose(const ArmMount& m, const ArmPose& p, Vec3& position,
                        Eigen::Quaterniond& orientation) {
  const Vec3 v = to_base_frame(m, {p.x, p.y, p.z});
  position = {v[0] + m.x, v[1] + m.y, v[2] + m.z};
  const double yaw = p.yaw + m.yaw;
  const Eigen::Quaterniond qz{std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
  const Eigen::Quaterniond qy{std::cos(-p.pitch / 2), 0, std::sin(-p.pitch / 2), 0};
  const Eigen::Quaterniond qx{std::cos(p.roll / 2), std::sin(p.roll / 2), 0, 0};
  orientation = qz * qy * qx;
}

std::optional<AngleRates> angle_rates(const ArmPose& p, const Vec3& w) {
  const double c = std::cos(p.pitch);
  if (std::fabs(c) < 1e-6 || !finite(w)) return std::nullopt;
  AngleRates r;
  r.pitch = w[0] * std::sin(p.yaw) - w[1] * std::cos(p.yaw);
  r.roll = (w[0] * std::cos(p.yaw) + w[1] * std::sin(p.yaw)) / c;
  r.yaw = w[2] - r.roll * std::sin(p.pitch);
  return r;
}

}  // namespace mavi::manipulator
