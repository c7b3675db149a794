#pragma once
// What the collision monitor sees: the lidar's newest scan and the ultrasonic sensors' newest
// ranges as points in base_link, each dropped once older than its timeout. Pure (no messages).
// Where each ultrasonic sensor sits and looks comes from the robot description (its
// `ultrasonic_<n>` frames: the sensor looks out along the frame's x axis); where the laser sits
// comes with each scan (mavi::CollisionMonitor takes it from tf_static).
#include <optional>
#include <string>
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

  // A scan that came but cannot be placed in base_link (no mount known for its frame, or one
  // refused): the lidar is heard, and sees nothing. `why` says what is missing, for the reason.
  void add_unplaced_scan(double t, const std::string& frame, const std::string& why);

  std::vector<ObstaclePoint> points(double now) const;
  // Whether the lidar has been heard (a scan, placed or not) and no scan was placed for more than
  // its timeout: silent, or speaking in a frame that cannot be placed, it leaves the base blind
  // all the same. A lidar never heard is not lost: until then only the ultrasonic sensors count.
  bool lidar_lost(double now) const;
  // Why the command stops, when lidar_lost(now): the frame that cannot be placed while such scans
  // keep coming, otherwise the silence.
  std::string lidar_lost_reason(double now) const;
  bool lidar_seen() const { return scan_time_.has_value(); }  // a scan was placed
  const std::vector<robot::PlanarMount>& ultrasonic_mounts() const { return mounts_; }

 private:
  ObstacleSensorParams params_;
  CollisionMonitorParams footprint_;
  std::vector<robot::PlanarMount> mounts_;
  std::optional<double> scan_time_;  // of the newest placed scan
  // Scans that could not be placed: the first (the lidar heard, before any placed one) and the
  // newest, with its frame and why.
  std::optional<double> first_unplaced_time_, unplaced_time_;
  std::string unplaced_frame_, unplaced_why_;
  std::vector<ObstaclePoint> scan_points_;
  struct Range {
    std::optional<double> time;
    std::vector<ObstaclePoint> points;
  };
  std::vector<Range> ranges_;  // one per mount
};

// One command checked against what the sensors see at `now`: a command that moves is stopped
// while the lidar, once heard, has placed no scan for its timeout (the base is blind where the
// ultrasonic sensors do not look); otherwise monitor_command() on the points of now. Until the
// first scan only the ultrasonic sensors count.
MonitorResult check_command(const CollisionMonitorParams& params, const ObstacleSensors& sensors,
                            const Twist2D& command, double now);

// Params whose footprint is the robot description's (its one owner), the rest at their defaults.
// No footprint (base_link has no collision box) is std::invalid_argument naming `urdf_file`:
// distances to an invented footprint would look right and be wrong.
CollisionMonitorParams footprint_params(const robot::Footprint& footprint,
                                        const std::string& urdf_file);

}  // namespace mavi::collision_monitor
