#pragma once
// The motion of a simulated MX-106(2.0), written back into its control table each step.
//
// Model (per servo, at the output shaft, in the table's raw units):
//   velocity command u: goal velocity (velocity mode); Kp·(goal − present position), clamped to
//   the profile velocity or else the velocity limit (position modes); proportional to the goal
//   current (current mode). Then a first-order lag, dv/dt = (u − v)/τ with τ = 50 ms, the
//   response of an MX-106 with its default gains to a step, capped by the acceleration limit; the
//   position integrates v (0.229 rpm per unit, 4096 counts per turn).
//   Present current = (J·dv/dt + b·v)/k_t + load, where `load` is what the world adds (a wall, a
//   payload, gravity); it is capped by the Current Limit and, in current-based position mode, by
//   the Goal Current: past the cap the cap drives the joint, so a large load stalls it or pushes it
//   back. Voltage sags with current; temperature rises with current² and cools towards 30 °C.
//   Torque off: no drive; the joint coasts to rest under friction (τ_free = 0.2 s) and goes free.
// Deterministic: no noise here (the world adds noise with its own seed).
#include <chrono>
#include <optional>

#include "mavi/sim/simulated_device.hpp"

namespace mavi::sim {

struct ServoModelParams {
  double time_constant_s = 0.05;
  double free_time_constant_s = 0.2;
  double position_gain_per_s = 8.0;  // Kp: counts/s per count of error, as velocity
  double amps_per_rad_s2 = 0.004;    // J / k_t
  double amps_per_rad_s = 0.05;      // b / k_t
  double supply_v = 12.0;
  double sag_v_per_a = 0.15;
  double heat_c_per_a2_s = 0.5;
  double cool_per_s = 0.01;
};

// One per servo: it keeps position, velocity and temperature as real numbers between steps (the
// table holds integers, and at 1 kHz a slow joint moves far less than one count per step).
class ServoModel {
 public:
  explicit ServoModel(ServoModelParams params = {}) : params_(params) {}
  // Advances `servo` by dt. `load_current_a` is the extra current an external torque draws.
  void step(SimulatedDevice& servo, std::chrono::nanoseconds dt, double load_current_a = 0.0);
  // The true position in counts, between the table's integers (ground truth for tests).
  std::optional<double> position_counts() const {
    return initialized_ ? std::optional<double>(position_) : std::nullopt;
  }

 private:
  ServoModelParams params_;
  bool initialized_ = false;
  double position_ = 0, velocity_ = 0, temperature_ = 30, tick_ms_ = 0;
};

// Units of the MX-106(2.0) table.
inline constexpr double kRadPerCount = 2.0 * 3.141592653589793 / 4096.0;
inline constexpr double kRadPerSecPerVelocityUnit = 0.229 * 2.0 * 3.141592653589793 / 60.0;
inline constexpr double kAmpsPerCurrentUnit = 0.00336;

}  // namespace mavi::sim
