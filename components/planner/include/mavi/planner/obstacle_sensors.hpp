#pragma once
// What the collision monitor sees: the lidar's newest scan and the ultrasonic sensors' newest
// ranges as points in base_link, each dropped once older than its timeout. Pure (no messages).
#include <array>
#include <optional>
#include <vector>

#include "mavi/planner/collision_monitor.hpp"

namespace mavi::planner {

struct ObstacleSensorParams {
  double scan_timeout_s = 0.5;  // a lidar silent this long leaves the base blind
  double ultrasonic_timeout_s = 0.3;
  double ultrasonic_mount_radius =
      0.30;                   // m; sensor n looks out at n · 30° (params/robot_bus.yaml)
  double self_margin = 0.02;  // points this far inside the footprint are the robot itself
};

class ObstacleSensors {
 public:
  explicit ObstacleSensors(const ObstacleSensorParams& params,
                           const CollisionMonitorParams& footprint)
      : params_(params), footprint_(footprint) {}

  // A scan in the laser frame, the laser at `mount` (x, y, yaw in base_link).
  void add_scan(double t, const std::vector<float>& ranges, double angle_min,
                double angle_increment, double range_min, double range_max, double mount_x,
                double mount_y, double mount_yaw);
  // Range of ultrasonic sensor `index` (REP 117: +inf nothing in range, −inf closer than its
  // minimum): three points across its cone at that range.
  void add_range(double t, int index, double range, double field_of_view, double min_range);

  std::vector<ObstaclePoint> points(double now) const;
  // Whether the lidar has reported before and is now silent past its timeout.
  bool lidar_lost(double now) const {
    return scan_time_ && now - *scan_time_ > params_.scan_timeout_s;
  }
  bool lidar_seen() const { return scan_time_.has_value(); }

 private:
  ObstacleSensorParams params_;
  CollisionMonitorParams footprint_;
  std::optional<double> scan_time_;
  std::vector<ObstaclePoint> scan_points_;
  struct Range {
    std::optional<double> time;
    std::vector<ObstaclePoint> points;
  };
  std::array<Range, 12> ranges_{};
};

}  // namespace mavi::planner
