#include "mavi/manipulator/cartesian_path.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::manipulator {

namespace {

// The segment that time t falls in, and the path position s within the whole path [0, 1].
std::pair<std::size_t, double> locate(const CartesianPlan& p, double t) {
  const std::size_t n = p.samples.size() - 1;
  if (n == 0 || p.duration <= 0) return {0, t > 0 ? 1.0 : 0.0};
  t = std::clamp(t, 0.0, p.duration);
  const auto it = std::upper_bound(p.times.begin(), p.times.end(), t);
  const std::size_t i = std::min(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - p.times.begin() - 1, 0)), n - 1);
  const double ds = 1.0 / static_cast<double>(n);
  const double v0 = p.speeds[i], v1 = p.speeds[i + 1];
  const double a = (v1 * v1 - v0 * v0) / (2 * ds);  // constant within the segment
  const double tau = t - p.times[i];
  const double along = std::clamp(v0 * tau + 0.5 * a * tau * tau, 0.0, ds);
  return {i, (static_cast<double>(i) * ds + along)};
}

}  // namespace

double CartesianPlan::s_at(double t) const { return locate(*this, t).second; }

JointVector CartesianPlan::at(double t) const {
  if (samples.size() == 1) return samples.front();
  const auto [i, s] = locate(*this, t);
  const double n = static_cast<double>(samples.size() - 1);
  const double f = std::clamp(s * n - static_cast<double>(i), 0.0, 1.0);
  JointVector q;
  for (std::size_t k = 0; k < 6; ++k)
    q[k] = samples[i][k] + f * (samples[i + 1][k] - samples[i][k]);
  return q;
}

Branch branch_for(const ArmGeometry& g, const JointLimits& limits, const JointVector& start,
                  const ArmPose& goal) {
  if (start[2] > 1e-6) return Branch::kElbowPositive;
  if (start[2] < -1e-6) return Branch::kElbowNegative;
  const IkResult nearest = inverse_kinematics(g, limits, goal, start);
  return nearest.ok() && (*nearest.joints)[2] < 0 ? Branch::kElbowNegative : Branch::kElbowPositive;
}

PlanResult plan_straight_line(const ArmGeometry& g, const JointLimits& limits,
                              const JointMotionLimits& motion, const JointVector& start,
                              const ArmPose& goal) {
  PlanResult r;
  const ArmPose from = forward_kinematics(g, start);
  const double dx = goal.x - from.x, dy = goal.y - from.y, dz = goal.z - from.z;
  // Pitch and yaw the short way round. The roll is the wrist-roll joint itself (θ5 = ψ), limited to
  // less than a turn: it goes from the joint's angle to the goal's within (−π, π], the way the
  // joint can go, even where the short way would cross its stop at ±π.
  const double dpitch = wrap_angle(goal.pitch - from.pitch), dyaw = wrap_angle(goal.yaw - from.yaw);
  const double droll = wrap_angle(goal.roll) - from.roll;
  if (!std::isfinite(dx + dy + dz + dpitch + dyaw + droll)) {
    r.error = IkError::kNotFinite;
    r.detail = "the goal has NaN or Inf";
    return r;
  }
  const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double turn = std::max({std::fabs(dpitch), std::fabs(dyaw), std::fabs(droll)});
  // Where the joints turn fast for little tool motion (next to a stretched elbow) samples 5 mm
  // apart would let the joints' interpolation cut the line's corner: the sampling is refined
  // until no joint moves more than 0.01 rad between samples.
  int n = std::max(2, static_cast<int>(std::ceil(std::max(length / 0.005, turn / 0.01))));
  // The whole line on one elbow branch: the start's, or, from a stretched elbow (θ2 = 0, on both),
  // the branch the goal is nearest on. A line the branch cannot follow fails; the elbow never
  // flips.
  const Branch branch = branch_for(g, limits, start, goal);
  CartesianPlan plan;
  for (;;) {
    plan.samples.assign(1, start);
    double largest_step = 0;
    for (int i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / n;
      const ArmPose p{from.x + s * dx,
                      from.y + s * dy,
                      from.z + s * dz,
                      from.pitch + s * dpitch,
                      wrap_angle(from.yaw + s * dyaw),
                      from.roll + s * droll};
      const IkResult ik = inverse_kinematics(g, limits, p, branch);
      if (!ik.ok()) {
        r.error = ik.error;
        r.detail =
            "at " + std::to_string(static_cast<int>(std::lround(100 * s))) +
            " % of the line: " + (ik.detail.empty() ? std::string(to_string(ik.error)) : ik.detail);
        return r;
      }
      for (std::size_t j = 1; j < 6; ++j)
        largest_step = std::max(largest_step, std::fabs((*ik.joints)[j] - plan.samples.back()[j]));
      plan.samples.push_back(*ik.joints);
    }
    if (largest_step <= 0.01) break;
    if (n >= 20000) {
      // Only next to a singularity do the joints turn this fast for the tool's motion; a step of
      // more than 0.1 rad between samples 0.03 mm apart is a jump, not a motion.
      if (largest_step > 0.1) {
        r.error = IkError::kSingular;
        r.detail = "the line passes through a singular configuration (a joint would jump " +
                   std::to_string(largest_step) + " rad)";
        return r;
      }
      break;
    }
    n = std::min(20000, static_cast<int>(std::ceil(n * std::min(16.0, largest_step / 0.01 * 1.2))));
  }
  time_scale(plan, motion);
  r.plan = plan;
  return r;
}

void time_scale(CartesianPlan& plan, const JointMotionLimits& motion) {
  const std::size_t n = plan.samples.size() - 1;
  const double ds = 1.0 / static_cast<double>(n);
  const auto& q = plan.samples;
  // Caps on ṡ and s̈ at every sample, from q' and q'' (central differences; one-sided at the ends).
  std::vector<double> speed_cap(n + 1, 1e9), accel_cap(n + 1, 1e9);
  for (std::size_t i = 0; i <= n; ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = i == n ? n : i + 1;
    const std::size_t c = std::clamp<std::size_t>(i, 1, n - 1);  // centre of the second difference
    for (std::size_t j = 0; j < 6; ++j) {
      const double d1 = std::fabs(q[hi][j] - q[lo][j]) / (static_cast<double>(hi - lo) * ds);
      const double d2 = std::fabs(q[c + 1][j] - 2 * q[c][j] + q[c - 1][j]) / (ds * ds);
      if (d1 > 1e-12) {
        speed_cap[i] = std::min(speed_cap[i], motion.max_velocity[j] / d1);
        accel_cap[i] = std::min(accel_cap[i], 0.5 * motion.max_acceleration[j] / d1);
      }
      if (d2 > 1e-12)
        speed_cap[i] = std::min(speed_cap[i], std::sqrt(0.5 * motion.max_acceleration[j] / d2));
    }
  }
  if (speed_cap[0] >= 1e9 &&
      std::all_of(speed_cap.begin(), speed_cap.end(), [](double v) { return v >= 1e9; })) {
    plan.times.assign(n + 1, 0.0);  // nothing moves
    plan.speeds.assign(n + 1, 0.0);
    plan.duration = 0;
    return;
  }
  // Forward from rest, backward to rest.
  std::vector<double> v(n + 1);
  v[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v[i + 1] = std::min(speed_cap[i + 1],
                        std::sqrt(v[i] * v[i] + 2 * std::min(accel_cap[i], accel_cap[i + 1]) * ds));
  }
  v[n] = 0;
  for (std::size_t i = n; i-- > 0;)
    v[i] = std::min(
        v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * std::min(accel_cap[i], accel_cap[i + 1]) * ds));
  plan.speeds = v;
  plan.times.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    plan.times[i + 1] = plan.times[i] + 2 * ds / (v[i] + v[i + 1]);
  plan.duration = plan.times[n];
}

PlanResult plan_joint_move(const JointLimits& limits, const JointMotionLimits& motion,
                           const JointVector& start, const JointVector& goal) {
  PlanResult r;
  for (std::size_t j = 0; j < 6; ++j) {
    if (!std::isfinite(goal[j]) || !std::isfinite(start[j])) {
      r.error = IkError::kNotFinite;
      r.detail = "joint " + std::to_string(j) + " is NaN or Inf";
      return r;
    }
    if (goal[j] < limits.lower[j] || goal[j] > limits.upper[j]) {
      r.error = IkError::kJointLimit;
      r.detail = "joint " + std::to_string(j) + " = " + std::to_string(goal[j]) + " outside [" +
                 std::to_string(limits.lower[j]) + ", " + std::to_string(limits.upper[j]) + "]";
      return r;
    }
  }
  // Sampled like a Cartesian line, so that the same time scaling applies.
  double span = 0;
  for (std::size_t j = 0; j < 6; ++j)
    span = std::max(span, std::fabs(goal[j] - start[j]) / (j == 0 ? 0.1 : 1.0));
  const int n = std::max(2, static_cast<int>(std::ceil(span / 0.01)));
  CartesianPlan plan;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    JointVector q;
    for (std::size_t j = 0; j < 6; ++j) q[j] = start[j] + s * (goal[j] - start[j]);
    plan.samples.push_back(q);
  }
  time_scale(plan, motion);
  r.plan = plan;
  return r;
}

}  // namespace mavi::manipulator
