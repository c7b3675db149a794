#include "mavi/dcm/sensor_decoding.hpp"

#include <cmath>

#include "mavi/dcm/packet.hpp"

namespace mavi::dcm {
namespace {

double s16(std::span<const std::uint8_t> b, std::size_t offset) {
  return static_cast<double>(static_cast<std::int16_t>(get_le(b, offset, 2)));
}

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

}  // namespace

std::optional<ImuReading> decode_imu(std::span<const std::uint8_t> block) {
  if (block.size() != 24) return std::nullopt;  // 128..151
  ImuReading r;
  // BNO055 units: quaternion 1/2^14, angular velocity 1/16 °/s, linear acceleration 1/100 m/s².
  double q[4];
  for (int i = 0; i < 4; ++i) q[i] = s16(block, 2 * i) / 16384.0;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  // A quaternion far from unit length is not a fused orientation (the fusion is not running).
  if (!(norm > 0.9 && norm < 1.1)) return std::nullopt;
  for (int i = 0; i < 4; ++i) r.orientation_wxyz[i] = q[i] / norm;
  for (int i = 0; i < 3; ++i) r.angular_velocity[i] = s16(block, 8 + 2 * i) / 16.0 * kDegToRad;
  for (int i = 0; i < 3; ++i)
    r.linear_acceleration_without_gravity[i] = s16(block, 14 + 2 * i) / 100.0;
  // Gravity in the sensor frame: the world's up axis (0, 0, g) rotated into the sensor frame,
  // g_s = R(q)ᵀ · (0, 0, g); its components are g · (third row of R) = g · (2(xz − wy),
  // 2(yz + wx), 1 − 2(x² + y²)). An accelerometer at rest reads +g upwards (REP 145).
  const auto [w, x, y, z] = r.orientation_wxyz;
  const double gs[3] = {2 * (x * z - w * y) * kGravity, 2 * (y * z + w * x) * kGravity,
                        (1 - 2 * (x * x + y * y)) * kGravity};
  for (int i = 0; i < 3; ++i)
    r.linear_acceleration[i] = r.linear_acceleration_without_gravity[i] + gs[i];
  r.calibration = block[20];
  r.sample_counter = static_cast<std::uint16_t>(get_le(block, 22, 2));
  return r;
}

std::optional<RangeReading> decode_range(std::span<const std::uint8_t> block) {
  if (block.size() != 4) return std::nullopt;  // 128..131
  RangeReading r;
  const std::uint32_t mm = get_le(block, 0, 2);
  r.echo = mm != 0;
  r.range_m = static_cast<double>(mm) / 1000.0;
  r.sample_counter = static_cast<std::uint16_t>(get_le(block, 2, 2));
  return r;
}

std::optional<ForceReading> decode_force(std::span<const std::uint8_t> block) {
  if (block.size() != 18) return std::nullopt;  // 128..145
  ForceReading r;
  for (std::size_t c = 0; c < 8; ++c) r.force_n[c] = s16(block, 2 * c) / 100.0;
  r.sample_counter = static_cast<std::uint16_t>(get_le(block, 16, 2));
  return r;
}

}  // namespace mavi::dcm
