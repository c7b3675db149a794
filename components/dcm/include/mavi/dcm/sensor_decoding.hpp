#pragma once
// The sensor modules' output blocks (Bulk Read from address 128, see SENSOR_MODULES.md) in SI
// units. Each decoder checks the block's length and returns nothing for a block of the wrong size,
// so a short or foreign reply can never be read as a measurement.
#include <array>
#include <cstdint>
#include <optional>
#include <span>

namespace mavi::dcm {

struct ImuReading {
  std::array<double, 4> orientation_wxyz{1, 0, 0, 0};  // unit quaternion, sensor frame in the world
  std::array<double, 3> angular_velocity{};            // rad/s
  // What an accelerometer measures (REP 145): the module's linear acceleration (gravity removed
  // by the BNO055's fusion) plus gravity put back along the fused orientation, in m/s².
  std::array<double, 3> linear_acceleration{};
  std::array<double, 3> linear_acceleration_without_gravity{};
  std::uint8_t calibration =
      0;  // 2 bits each, from the top: system, gyro, accelerometer, magnetometer
  std::uint16_t sample_counter = 0;
  int system_calibration() const { return (calibration >> 6) & 3; }
};

struct RangeReading {
  bool echo = false;  // false: nothing within range (the module reports 0 mm)
  double range_m = 0;
  std::uint16_t sample_counter = 0;
};

struct ForceReading {
  std::array<double, 8> force_n{};
  std::uint16_t sample_counter = 0;
};

// Standard gravity, m/s².
inline constexpr double kGravity = 9.80665;

std::optional<ImuReading> decode_imu(std::span<const std::uint8_t> block);
std::optional<RangeReading> decode_range(std::span<const std::uint8_t> block);
std::optional<ForceReading> decode_force(std::span<const std::uint8_t> block);

}  // namespace mavi::dcm
