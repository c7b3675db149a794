#include "mavi/manipulator/gripper_control.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::manipulator {

GripperController::GripperController(GripperSpec spec, const ArmStatics& statics,
                                     GripperTuning tuning)
    : spec_(std::move(spec)), statics_(statics), tuning_(tuning), goal_(spec_.open_position) {}

const char* GripperController::to_string(State s) {
  switch (s) {
    case State::kIdle:
      return "idle";
    case State::kMoving:
      return "moving";
    case State::kReached:
      return "reached";
    case State::kGrasped:
      return "grasped";
    case State::kBlocked:
      return "blocked";
  }
  return "?";
}

std::optional<std::string> GripperController::command(GripperAction action, double width,
                                                      double max_force_n) {
  if (!std::isfinite(max_force_n) || max_force_n < 0) return "max_force is not a finite value >= 0";
  const double force = max_force_n == 0 ? tuning_.default_force_n : max_force_n;
  if (force < 0.5)
    return "max_force " + std::to_string(force) +
           " N is too weak to move the fingers (at least 0.5 N)";
  if (force > tuning_.max_force_n) {
    return "max_force " + std::to_string(force) + " N beyond the gripper's " +
           std::to_string(tuning_.max_force_n) + " N";
  }
  double goal = 0;
  switch (action) {
    case GripperAction::kOpen:
      goal = spec_.open_position;
      break;
    case GripperAction::kClose:
      goal = spec_.closed_position;
      break;
    case GripperAction::kMove:
      if (!std::isfinite(width) || width < 0 || width > spec_.max_width + 1e-9) {
        return "width " + std::to_string(width) + " m outside [0, " +
               std::to_string(spec_.max_width) + "]";
      }
      goal = spec_.position(width);
      break;
  }
  goal_ = goal;
  // I = F · dw/dq / k_t: at a standstill on the object all of the capped current squeezes it. (No
  // margin for friction: it only slows the fingers while they move, and would add to the squeeze.)
  current_ = force * spec_.metres_per_rad() / statics_.torque_constant_nm_per_a;
  has_goal_ = true;
  state_ = State::kMoving;
  still_s_ = moving_s_ = 0;
  object_width_.reset();
  return std::nullopt;
}

double GripperController::force() const {
  return std::fabs(current_now_) * statics_.torque_constant_nm_per_a / spec_.metres_per_rad();
}

void GripperController::update(double position, double velocity, double current, double dt) {
  position_ = position;
  current_now_ = current;
  if (state_ != State::kMoving) {
    // A held object that slips out lets the fingers close: it is no longer grasped.
    if (state_ == State::kGrasped && std::fabs(position - goal_) <= tuning_.tolerance) {
      state_ = State::kReached;
      object_width_.reset();
    }
    return;
  }
  moving_s_ += dt;
  const double error = goal_ - position;
  if (std::fabs(error) <= tuning_.tolerance && std::fabs(velocity) < tuning_.stall_speed) {
    state_ = State::kReached;
    return;
  }
  // Give the servo time to start before a standstill means anything.
  still_s_ = std::fabs(velocity) < tuning_.stall_speed && moving_s_ > tuning_.stall_time_s
                 ? still_s_ + dt
                 : 0.0;
  if (still_s_ < tuning_.stall_time_s || std::fabs(error) <= tuning_.tolerance) return;
  const bool closing = (spec_.closed_position - spec_.open_position) * error > 0;
  if (closing) {
    state_ = State::kGrasped;
    object_width_ = spec_.width(position);
  } else {
    state_ = State::kBlocked;
  }
}

}  // namespace mavi::manipulator
