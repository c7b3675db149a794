#pragma once
// What a controller may need to know of the servo that drives one of its joints, read from the
// bus layout file without handing out the layout itself (bus_layout.hpp stays the DCM's and the
// simulated bus's): a controller speaks in joint names and SI units, and checks its own settings
// against the servo's at start.
#include <optional>
#include <string>

namespace mavi::dcm {

struct ServoInfo {
  bool current_based_position = false;  // its Goal Current caps its torque (compliance, grippers)
  double max_current_a = 0;             // its Current Limit; 0: the servo's own ceiling
  double lead_m_per_rev = 0;            // > 0: a linear joint, metres per output turn
};

// The servo driving `joint` in the bus layout file `bus_file`, or nothing if no servo does.
// Throws mavi::dcm::BusLayoutError (a std::runtime_error) if the file is not a valid layout.
std::optional<ServoInfo> servo_info(const std::string& bus_file, const std::string& joint);

}  // namespace mavi::dcm
