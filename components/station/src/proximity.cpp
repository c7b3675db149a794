#include "mavi/station/proximity.hpp"

#include <algorithm>
#include <cmath>

namespace mavi::station {

int proximity_sector(double angle) {
  constexpr double kWidth = 2 * M_PI / kProximitySectors;
  // Shifted by half a sector, so that sector 0 is centred on +x, then wrapped into [0, 12).
  const int s = static_cast<int>(std::floor((angle + kWidth / 2) / kWidth)) % kProximitySectors;
  return s < 0 ? s + kProximitySectors : s;
}

ProximitySectors proximity_sectors(const std::vector<collision_monitor::ObstaclePoint>& points,
                                   const collision_monitor::CollisionMonitorParams& footprint) {
  ProximitySectors sectors;
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const double d = std::max(0.0, collision_monitor::footprint_distance(footprint, 0, p.x, p.y));
    auto& s = sectors[static_cast<std::size_t>(proximity_sector(std::atan2(p.y, p.x)))];
    if (!s || d < *s) s = d;
  }
  return sectors;
}

}  // namespace mavi::station
