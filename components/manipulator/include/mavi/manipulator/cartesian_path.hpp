#pragma once
// A straight-line move of the tool in Cartesian space, time-scaled to the joints' limits (pure
// maths, no middleware).
//
// Path: the tool point moves along the segment from the start pose to the goal; the angles
// (pitch, yaw the short way round, roll) move in proportion, s ∈ [0, 1]. The path is sampled every
// `step` (at most 5 mm or 0.01 rad, finer where the joints turn fast), each sample solved by the
// analytic IK on the start's elbow branch, so the elbow never flips mid-move; a sample that does
// not solve on it fails the whole plan, typed, before anything moves.
// Time scaling (after Bobrow et al., "Time-optimal control of robotic manipulators along specified
// paths", IJRR 1985, discretized): along s the joints move at q' ṡ and accelerate at
// q' s̈ + q'' ṡ². At every sample the path speed is capped so that no joint exceeds its velocity
// limit (ṡ ≤ v_j / |q_j'|) and the curvature term takes at most half of its acceleration limit
// (ṡ² ≤ a_j / 2|q_j''|); the other half bounds s̈ ≤ a_j / 2|q_j'|. A forward pass from rest
// (ṡ²_{i+1} ≤ ṡ²_i + 2 s̈ Δs) and a backward pass to rest give the fastest profile under these caps,
// with constant s̈ between samples. So the arm slows down only where the path needs it (near a
// stretched elbow, for instance), not along the whole line.
#include <optional>
#include <vector>

#include "mavi/manipulator/arm_kinematics.hpp"

namespace mavi::manipulator {

struct JointMotionLimits {
  JointVector max_velocity{0.03, 1.0, 1.0, 1.5, 1.5, 2.0};      // m/s, rad/s
  JointVector max_acceleration{0.05, 2.0, 2.0, 3.0, 3.0, 4.0};  // m/s², rad/s²
};

struct CartesianPlan {
  std::vector<JointVector> samples;  // along s, evenly spaced
  std::vector<double> times;         // when each sample is passed, s
  std::vector<double> speeds;        // ṡ there
  double duration = 0;               // s
  // The joints at time t (clamped to [0, duration]), and how far along the path that is.
  JointVector at(double t) const;
  double s_at(double t) const;
};

struct PlanResult {
  std::optional<CartesianPlan> plan;
  IkError error = IkError::kNotFinite;
  std::string detail;
  bool ok() const { return plan.has_value(); }
};

// A joint-space move: every joint from start to goal in proportion (a straight line in joint
// space), time-scaled in the same way. Fails typed on a non-finite goal or one beyond a joint
// limit.
PlanResult plan_joint_move(const JointLimits& limits, const JointMotionLimits& motion,
                           const JointVector& start, const JointVector& goal);

// Sets times, speeds and duration of a plan whose samples (at least 3) are set (see above).
void time_scale(CartesianPlan& plan, const JointMotionLimits& motion);

// The elbow branch a move from `start` keeps: the sign of θ2, or with θ2 = 0 (a stretched elbow,
// on both) the branch of the goal's solution nearest the start.
Branch branch_for(const ArmGeometry& g, const JointLimits& limits, const JointVector& start,
                  const ArmPose& goal);

PlanResult plan_straight_line(const ArmGeometry& g, const JointLimits& limits,
                              const JointMotionLimits& motion, const JointVector& start,
                              const ArmPose& goal);

}  // namespace mavi::manipulator
