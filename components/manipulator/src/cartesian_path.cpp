#include "mavi/manipulator/cartesian_path.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::manipulator {

double CartesianPlan::s_at(double t) const {
  // Trapezoid: accelerate to s_velocity, cruise, decelerate; or a triangle if the path is short.
  t = std::clamp(t, 0.0, duration);
  const double a = s_acceleration, v = s_velocity;
  const double ramp = v / a, ramp_s = 0.5 * a * ramp * ramp;
  if (2 * ramp_s >= 1.0) {  // a triangle: the top speed is never reached
    const double half = duration / 2;
    return t <= half ? 0.5 * a * t * t : 1.0 - 0.5 * a * (duration - t) * (duration - t);
  }
  if (t <= ramp) return 0.5 * a * t * t;
  if (t >= duration - ramp) return 1.0 - 0.5 * a * (duration - t) * (duration - t);
  return ramp_s + v * (t - ramp);
}

JointVector CartesianPlan::at(double t) const {
  if (samples.size() == 1) return samples.front();
  const double x = s_at(t) * static_cast<double>(samples.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), samples.size() - 2);
  const double f = x - static_cast<double>(i);
  JointVector q;
  for (int j = 0; j < 6; ++j) {
    const auto k = static_cast<std::size_t>(j);
    q[k] = samples[i][k] + f * (samples[i + 1][k] - samples[i][k]);
  }
  return q;
}

PlanResult plan_straight_line(const ArmGeometry& g, const JointLimits& limits, const JointMotionLimits& motion,
                              const JointVector& start, const ArmPose& goal) {
  PlanResult r;
  const ArmPose from = forward_kinematics(g, start);
  const double dx = goal.x - from.x, dy = goal.y - from.y, dz = goal.z - from.z;
  const double dpitch = wrap_angle(goal.pitch - from.pitch), dyaw = wrap_angle(goal.yaw - from.yaw), droll = wrap_angle(goal.roll - from.roll);
  if (!std::isfinite(dx + dy + dz + dpitch + dyaw + droll)) {
    r.error = IkError::kNotFinite;
    r.detail = "the goal has NaN or Inf";
    return r;
  }
  const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double turn = std::max({std::fabs(dpitch), std::fabs(dyaw), std::fabs(droll)});
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(length / 0.005, turn / 0.01))));
  CartesianPlan plan;
  plan.samples.push_back(start);
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const ArmPose p{from.x + s * dx, from.y + s * dy, from.z + s * dz, from.pitch + s * dpitch, wrap_angle(from.yaw + s * dyaw),
                    from.roll + s * droll};
    const IkResult ik = inverse_kinematics(g, limits, p, plan.samples.back());
    if (!ik.ok()) {
      r.error = ik.error;
      r.detail = "at " + std::to_string(static_cast<int>(std::lround(100 * s))) + " % of the line: " +
                 (ik.detail.empty() ? std::string(to_string(ik.error)) : ik.detail);
      return r;
    }
    plan.samples.push_back(*ik.joints);
  }
  // The slowest path speed and acceleration any joint allows, over the whole path.
  double v = 1e9, a = 1e9;
  for (std::size_t i = 0; i + 1 < plan.samples.size(); ++i) {
    for (int j = 0; j < 6; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double rate = std::fabs(plan.samples[i + 1][k] - plan.samples[i][k]) * n;  // dq/ds
      if (rate < 1e-12) continue;
      v = std::min(v, motion.max_velocity[k] / rate);
      a = std::min(a, motion.max_acceleration[k] / rate);
    }
  }
  if (v >= 1e9) {  // nothing moves
    plan.duration = 0;
    plan.s_velocity = plan.s_acceleration = 1;
    r.plan = plan;
    return r;
  }
  plan.s_velocity = v;
  plan.s_acceleration = a;
  // Trapezoid on s from 0 to 1: ramps of v/a each; a triangle when 1 < v²/a.
  plan.duration = v * v / a >= 1.0 ? 2 * std::sqrt(1.0 / a) : 1.0 / v + v / a;
  r.plan = plan;
  return r;
}

}  // namespace mavi::manipulator
