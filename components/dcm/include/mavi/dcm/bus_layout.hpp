#pragma once
// MAVI's bus layout: every device on the bus by ID, with its model, its role on the robot and, for
// servos, how raw units map to the joint (operating mode, direction, zero offset, gear ratio or
// lead) and the joint's limits in SI units (rad, or m for the lift). Loaded strictly from YAML
// (params/robot_bus.yaml): an unknown key, a duplicate ID or role, a role on the wrong kind of
// device or limits that do not make sense is an error naming the file and line.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mavi/dcm/control_table.hpp"
#include "mavi/dcm/protocol.hpp"

namespace mavi::dcm {

enum class OperatingMode : std::uint8_t {
  kCurrent = 0,
  kVelocity = 1,
  kPosition = 3,
  kExtendedPosition = 4,
  kCurrentBasedPosition = 5,
  kPwm = 16,
};

struct DeviceSpec {
  std::uint8_t id = 0;
  const DeviceModel* model = nullptr;
  std::string role;
  // Servos only:
  std::optional<OperatingMode> mode;
  int direction = 1;            // +1: joint angle grows with encoder counts; -1: mounted mirrored
  double offset = 0.0;          // joint value at encoder zero (rad, or m for the lift)
  double gear_ratio = 1.0;      // motor turns per output turn
  double lead_m_per_rev = 0.0;  // > 0: a linear joint (the lift), metres per output turn
  std::optional<double> min;    // joint limits (rad, or m)
  std::optional<double> max;
  double max_velocity = 0.0;  // rad/s or m/s; 0: the servo's own limit
  double max_current = 0.0;   // A: Current Limit, and the start's Goal Current in current-based
                              // position mode; 0: the servo's own limit

  bool is_servo() const { return mode.has_value(); }
  bool is_linear() const { return lead_m_per_rev > 0; }
};

// Where the four Mecanum wheels sit: radius, and half the distances between the wheel centres
// along x (lx, front to back) and y (ly, left to right). The robot's geometry, shared by the
// simulator and the locomotion controller; the wheels' mounting direction is in their DeviceSpec.
struct BaseGeometry {
  double wheel_radius = 0;
  double lx = 0;
  double ly = 0;
};

struct BusLayout {
  std::uint32_t baud = 1'000'000;
  std::optional<BaseGeometry> base;
  std::vector<DeviceSpec> devices;

  const DeviceSpec* by_id(std::uint8_t id) const;
  const DeviceSpec* by_role(const std::string& role) const;
};

class BusLayoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The roles a device may have on MAVI, and the kind of device each needs.
const std::vector<std::string>& servo_roles();
const std::vector<std::string>&
sensor_roles();  // body_imu, head_imu, ultrasonic_0..11, force_sensing

BusLayout load_bus_layout(const std::string& path);

}  // namespace mavi::dcm
