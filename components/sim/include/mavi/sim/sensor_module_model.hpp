#pragma once
// The sampling of a simulated sensor module (components/dcm/SENSOR_MODULES.md): its outputs hold
// what the world last wrote into them (set_value), and its sample counter advances at the rate the
// real module measures, so a master sees a new sample exactly as often as the robot would give one.
//   IMU (BNO055 fusion output): 100 Hz.
//   Ultrasonic: 25 Hz — an echo from 5 m returns after 29 ms, and the transducer must ring down
//   before the next ping; 40 ms per measurement is what such modules manage.
//   Force (strain-gauge ADC): 100 Hz.
#include <chrono>

#include "mavi/sim/simulated_device.hpp"

namespace mavi::sim {

// Samples per second of a module model; 0 for a device that is not a sensor module.
double module_sample_rate_hz(const dcm::DeviceModel& model);

class SensorModuleModel {
 public:
  void step(SimulatedDevice& module, std::chrono::nanoseconds dt);

 private:
  double phase_ = 0;  // fraction of a sample period elapsed
};

}  // namespace mavi::sim
