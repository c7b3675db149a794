#pragma once
// A straight-line move of the tool in Cartesian space, time-scaled to the joints' limits (pure
// maths, no middleware).
//
// Path: the tool point moves along the segment from the start pose to the goal; the angles
// (pitch, yaw the short way round, roll) move in proportion, s ∈ [0, 1]. The path is sampled every
// `step` (at most 5 mm or 0.01 rad), each sample solved by the analytic IK on the branch nearest
// the previous sample, so the elbow never flips mid-move; a sample that does not solve fails the
// whole plan, typed, before anything moves.
// Time scaling: a trapezoid on s. With q'(s) the joints' rate of change along the path (from the
// samples), the path speed ṡ ≤ v_j / |q_j'| and acceleration s̈ ≤ a_j / |q_j'| for every joint j at
// every sample; the trapezoid takes the smallest of these, so no joint exceeds its limits (the
// q''·ṡ² term is neglected: on these slow moves it stays well below the margin left by taking the
// worst sample for the whole path).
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
  double duration = 0;               // s
  double s_velocity = 0, s_acceleration = 0;  // the trapezoid's top speed and acceleration on s
  // The joints at time t (clamped to [0, duration]).
  JointVector at(double t) const;
  double s_at(double t) const;
};

struct PlanResult {
  std::optional<CartesianPlan> plan;
  IkError error = IkError::kNotFinite;
  std::string detail;
  bool ok() const { return plan.has_value(); }
};

PlanResult plan_straight_line(const ArmGeometry& g, const JointLimits& limits, const JointMotionLimits& motion,
                              const JointVector& start, const ArmPose& goal);

}  // namespace mavi::manipulator
