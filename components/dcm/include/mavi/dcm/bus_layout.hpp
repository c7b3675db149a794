#pragma once
// MAVI's bus layout: every device on the bus by ID, with its model, its role and, for servos, how
// raw units map to the joint (operating mode, direction, zero offset, gear ratio or lead) and the
// servo's Current Limit. Only what belongs to the bus: the robot's geometry and the joints' limits
// are the robot description's (params/mavi.urdf; the DCM takes the limits from it,
// joint_limits.hpp). A servo's role is the name of the joint it drives, a joint of the robot
// description (checked where the description is read: the DCM, the simulator); a sensor module's
// role is one of sensor_roles(), which picks its model. Loaded strictly from YAML
// (params/robot_bus.yaml): an unknown key, a duplicate ID or role, a role on the wrong kind of
// device is an error naming the file and line.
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
  std::string role;  // servos: the joint it drives; sensor modules: one of sensor_roles()
  // Servos only:
  std::optional<OperatingMode> mode;
  int direction = 1;            // +1: joint angle grows with encoder counts; -1: mounted mirrored
  double offset = 0.0;          // joint value at encoder zero (rad, or m for the lift)
  double gear_ratio = 1.0;      // motor turns per output turn
  double lead_m_per_rev = 0.0;  // > 0: a linear joint (the lift), metres per output turn
  double max_current = 0.0;     // A: Current Limit, and the start's Goal Current in current-based
                                // position mode; 0: the servo's own limit

  bool is_servo() const { return mode.has_value(); }
  bool is_linear() const { return lead_m_per_rev > 0; }
};

struct BusLayout {
  std::string source;  // the file it was read from (for errors)
  std::uint32_t baud = 1'000'000;
  std::vector<DeviceSpec> devices;

  const DeviceSpec* by_id(std::uint8_t id) const;
  const DeviceSpec* by_role(const std::string& role) const;
};

class BusLayoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The roles a sensor module may have on MAVI: body_imu, head_imu, ultrasonic_0..11, force_sensing
// (each needs its module's model).
const std::vector<std::string>& sensor_roles();

BusLayout load_bus_layout(const std::string& path);

}  // namespace mavi::dcm
