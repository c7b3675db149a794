#include "mavi/sim/sensor_module_model.hpp"

namespace mavi::sim {

double module_sample_rate_hz(const dcm::DeviceModel& model) {
  if (&model == &dcm::imu_module()) return 100.0;
  if (&model == &dcm::ultrasonic_module()) return 25.0;
  if (&model == &dcm::force_module()) return 100.0;
  return 0.0;
}

void SensorModuleModel::step(SimulatedDevice& module, std::chrono::nanoseconds dt) {
  const double rate = module_sample_rate_hz(module.model());
  if (rate <= 0) return;
  phase_ += std::chrono::duration<double>(dt).count() * rate;
  if (phase_ < 1.0) return;
  const auto samples = static_cast<std::int64_t>(phase_);
  phase_ -= static_cast<double>(samples);
  module.set_value("sample_counter", (module.value("sample_counter") + samples) & 0xFFFF);
}

}  // namespace mavi::sim
