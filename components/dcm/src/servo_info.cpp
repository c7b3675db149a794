#include "mavi/dcm/servo_info.hpp"

#include "mavi/dcm/bus_layout.hpp"

namespace mavi::dcm {

std::optional<ServoInfo> servo_info(const std::string& bus_file, const std::string& joint) {
  const BusLayout layout = load_bus_layout(bus_file);
  const DeviceSpec* spec = layout.by_role(joint);
  if (!spec || !spec->is_servo()) return std::nullopt;
  return ServoInfo{*spec->mode == OperatingMode::kCurrentBasedPosition, spec->max_current,
                   spec->lead_m_per_rev};
}

}  // namespace mavi::dcm
