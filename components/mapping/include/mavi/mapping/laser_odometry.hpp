#pragma once
// Laser odometry: the wheel odometry corrected by matching every scan to a local map of the scans
// just before it; the particle filter's motion input. In the spirit of Cartographer's local SLAM
// (Hess, Kohler, Rapp, Andor, "Real-time loop closure in 2D LIDAR SLAM", ICRA 2016, §IV), with
// the wheel odometry kept wherever the scan does not clearly improve on it.
//
// Why: wheel odometry that is off by more than the matcher's basin between two updates puts every
// particle where its matcher cannot recover. The MIT CSAIL log's odometry does that in its fast
// turns: it stands still for a few scans and then jumps to catch up, and now and then one step
// carries 0.3–0.5 rad that the robot did not turn. So each scan is matched (scan_matcher.hpp)
// from two guesses, and the better match is taken when it lowers the scan's cost by `min_gain`
// against the odometry's own prediction:
//   - the odometry's prediction, counted from the last scan at which the odometry had moved, so
//     that after a stall its jump brings the robot to where it is, not beyond;
//   - constant velocity: the last corrected step, scaled to this scan's interval.
// A good odometry (Intel's) is smoother from scan to scan than a match to a few-scan submap, which
// is why the match must clearly win: always taking it cost Intel 0.03 m.
//
// The local map is not a particle's map: a particle's map changes at a loop closure, and the
// correction found there belongs to that particle alone. It is two overlapping submaps in the
// odometry frame: every inserted scan goes into both, the scan is matched to the older (fuller)
// one, and when the newer has `submap_scans / 2` scans it replaces the older and a new one starts.
// A scan is inserted once the robot moved `insert_linear` or turned `insert_angular` since the
// last insertion, so that a standing robot does not fill the submap with one view.
#include <cstddef>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/laser_scan.hpp"
#include "mavi/mapping/scan_matcher.hpp"
#include "mavi/mapping/tiled_map.hpp"

namespace mavi::mapping {

struct LaserOdometryParams {
  bool enabled = true;           // off: the wheel odometry as it is
  int submap_scans = 40;         // scans in a full submap
  double insert_linear = 0.05;   // m
  double insert_angular = 0.05;  // rad
  double min_gain = 0.1;         // share of the scan's cost the match must save

  void validate() const;  // throws std::invalid_argument naming the parameter
};

class LaserOdometry {
 public:
  LaserOdometry(const LaserOdometryParams& params, const MatcherParams& matcher, double resolution,
                const BeamLimits& limits);

  // The robot's pose in the corrected odometry frame at this scan, given the scan's points
  // (scan_points). The first scan starts the frame at its odometry pose. A scan with fewer than 10
  // points, or whose match ran off (further than 0.3 m or 0.25 rad from both guesses), keeps the
  // odometry's prediction (counted in rejected()).
  Pose2D add(const ScanInput& scan, const std::vector<ScanPoint>& points);

  const Pose2D& pose() const { return pose_; }
  std::size_t rejected() const { return rejected_; }
  std::size_t corrected() const { return corrected_; }  // scans whose match replaced the odometry

 private:
  void insert(const ScanInput& scan);

  LaserOdometryParams params_;
  MatcherParams matcher_;
  double resolution_;
  BeamLimits limits_;
  bool started_ = false;
  Pose2D pose_, last_inserted_;
  Pose2D last_odom_;                  // the wheel odometry at the last scan
  Pose2D anchor_pose_, anchor_odom_;  // at the last scan whose odometry had moved: corrected, raw
  Pose2D last_step_;                  // the last corrected step, over last_dt_ seconds
  double last_stamp_ = 0, last_dt_ = 0;
  TiledMap older_, newer_;
  int newer_count_ = 0;
  std::size_t rejected_ = 0, corrected_ = 0;
};

}  // namespace mavi::mapping
