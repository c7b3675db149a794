#pragma once
// The proximity ring the page draws (PROTOCOL.md `proximity`): around the robot, 12 sectors of 30°,
// sector 0 centred on base_link's +x and counted counter-clockwise (sector 3 is the left, +y); in
// each, the nearest obstacle's distance from the robot's footprint (0 when it touches or is
// inside), or nothing when no sensor sees anything there. The points are the collision monitor's
// own (mavi::collision_monitor::ObstacleSensors: the scan placed by its mount, each ultrasonic
// range as three points across its cone, the robot's own returns dropped), so the ring shows what
// the monitor slows and stops for.
#include <array>
#include <optional>
#include <vector>

#include "mavi/collision_monitor/collision_monitor.hpp"

namespace mavi::station {

inline constexpr int kProximitySectors = 12;

using ProximitySectors = std::array<std::optional<double>, kProximitySectors>;

// The sector of a direction (rad, from +x, counter-clockwise): [−15°, 15°) is 0, [15°, 45°) is 1.
int proximity_sector(double angle);

// The nearest obstacle per sector, measured from the footprint (`footprint`'s half_length and
// half_width; its margins are not used). A point at base_link's origin falls in sector 0.
ProximitySectors proximity_sectors(const std::vector<collision_monitor::ObstaclePoint>& points,
                                   const collision_monitor::CollisionMonitorParams& footprint);

}  // namespace mavi::station
