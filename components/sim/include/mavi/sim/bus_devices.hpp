#pragma once
// Where the simulated robot's body finds its joints and sensors on the simulated bus: the device
// that carries each, by name, and how a servo's raw units map to its joint. The bus emulation
// builds it from the bus layout (bus_from_layout.hpp); the world (sim_world.hpp) only reads it, so
// that the body knows joints and sensors by the robot description's names and never the layout.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace mavi::sim {

// A servo as its joint sees it. The conversions are affine in the raw units (joint_conversion.hpp
// of the DCM): q = offset + counts · per_count, q̇ = units · per_velocity_unit, both signed by the
// mounting direction; the motor's current is the joint's times `direction`.
struct ServoOnBus {
  std::uint8_t id = 0;
  double offset = 0;             // joint value at count 0 (rad, or m)
  double per_count = 0;          // rad (or m) per position count
  double per_velocity_unit = 0;  // rad/s (or m/s) per velocity unit
  int direction = 1;
  double position(double counts) const { return offset + counts * per_count; }
  double velocity(double units) const { return units * per_velocity_unit; }
};

struct BusDevices {
  std::map<std::string, ServoOnBus> servos;     // by joint name
  std::map<std::string, std::uint8_t> sensors;  // by sensor: body_imu, head_imu, ultrasonic_<n>

  const ServoOnBus* servo(const std::string& joint) const {
    const auto it = servos.find(joint);
    return it == servos.end() ? nullptr : &it->second;
  }
  std::optional<std::uint8_t> sensor(const std::string& name) const {
    const auto it = sensors.find(name);
    return it == sensors.end() ? std::nullopt : std::optional<std::uint8_t>(it->second);
  }
};

}  // namespace mavi::sim
