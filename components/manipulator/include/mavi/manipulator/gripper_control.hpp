#pragma once
// A parallel gripper on one current-based position servo (pure logic, no middleware).
//
// A command becomes a goal position and a Goal Current: the squeeze force F the user allows is a
// torque τ = F · dw/dq (virtual work, τ dq = F dw, with dw/dq the opening per radian), so
// I = τ / k_t. The servo's current cap then limits the force the fingers can ever exert on what
// they hold.
// Grasp detection: the fingers were sent towards closed and stopped (speed below `stall_speed` for
// `stall_time`) farther than `tolerance` from the goal — something is between them: `grasped`, with
// its width. Stopped short while opening: `blocked`. Within tolerance: `reached`.
#include <optional>
#include <string>

#include "mavi/manipulator/arm_description.hpp"

namespace mavi::manipulator {

struct GripperTuning {
  double default_force_n = 20.0;
  double max_force_n = 60.0;  // what a command may ask for at most
  double stall_speed = 0.05;  // rad/s
  double stall_time_s = 0.2;
  double tolerance = 0.03;  // rad
};

enum class GripperAction { kOpen, kClose, kMove };

class GripperController {
 public:
  enum class State { kIdle, kMoving, kReached, kGrasped, kBlocked };

  GripperController(GripperSpec spec, const ArmStatics& statics, GripperTuning tuning = {});

  // A reason when refused (nothing changes then): a non-finite or impossible width or force.
  std::optional<std::string> command(GripperAction action, double width, double max_force_n);
  // Each cycle, with the measured joint (position rad, velocity rad/s, current A as the joint).
  void update(double position, double velocity, double current, double dt);

  const GripperSpec& spec() const { return spec_; }
  State state() const { return state_; }
  static const char* to_string(State s);
  double goal_position() const { return goal_; }
  double goal_current() const { return current_; }  // A, the Goal Current to send
  bool has_goal() const { return has_goal_; }
  double width() const { return spec_.width(position_); }
  double goal_width() const { return spec_.width(goal_); }
  double force() const;  // N, from the last current
  std::optional<double> object_width() const { return object_width_; }

 private:
  GripperSpec spec_;
  ArmStatics statics_;
  GripperTuning tuning_;
  State state_ = State::kIdle;
  bool has_goal_ = false;
  double goal_ = 0, current_ = 0, position_ = 0, current_now_ = 0, still_s_ = 0, moving_s_ = 0;
  std::optional<double> object_width_;
};

}  // namespace mavi::manipulator
