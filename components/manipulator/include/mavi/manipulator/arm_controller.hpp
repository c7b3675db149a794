#pragma once
// The arm's 100 Hz controller (pure logic, no middleware: the component feeds it the measured
// joints and sends what it returns).
//
// Goals, each refused with a reason before anything moves (a typed IK failure, a NaN, a limit):
//   pose goal   a straight line of the tool to the pose (cartesian_path.hpp), time-scaled to the
//               joints' limits;
//   joint goal  every named joint to its value on the same trapezoid (the others keep theirs);
//   twist       teleoperation: each step moves the tool's target by twist·dt, pulled back into the
//               workspace (nearest_reachable) and solved on the branch nearest the last setpoint;
//               a step that would make a joint exceed its speed is shortened; a target no IK
//               solves is not taken (the arm stops at the boundary, and says so); no twist for
//               `twist_timeout_s` ends it (the link to the armband dropped);
//   stop        hold the setpoint of now.
// A new goal preempts the one running. Compliance: the wrench at the tool is estimated every step
// from the joint currents (arm_statics.hpp); above `collision_force_n` for `collision_time_s`
// while moving, the motion is aborted and the arm holds where it measures itself — it does not
// push on. A joint that lags its setpoint by more than `tracking_limit` aborts too.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "mavi/manipulator/arm_description.hpp"
#include "mavi/manipulator/arm_statics.hpp"
#include "mavi/manipulator/cartesian_path.hpp"
#include "mavi/manipulator/tool_frame.hpp"

namespace mavi::manipulator {

struct ArmControllerOptions {
  double collision_force_n = 15.0;
  double collision_time_s = 0.05;
  double twist_timeout_s = 0.2;
  double max_linear_speed = 0.20;  // m/s of a teleop twist
  double max_angular_speed = 1.0;  // rad/s
  double goal_tolerance =
      0.01;  // rad (m for the lift, /10) between the final setpoint and the measured joints
  double settle_time_s = 3.0;    // after the plan's end, to come within tolerance
  double tracking_limit = 0.35;  // rad (m for the lift, /10)
  // Velocity feedforward: a servo's position loop, ω = Kp (goal − q), lags a goal that moves at q̇
  // by q̇ / Kp. Sending goal = q_d + q̇_d / Kp along a plan cancels that lag exactly for a
  // first-order loop, so the joints stay together on the path instead of each trailing by its own
  // speed. 1/Kp: the simulated MX-106's position gain is 8 /s (a real one at the default Position P
  // Gain of 850 is near 6.6 /s); 0 turns it off.
  double servo_lag_s = 0.125;
};

struct MeasuredJoints {
  JointVector position{}, velocity{}, current{};  // current in A, signed as the joint
  double stamp = 0;  // s, when the bus was read (the accelerations are differences over these)
};

struct ArmStatusView {
  std::string state = "idle";  // idle, moving, teleop, holding
  std::string goal;            // pose, joint, twist
  std::uint32_t goal_id = 0;
  double progress = 0;
  std::string result, reason;  // of the last goal that ended: reached, aborted, rejected, stopped
};

class ArmController {
 public:
  ArmController(ArmDescription arm, ArmControllerOptions options);

  // nullopt: accepted. Otherwise the reason it was refused (then nothing changes but the status).
  std::optional<std::string> pose_goal(const ArmPose& goal);  // in the arm frame
  std::optional<std::string> joint_goal(const std::array<std::optional<double>, 6>& goal);
  std::optional<std::string> twist(const Vec3& linear, const Vec3& angular,
                                   double now);  // arm frame
  void stop(const std::string& why);
  // Records a goal refused before it reached the controller (a wrong frame, an unknown joint).
  void refuse(const std::string& reason);

  // One control step. nullopt until the first measurement; then the setpoint to send.
  std::optional<JointVector> step(const MeasuredJoints& measured, double now);

  const ArmStatusView& status() const { return status_; }
  const JointVector& setpoint() const {
    return setpoint_;
  }  // where the arm is held (no feedforward lead)
  bool started() const { return measured_once_; }
  std::uint64_t status_version() const { return version_; }  // grows with every change of status
  const Wrench& wrench() const { return wrench_; }
  ArmPose measured_pose() const { return forward_kinematics(arm_.geometry, measured_.position); }
  const ArmDescription& arm() const { return arm_; }

 private:
  enum class Mode { kIdle, kPlan, kTeleop, kHolding };
  void end(const std::string& result, const std::string& reason, Mode next);
  void begin(Mode mode, const std::string& goal);
  void set_reason(const std::string& reason);
  // On the bus's stamps of measured_: the time since the reading before, 0 when there is no new
  // reading (the estimate stands).
  double estimate_wrench();
  void teleop_step(double dt);
  double scale(std::size_t j) const {
    return j == 0 ? 0.1 : 1.0;
  }  // the lift's metres against radians

  ArmDescription arm_;
  ArmControllerOptions options_;
  Mode mode_ = Mode::kIdle;
  bool measured_once_ = false;
  MeasuredJoints measured_;
  JointVector setpoint_{};
  CartesianPlan plan_;
  std::optional<double> plan_start_;
  double last_step_ = 0;
  ArmPose teleop_target_;
  Vec3 twist_linear_{}, twist_angular_{};
  double last_twist_ = 0;
  bool at_boundary_ = false;
  std::deque<std::pair<double, MeasuredJoints>> history_;  // the last 50 ms, for the accelerations
  Wrench wrench_;
  double over_threshold_s_ = 0;
  ArmStatusView status_;
  std::uint64_t version_ = 0;
};

}  // namespace mavi::manipulator
