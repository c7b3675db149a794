#pragma once
// A reader for CARMEN logs (.clf), the format of the Freiburg SLAM benchmark logs
// (/work/shared/data/slam/README.md describes the lines). Only what the SLAM needs is kept: the
// laser scans with the odometry pose each one carries. The separate ODOM lines are counted but
// not kept: their stamps interleave with the lasers' and the SLAM would have to interpolate,
// while the odometry inside a laser line is the robot's pose at that very scan.
//
// Lines understood:
//   FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_ts host logger_ts
//   ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r_1..r_n
//               m rem_1..rem_m laser_x laser_y laser_theta robot_x robot_y robot_theta
//               tv rv forward_safety side_safety turn_axis ipc_ts host logger_ts
//   ODOM x y theta tv rv accel ipc_ts host logger_ts                 (validated and counted)
//   PARAM name value [ipc_ts] host logger_ts                         (kept in `params`)
// Everything else (comments, blank lines, SYNC, RLASER, TRUEPOS, RAWLASER*, NMEA*, types this
// reader has never heard of) is skipped and counted: a log with an extra sensor must still load.
// A malformed line of the four kinds above is an error, "name:LINE: what", since a scan with
// shifted fields would silently feed wrong poses to the SLAM.
#include <cstddef>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "mavi/geometry/pose2d.hpp"

namespace mavi::mapping {

// Readings at or above this mean "no return" when the log does not say the laser's maximum.
// The SICK LMS of these logs has a nominal 80 m range and writes its error codes just above it
// (81.83 m = 0x1FF7 cm, 81.91 m = 0x1FFF cm); no real return in either benchmark log exceeds
// 43 m, so 80 m separates the two with room on both sides.
inline constexpr double kDefaultMaxRange = 80.0;

struct LaserReading {
  // The IPC timestamp (ipc_ts), not logger_ts: the .relations files use it. Checked on both
  // logs: every relation stamp of intel.relations is an ipc_ts of an Intel FLASER line
  // verbatim, and every one of mit-csail.relations is a CSAIL FLASER ipc_ts rounded to 10 µs;
  // logger_ts in both logs counts seconds from the start of logging and matches none.
  double stamp = 0;
  std::size_t line = 0;  // 1-based line number in the file
  // Beam i points at angle_min + i * angle_increment (rad, laser frame, counter-clockwise).
  double angle_min = 0, angle_increment = 0;
  // Readings >= max_range, <= 0 or not finite mean "no return".
  double max_range = 0;
  std::vector<float> ranges;
  Pose2D laser_offset;  // the laser's pose in the robot frame
  Pose2D odom;          // the robot's odometry pose at this reading
};

struct CarmenLog {
  std::vector<LaserReading> scans;  // in file order: Intel's stamps step back, never sorted
  std::size_t odom_lines = 0;
  std::size_t skipped_lines = 0;              // comments, blank lines and messages not read
  std::map<std::string, std::string> params;  // PARAM name → value (the last one written wins)
  // FLASER scans whose laser offset (from the line's two poses) disagrees with the PARAM
  // robot_frontlaser_offset (the laser's distance ahead of the robot's centre) by more than
  // 1 mm or 1e-4 rad. The line's poses are kept, being what the robot itself computed per scan;
  // a count above zero says the log's configuration and its data tell different stories.
  std::size_t offset_mismatches = 0;
};

// Throws std::runtime_error "path: cannot open" or "path:LINE: what" for a malformed line.
CarmenLog read_carmen_log(const std::string& path);
// The same for a stream; `name` stands for the path in the error messages.
CarmenLog parse_carmen_log(std::istream& in, const std::string& name);

}  // namespace mavi::mapping
