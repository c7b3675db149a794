#pragma once
// What the collision monitor sees: the lidar's newest scan and the ultrasonic sensors' newest
// ranges as points in base_link, each dropped once older than its timeout. Pure (no messages).
// Where each ultrasonic sensor sits and looks comes from the robot description (its
// `ultrasonic_<n>` frames: the sensor looks out along the frame's x axis); where the laser sits
// comes with each scan (mavi::CollisionMonitor takes it from tf_static).
#include <optional>
#include <vector>

#include "mavi/collision_monitor/collision_monitor.hpp"
#include "mavi/robot/robot_description.hpp"  // PlanarMount

namespace mavi::collision_monitor {

struct ObstacleSensorParams {
  double scan_timeout_s = 0.5;  // a lidar silent this long leaves the base blind
  double ultrasonic_timeout_s = 0.3;
  double self_margin = 0.02;  // points this far inside the footprint are the robot itself
};

class ObstacleSensors {
 public:
  // `ultrasonic_mounts`: sensor n at ultrasonic_mounts[n] (RobotDescription::numbered_mounts).
  ObstacleSensors(const ObstacleSensorParams& params, const CollisionMonitorParams& footprint,
                  std::vector<robot::PlanarMount> ultrasonic_mounts);
  // The points name their sensor by a pointer into the mounts held here: not copied, not moved.
  ObstacleSensors(const ObstacleSensors&) = delete;
  ObstacleSensors& operator=(const ObstacleSensors&) = delete;

  // A scan in the laser frame, the laser at `mount` (x, y, yaw in base_link).
  void add_scan(double t, const std::vector<float>& ranges, double angle_min,
                double angle_increment, double range_min, double range_max, double mount_x,
                double mount_y, double mount_yaw);
  // Range of ultrasonic sensor `index` (REP 117: +inf nothing in range, −inf closer than its
  // minimum): three points across its cone at that range. An index without a mount is ignored.
  void add_range(double t, std::size_t index, double range, double field_of_view, double min_range);

  std::vector<ObstaclePoint> points(double now) const;
  // Whether the lidar has reported before and is now silent past its timeout.
  bool lidar_lost(double now) const {
    return scan_time_ && now - *scan_time_ > params_.scan_timeout_s;
  }
  bool lidar_seen() const { return scan_time_.has_value(); }
  const std::vector<robot::PlanarMount>& ultrasonic_mounts() const { return mounts_; }

 private:
  ObstacleSensorParams params_;
  CollisionMonitorParams footprint_;
  std::vector<robot::PlanarMount> mounts_;
  std::optional<double> scan_time_;
  std::vector<ObstaclePoint> scan_points_;
  struct Range {
    std::optional<double> time;
    std::vector<ObstaclePoint> points;
  };
  std::vector<Range> ranges_;  // one per mount
};

// One command checked against what the sensors see at `now`: a command that moves is stopped
// while the lidar, once heard, is silent past its timeout (the base is blind where the ultrasonic
// sensors do not look); otherwise monitor_command() on the points of now. Until the first scan
// only the ultrasonic sensors count.
MonitorResult check_command(const CollisionMonitorParams& params, const ObstacleSensors& sensors,
                            const Twist2D& command, double now);

}  // namespace mavi::collision_monitor
