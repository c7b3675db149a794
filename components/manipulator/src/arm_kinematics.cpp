#include "mavi/manipulator/arm_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace mavi::manipulator {
namespace {

constexpr double kSingularRadius = 1e-6;  // m: the wrist this close to the first axis

bool finite(const ArmPose& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.pitch) &&
         std::isfinite(p.yaw) && std::isfinite(p.roll);
}

const char* const kJointNames[6] = {"lift",      "shoulder",    "elbow",
                                    "wrist_yaw", "wrist_pitch", "wrist_roll"};

}  // namespace

const char* to_string(IkError e) {
  switch (e) {
    case IkError::kNotFinite:
      return "not finite";
    case IkError::kOutOfReach:
      return "out of reach";
    case IkError::kSingular:
      return "singular (wrist over the shoulder axis)";
    case IkError::kJointLimit:
      return "beyond a joint limit";
  }
  return "?";
}

double wrap_angle(double a) {
  if (a > M_PI || a <= -M_PI) {  // the common case (already wrapped) costs two comparisons
    a = std::remainder(a, 2 * M_PI);
    if (a <= -M_PI) a += 2 * M_PI;
  }
  return a;
}

ArmPose forward_kinematics(const ArmGeometry& g, const JointVector& q) {
  const double L = g.l4 + g.l5;
  const double a1 = q[1], a2 = q[1] + q[2], phi = q[1] + q[2] + q[3];
  const double reach = g.l3 + L * std::cos(q[4]);
  return {g.l1 * std::cos(a1) + g.l2 * std::cos(a2) + reach * std::cos(phi),
          g.l1 * std::sin(a1) + g.l2 * std::sin(a2) + reach * std::sin(phi),
          g.l0 + q[0] + L * std::sin(q[4]),
          q[4],
          wrap_angle(phi),
          q[5]};
}

namespace {

// What both elbow branches share: the lift, the wrist, the wrist joint's position and the two
// angles of the triangle, or the reason there is no solution.
struct Triangle {
  std::optional<IkError> error;
  std::string detail;
  double d0 = 0, pitch = 0, roll = 0, yaw = 0, alpha = 0, beta = 0, elbow = 0;
};

Triangle triangle(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p, bool explain) {
  Triangle t;
  if (!finite(p)) {
    t.error = IkError::kNotFinite;
    t.detail = "the target has NaN or Inf";
    return t;
  }
  const double L = g.l4 + g.l5;
  t.pitch = p.pitch, t.roll = p.roll, t.yaw = p.yaw;
  const double sp = std::sin(p.pitch), cp = std::cos(p.pitch), sy = std::sin(p.yaw),
               cy = std::cos(p.yaw);
  t.d0 = p.z - g.l0 - L * sp;
  const double reach = g.l3 + L * cp;
  const double wx = p.x - reach * cy, wy = p.y - reach * sy;
  const double rho2 = wx * wx + wy * wy, rho = std::sqrt(rho2);
  if (rho < kSingularRadius) {
    t.error = IkError::kSingular;
    t.detail = "the wrist is on the shoulder's axis";
    return t;
  }
  if (rho > g.l1 + g.l2 || rho < std::fabs(g.l1 - g.l2)) {
    t.error = IkError::kOutOfReach;
    if (explain) {
      t.detail =
          "the wrist is " + std::to_string(rho) + " m from the shoulder axis, the arm reaches [" +
          std::to_string(std::fabs(g.l1 - g.l2)) + ", " + std::to_string(g.l1 + g.l2) + "] m";
    }
    return t;
  }
  if (t.d0 < limits.lower[0] || t.d0 > limits.upper[0]) {
    t.error = IkError::kOutOfReach;
    if (explain) {
      t.detail = "the lift would be at " + std::to_string(t.d0) + " m, it travels [" +
                 std::to_string(limits.lower[0]) + ", " + std::to_string(limits.upper[0]) + "] m";
    }
    return t;
  }
  t.elbow =
      std::acos(std::clamp((rho2 - g.l1 * g.l1 - g.l2 * g.l2) / (2 * g.l1 * g.l2), -1.0, 1.0));
  t.beta = std::acos(std::clamp((rho2 + g.l1 * g.l1 - g.l2 * g.l2) / (2 * g.l1 * rho), -1.0, 1.0));
  t.alpha = std::atan2(wy, wx);
  return t;
}

IkResult branch_of(const Triangle& t, const JointLimits& limits, Branch branch, bool explain) {
  IkResult r;
  if (t.error) {
    r.error = *t.error;
    r.detail = t.detail;
    return r;
  }
  const bool positive = branch == Branch::kElbowPositive;
  JointVector q{t.d0,
                wrap_angle(positive ? t.alpha - t.beta : t.alpha + t.beta),
                positive ? t.elbow : -t.elbow,
                0,
                t.pitch,
                t.roll};
  q[3] = wrap_angle(t.yaw - q[1] - q[2]);
  for (int j = 1; j < 6; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (q[k] < limits.lower[k] || q[k] > limits.upper[k]) {
      r.error = IkError::kJointLimit;
      if (explain) {
        r.detail = std::string(kJointNames[j]) + " at " + std::to_string(q[k]) + " rad, beyond [" +
                   std::to_string(limits.lower[k]) + ", " + std::to_string(limits.upper[k]) + "]";
      }
      return r;
    }
  }
  r.joints = q;
  return r;
}

IkResult solve(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p, Branch branch,
               bool explain) {
  return branch_of(triangle(g, limits, p, explain), limits, branch, explain);
}

}  // namespace

IkResult inverse_kinematics(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p,
                            Branch branch) {
  return solve(g, limits, p, branch, true);
}

IkResult inverse_kinematics(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p,
                            const JointVector& current) {
  const Triangle t = triangle(g, limits, p, false);
  IkResult a = branch_of(t, limits, Branch::kElbowPositive, false);
  IkResult b = branch_of(t, limits, Branch::kElbowNegative, false);
  if (!a.ok() && !b.ok()) return solve(g, limits, p, Branch::kElbowPositive, true);
  if (!a.ok()) return b;
  if (!b.ok()) return a;
  auto distance = [&](const JointVector& q) {
    double d = 0;
    for (int j = 0; j < 6; ++j) {
      const double e =
          j == 0
              ? q[0] - current[0]
              : wrap_angle(q[static_cast<std::size_t>(j)] - current[static_cast<std::size_t>(j)]);
      d += e * e;
    }
    return d;
  };
  return distance(*a.joints) <= distance(*b.joints) ? a : b;
}

bool reachable(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p) {
  return solve(g, limits, p, Branch::kElbowPositive, false).ok() ||
         solve(g, limits, p, Branch::kElbowNegative, false).ok();
}

ArmPose nearest_reachable(const ArmGeometry& g, const JointLimits& limits, const ArmPose& p) {
  if (!finite(p)) return p;
  ArmPose out = p;
  const double L = g.l4 + g.l5;
  const double reach = g.l3 + L * std::cos(p.pitch);
  const double cx = reach * std::cos(p.yaw), cy = reach * std::sin(p.yaw);
  double wx = p.x - cx, wy = p.y - cy;
  const double rho = std::hypot(wx, wy);
  // Just inside the ring, so that the result solves (and stays off the singular centre).
  const double inner = std::max(std::fabs(g.l1 - g.l2), 0.0) + 1e-6, outer = g.l1 + g.l2 - 1e-6;
  const double clamped = std::clamp(rho, std::max(inner, 1e-3), outer);
  if (rho > 1e-12) {
    wx *= clamped / rho;
    wy *= clamped / rho;
  } else {
    wx = clamped;
  }
  out.x = wx + cx;
  out.y = wy + cy;
  const double d0 =
      std::clamp(p.z - g.l0 - L * std::sin(p.pitch), limits.lower[0], limits.upper[0]);
  out.z = g.l0 + d0 + L * std::sin(p.pitch);
  return out;
}

Jacobian geometric_jacobian(const ArmGeometry& g, const JointVector& q) {
  const ArmPose tool = forward_kinematics(g, q);
  const double a1 = q[1], a2 = q[1] + q[2], phi = q[1] + q[2] + q[3];
  // Points on the vertical axes of θ1, θ2, θ3 (their z does not matter for a vertical axis).
  const double p1[2] = {0, 0};
  const double p2[2] = {g.l1 * std::cos(a1), g.l1 * std::sin(a1)};
  const double p3[2] = {p2[0] + g.l2 * std::cos(a2), p2[1] + g.l2 * std::sin(a2)};
  const double p4[3] = {p3[0] + g.l3 * std::cos(phi), p3[1] + g.l3 * std::sin(phi), g.l0 + q[0]};
  Jacobian J{};
  J[2][0] = 1;  // the lift: straight up
  const double* axes[3] = {p1, p2, p3};
  for (int j = 0; j < 3; ++j) {  // z × (p − p_j) = (−(y − p_y), x − p_x, 0), ω = z
    J[0][static_cast<std::size_t>(j + 1)] = -(tool.y - axes[j][1]);
    J[1][static_cast<std::size_t>(j + 1)] = tool.x - axes[j][0];
    J[5][static_cast<std::size_t>(j + 1)] = 1;
  }
  // Pitch: axis a = (sin φ, −cos φ, 0) through p4 (a × heading = +z: positive pitch lifts).
  const double a[3] = {std::sin(phi), -std::cos(phi), 0};
  const double r[3] = {tool.x - p4[0], tool.y - p4[1], tool.z - p4[2]};
  J[0][4] = a[1] * r[2] - a[2] * r[1];
  J[1][4] = a[2] * r[0] - a[0] * r[2];
  J[2][4] = a[0] * r[1] - a[1] * r[0];
  J[3][4] = a[0];
  J[4][4] = a[1];
  // Roll: about the last link, through the tool point: it turns the tool, it does not move it.
  J[3][5] = std::cos(q[4]) * std::cos(phi);
  J[4][5] = std::cos(q[4]) * std::sin(phi);
  J[5][5] = std::sin(q[4]);
  return J;
}

}  // namespace mavi::manipulator
