#include "mavi/manipulator/arm_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mavi::manipulator {
namespace {

std::string fixed(double v, int digits = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

bool finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

ArmController::ArmController(ArmDescription arm, ArmControllerOptions options)
    : arm_(std::move(arm)), options_(options) {}

void ArmController::begin(Mode mode, const std::string& goal) {
  if (mode_ == Mode::kPlan || mode_ == Mode::kTeleop) {
    status_.result = "aborted";
    status_.reason =
        "goal " + std::to_string(status_.goal_id) + " preempted by a new " + goal + " goal";
  } else {
    status_.result.clear();
    status_.reason.clear();
  }
  mode_ = mode;
  status_.state = mode == Mode::kPlan ? "moving" : "teleop";
  status_.goal = goal;
  ++status_.goal_id;
  status_.progress = 0;
  at_boundary_ = false;
  ++version_;
}

void ArmController::end(const std::string& result, const std::string& reason, Mode next) {
  mode_ = next;
  status_.state = next == Mode::kHolding ? "holding" : "idle";
  status_.result = result;
  status_.reason = reason;
  if (result == "reached") status_.progress = 1;
  at_boundary_ = false;
  ++version_;
}

void ArmController::refuse(const std::string& reason) {
  status_.result = "rejected";
  status_.reason = reason;
  ++version_;
}

void ArmController::set_reason(const std::string& reason) {
  if (status_.reason == reason) return;
  status_.reason = reason;
  ++version_;
}

std::optional<std::string> ArmController::pose_goal(const ArmPose& goal) {
  if (!measured_once_) {
    refuse("no joint states yet");
    return status_.reason;
  }
  // Say what is wrong with the goal itself before what is wrong with the way there.
  const IkResult at_goal = inverse_kinematics(arm_.geometry, arm_.limits, goal, setpoint_);
  if (!at_goal.ok()) {
    refuse(std::string("goal ") + to_string(at_goal.error) +
           (at_goal.detail.empty() ? "" : ": " + at_goal.detail));
    return status_.reason;
  }
  PlanResult r = plan_straight_line(arm_.geometry, arm_.limits, arm_.motion, setpoint_, goal);
  if (!r.ok()) {
    refuse(std::string("no straight line to the goal: ") + to_string(r.error) +
           (r.detail.empty() ? "" : ", " + r.detail));
    return status_.reason;
  }
  plan_ = std::move(*r.plan);
  plan_start_.reset();
  begin(Mode::kPlan, "pose");
  return std::nullopt;
}

std::optional<std::string> ArmController::joint_goal(
    const std::array<std::optional<double>, 6>& goal) {
  if (!measured_once_) {
    refuse("no joint states yet");
    return status_.reason;
  }
  JointVector target = setpoint_;
  for (std::size_t j = 0; j < 6; ++j) {
    if (goal[j]) target[j] = *goal[j];
  }
  PlanResult r = plan_joint_move(arm_.limits, arm_.motion, setpoint_, target);
  if (!r.ok()) {
    std::string detail = r.detail;
    // Name the joint rather than its index.
    for (std::size_t j = 0; j < 6; ++j) {
      const std::string index = "joint " + std::to_string(j);
      if (detail.rfind(index, 0) == 0) detail = arm_.joint_names[j] + detail.substr(index.size());
    }
    refuse(std::string(to_string(r.error)) + ": " + detail);
    return status_.reason;
  }
  plan_ = std::move(*r.plan);
  plan_start_.reset();
  begin(Mode::kPlan, "joint");
  return std::nullopt;
}

std::optional<std::string> ArmController::twist(const Vec3& linear, const Vec3& angular,
                                                double now) {
  if (!finite(linear) || !finite(angular)) {
    refuse("a twist with NaN or Inf");
    return status_.reason;
  }
  if (!measured_once_) {
    refuse("no joint states yet");
    return status_.reason;
  }
  // Capped as a whole, so that the direction the user pushes is kept.
  const double v = std::sqrt(linear[0] * linear[0] + linear[1] * linear[1] + linear[2] * linear[2]);
  const double w =
      std::sqrt(angular[0] * angular[0] + angular[1] * angular[1] + angular[2] * angular[2]);
  const double k = std::min({1.0, v > 0 ? options_.max_linear_speed / v : 1.0,
                             w > 0 ? options_.max_angular_speed / w : 1.0});
  for (int i = 0; i < 3; ++i) {
    twist_linear_[static_cast<std::size_t>(i)] = k * linear[static_cast<std::size_t>(i)];
    twist_angular_[static_cast<std::size_t>(i)] = k * angular[static_cast<std::size_t>(i)];
  }
  last_twist_ = now;
  if (mode_ != Mode::kTeleop) {
    teleop_target_ = forward_kinematics(arm_.geometry, setpoint_);
    begin(Mode::kTeleop, "twist");
  }
  return std::nullopt;
}

void ArmController::stop(const std::string& why) {
  if (mode_ == Mode::kPlan || mode_ == Mode::kTeleop) {
    end("aborted", why, Mode::kHolding);
  } else if (mode_ != Mode::kHolding) {
    mode_ = Mode::kHolding;
    status_.state = "holding";
    ++version_;
  }
}

double ArmController::estimate_wrench() {
  // Accelerations from the measured velocities over about 50 ms (the DCM's velocity counts are
  // coarse, 0.024 rad/s, so a shorter span would be mostly quantization). That difference is the
  // acceleration at the middle of the span, so the currents, velocities and positions are taken
  // from there as well: aligned, the rotor-inertia term cancels the currents of a start or a stop
  // (for the lift it is large: 0.02 m/s² is 30 N), at a cost of 25 ms of latency.
  const double stamp = measured_.stamp;
  if (!history_.empty() && stamp < history_.back().first - 0.5)
    history_.clear();  // the bus's clock restarted
  if (!history_.empty() && stamp <= history_.back().first)
    return 0;  // no new reading this cycle: the estimate stands
  const double since = history_.empty() ? 0 : stamp - history_.back().first;
  history_.emplace_back(stamp, measured_);
  while (history_.size() > 2 && stamp - history_[1].first >= 0.05) history_.pop_front();
  const auto& [t0, first] = history_.front();
  const MeasuredJoints& middle = history_[history_.size() / 2].second;
  JointVector acceleration{};
  if (stamp - t0 > 0.015) {
    for (std::size_t j = 0; j < 6; ++j)
      acceleration[j] = (measured_.velocity[j] - first.velocity[j]) / (stamp - t0);
  }
  const JointVector contact =
      contact_forces(arm_.statics, middle.position, middle.current, middle.velocity, acceleration);
  wrench_ = tool_wrench(arm_.geometry, middle.position, contact);
  return since;
}

void ArmController::teleop_step(double dt) {
  const auto rates = angle_rates(teleop_target_, twist_angular_);
  if (!rates) {
    set_reason("the tool points straight up or down: yaw and roll are one turn there");
    return;
  }
  ArmPose wanted = teleop_target_;
  wanted.x += twist_linear_[0] * dt;
  wanted.y += twist_linear_[1] * dt;
  wanted.z += twist_linear_[2] * dt;
  wanted.pitch += rates->pitch * dt;
  wanted.yaw = wrap_angle(wanted.yaw + rates->yaw * dt);
  wanted.roll = wrap_angle(wanted.roll + rates->roll * dt);
  const ArmPose inside = nearest_reachable(arm_.geometry, arm_.limits, wanted);
  const bool pulled_back =
      std::hypot(inside.x - wanted.x, inside.y - wanted.y) + std::fabs(inside.z - wanted.z) > 1e-9;
  // On the setpoint's elbow branch: teleoperation never flips the elbow; where that branch does not
  // reach, the arm stops at the boundary.
  const IkResult ik = inverse_kinematics(arm_.geometry, arm_.limits, inside,
                                         branch_for(arm_.geometry, arm_.limits, setpoint_, inside));
  if (!ik.ok()) {
    set_reason(std::string("at the workspace boundary: ") + to_string(ik.error) +
               (ik.detail.empty() ? "" : ", " + ik.detail));
    return;
  }
  // No joint faster than its limit: the step is shortened as a whole.
  double k = 1.0;
  for (std::size_t j = 0; j < 6; ++j) {
    const double dq = std::fabs((*ik.joints)[j] - setpoint_[j]);
    const double allowed = arm_.motion.max_velocity[j] * dt;
    if (dq > allowed) k = std::min(k, allowed / dq);
  }
  if (k < 1.0) {
    for (std::size_t j = 0; j < 6; ++j) setpoint_[j] += k * ((*ik.joints)[j] - setpoint_[j]);
    teleop_target_ = forward_kinematics(arm_.geometry, setpoint_);
  } else {
    setpoint_ = *ik.joints;
    teleop_target_ = inside;
  }
  set_reason(pulled_back ? "at the workspace boundary: out of reach" : "");
}

std::optional<JointVector> ArmController::step(const MeasuredJoints& m, double now) {
  const double dt = measured_once_ ? std::clamp(now - last_step_, 0.0, 0.1) : 0.0;
  last_step_ = now;
  measured_ = m;
  if (!measured_once_) {
    setpoint_ = m.position;  // start by holding where the arm is
    measured_once_ = true;
  }
  const double reading_dt = estimate_wrench();
  const double force = wrench_.force_norm();
  const bool moving = mode_ == Mode::kPlan || mode_ == Mode::kTeleop;
  // Counted while moving only: a new goal away from a contact must be able to start. Counted in
  // the time of the readings over the threshold: when readings are lost (a bus that drops
  // replies), one reading over it must not count for the whole gap.
  const bool over = moving && force > options_.collision_force_n;
  if (!over) {
    over_threshold_s_ = 0.0;
  } else if (reading_dt > 0) {
    over_threshold_s_ += std::min(reading_dt, 0.02);
  }
  if (over && over_threshold_s_ >= options_.collision_time_s) {
    setpoint_ =
        m.position;  // hold where it is: pushing on into what it hit would only press harder
    end("aborted",
        "collision: " + fixed(force, 1) + " N at the tool, towards (" +
            fixed(wrench_.force[0] / force, 2) + ", " + fixed(wrench_.force[1] / force, 2) + ", " +
            fixed(wrench_.force[2] / force, 2) + ") in the arm frame",
        Mode::kHolding);
    return setpoint_;
  }
  if (mode_ == Mode::kPlan) {
    if (!plan_start_) plan_start_ = now;
    const double t = now - *plan_start_;
    setpoint_ = plan_.at(t);
    status_.progress = plan_.duration > 0 ? plan_.s_at(t) : 1.0;
    // The goal sent leads the plan by the servos' lag (see servo_lag_s), within the joints' limits.
    JointVector goal = setpoint_;
    if (options_.servo_lag_s > 0 && t < plan_.duration) {
      const JointVector ahead = plan_.at(t + 0.01);
      for (std::size_t j = 0; j < 6; ++j) {
        goal[j] = std::clamp(setpoint_[j] + options_.servo_lag_s * (ahead[j] - setpoint_[j]) / 0.01,
                             arm_.limits.lower[j], arm_.limits.upper[j]);
      }
    }
    for (std::size_t j = 0; j < 6; ++j) {
      const double lag = std::fabs(m.position[j] - setpoint_[j]);
      if (lag > options_.tracking_limit * scale(j)) {
        setpoint_ = m.position;
        end("aborted",
            arm_.joint_names[j] + " lags its setpoint by " + fixed(lag) + (j == 0 ? " m" : " rad"),
            Mode::kHolding);
        return setpoint_;
      }
    }
    if (t >= plan_.duration) {
      double worst = 0;
      std::size_t worst_joint = 0;
      for (std::size_t j = 0; j < 6; ++j) {
        const double e = std::fabs(m.position[j] - setpoint_[j]) / scale(j);
        if (e > worst) worst = e, worst_joint = j;
      }
      if (worst <= options_.goal_tolerance) {
        end("reached", "", Mode::kIdle);
      } else if (t > plan_.duration + options_.settle_time_s) {
        end("aborted",
            "did not settle: " + arm_.joint_names[worst_joint] + " is " +
                fixed(worst * scale(worst_joint)) + " from its goal",
            Mode::kIdle);
      }
    }
    return goal;
  } else if (mode_ == Mode::kTeleop) {
    for (std::size_t j = 0; j < 6; ++j) {
      const double lag = std::fabs(m.position[j] - setpoint_[j]);
      if (lag >
          options_.tracking_limit * scale(j)) {  // blocked or limp: the target must not run away
        setpoint_ = m.position;
        end("aborted",
            arm_.joint_names[j] + " lags its setpoint by " + fixed(lag) + (j == 0 ? " m" : " rad"),
            Mode::kHolding);
        return setpoint_;
      }
    }
    if (now - last_twist_ > options_.twist_timeout_s) {
      end("stopped", "no twist for " + fixed(options_.twist_timeout_s, 2) + " s", Mode::kIdle);
    } else {
      teleop_step(dt);
    }
  }
  return setpoint_;
}

}  // namespace mavi::manipulator
