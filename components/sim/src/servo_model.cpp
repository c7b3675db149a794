#include "mavi/sim/servo_model.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::sim {

void ServoModel::step(SimulatedDevice& s, std::chrono::nanoseconds dt_ns, double load_current_a) {
  const double dt = std::chrono::duration<double>(dt_ns).count();
  if (dt <= 0) return;
  // Take the table's values where something else changed them (a Clear, a reboot, a test).
  if (!initialized_ || s.value("present_position") != std::llround(position_)) {
    position_ = static_cast<double>(s.value("present_position"));
  }
  if (!initialized_ || s.value("present_velocity") != std::llround(velocity_)) {
    velocity_ = static_cast<double>(s.value("present_velocity"));
  }
  if (!initialized_) temperature_ = static_cast<double>(s.value("present_temperature"));
  initialized_ = true;
  const std::int64_t mode = s.value("operating_mode");
  const bool torque = s.value("torque_enable") != 0;
  const double v_limit = static_cast<double>(s.value("velocity_limit"));  // velocity units
  const double v = velocity_;
  double position = position_;

  double u = 0;  // commanded velocity, velocity units
  double tau = params_.free_time_constant_s;
  if (torque) {
    tau = params_.time_constant_s;
    switch (mode) {
      case 1:  // velocity
        u = static_cast<double>(s.value("goal_velocity"));
        break;
      case 0: {  // current: no-load speed proportional to the goal current
        const double amps = static_cast<double>(s.value("goal_current")) * kAmpsPerCurrentUnit;
        u = amps / params_.amps_per_rad_s / kRadPerSecPerVelocityUnit;
        break;
      }
      case 3:
      case 4:
      case 5: {  // position modes
        const double error_counts = static_cast<double>(s.value("goal_position")) - position;
        const double counts_per_s = params_.position_gain_per_s * error_counts;
        u = counts_per_s * kRadPerCount / kRadPerSecPerVelocityUnit;
        const double profile = static_cast<double>(s.value("profile_velocity"));
        const double cap = profile > 0 ? std::min(profile, v_limit) : v_limit;
        u = std::clamp(u, -cap, cap);
        break;
      }
      default:  // PWM: treated as velocity proportional to duty
        u = static_cast<double>(s.value("goal_pwm")) / 885.0 * v_limit;
        break;
    }
    u = std::clamp(u, -v_limit, v_limit);
  }
  // First-order response, exact for a constant command over the step.
  const double alpha = 1.0 - std::exp(-dt / tau);
  double v_next = v + (u - v) * alpha;
  const double accel_limit =
      static_cast<double>(s.value("acceleration_limit"));  // 214.577 rev/min² units
  const double max_dv = accel_limit * 214.577 / 60.0 / 60.0 / 0.229 * dt;  // in velocity units
  v_next = std::clamp(v_next, v - max_dv, v + max_dv);

  // The current that motion needs: I = J/k_t · dω/dt + b/k_t · ω + load. The motor cannot draw more
  // than its cap — the Current Limit, and in current-based position mode the Goal Current as well
  // (that is what makes the mode compliant). When the need exceeds the cap, the cap is what drives
  // the joint and the motion follows from it: dω/dt = (I_cap − b/k_t · ω − load) / (J/k_t), so a
  // load beyond the cap stalls the joint or pushes it back.
  const double current_limit_a =
      static_cast<double>(s.value("current_limit")) * kAmpsPerCurrentUnit;
  double cap_a = current_limit_a;
  if (mode == 5)
    cap_a = std::min(cap_a,
                     std::fabs(static_cast<double>(s.value("goal_current"))) * kAmpsPerCurrentUnit);
  auto needed_a = [&](double v_to) {
    const double rad_s2 = (v_to - v) * kRadPerSecPerVelocityUnit / dt;
    return params_.amps_per_rad_s2 * rad_s2 +
           params_.amps_per_rad_s * v_to * kRadPerSecPerVelocityUnit + load_current_a;
  };
  double amps = 0.0;
  if (torque) {
    amps = needed_a(v_next);
    if (std::fabs(amps) > cap_a) {
      amps = std::copysign(cap_a, amps);
      // Implicit in the viscous term, so that a stiff step stays stable: solve
      // J/k_t · (ω' − ω)/dt + b/k_t · ω' + load = I_cap for ω'.
      const double j = params_.amps_per_rad_s2 / dt, b = params_.amps_per_rad_s;
      const double omega = (amps - load_current_a + j * v * kRadPerSecPerVelocityUnit) / (j + b);
      v_next = omega / kRadPerSecPerVelocityUnit;
    }
  }
  const double v_mean = 0.5 * (v + v_next);
  position += v_mean * kRadPerSecPerVelocityUnit / kRadPerCount * dt;
  if (mode == 3) position = std::clamp(position, 0.0, 4095.0);

  const double current_units =
      std::clamp(amps / kAmpsPerCurrentUnit, -current_limit_a / kAmpsPerCurrentUnit,
                 current_limit_a / kAmpsPerCurrentUnit);

  velocity_ = v_next;
  position_ = position;
  s.set_value("present_velocity", std::llround(v_next));
  s.set_value("present_position", std::llround(position));
  s.set_value("present_current", std::llround(current_units));
  s.set_value("moving",
              std::abs(v_next) > static_cast<double>(s.value("moving_threshold")) ? 1 : 0);
  const double volts =
      params_.supply_v - params_.sag_v_per_a * std::abs(current_units * kAmpsPerCurrentUnit);
  s.set_value("present_input_voltage", std::llround(volts * 10.0));
  temperature_ +=
      (params_.heat_c_per_a2_s * amps * amps - params_.cool_per_s * (temperature_ - 30.0)) * dt;
  s.set_value("present_temperature", std::clamp<long long>(std::llround(temperature_), 0, 100));
  tick_ms_ = std::fmod(tick_ms_ + dt * 1000.0, 32768.0);
  s.set_value("realtime_tick", static_cast<long long>(tick_ms_));
}

}  // namespace mavi::sim
