#pragma once
// Grid-based SLAM with a Rao-Blackwellized particle filter and the improved proposal:
// Grisetti, Stachniss, Burgard, "Improved techniques for grid mapping with Rao-Blackwellized
// particle filters", IEEE T-RO 23(1), 2007 (Gmapping).
//
// The motion input is the laser odometry (laser_odometry.hpp): the wheel odometry corrected by
// matching every scan to a local map of the scans before it.
//
// Each particle is a trajectory and the map built along it. At an update (after the robot moved
// `linear_update` or turned `angular_update` since the last one) every particle
//   1. predicts its pose from the (laser) odometry since its last update;
//   2. matches the scan to its own map from there (scan_matcher.hpp) to find the likelihood's mode;
//   3. samples the likelihood times the motion model on a 3 × 3 × 3 grid around that mode
//      (§III-B: τ(xⱼ) = p(z | m, xⱼ)·p(xⱼ | x', u)), fits a Gaussian to it (eqs. 13–14) and draws
//      its new pose from the Gaussian; its weight is multiplied by η = Σ τ(xⱼ)·ΔV (eq. 16: the
//      integral of the proposal's target, the grid cell volume ΔV making it an integral so that
//      particles with different sample spacings compare);
//   4. adds the scan to its map (copy-on-write tiles, tiled_map.hpp).
// The filter resamples (systematic, low variance) when N_eff = 1 / Σ w̃ᵢ² falls below
// `resample_threshold`·N (§IV). Between updates every particle follows the odometry, so that
// every scan gets a pose. Particles are updated on `threads` threads; each particle's random
// numbers are seeded from (seed, update, particle), so a run repeats for a given seed whatever the
// thread count.
//
// The observation likelihood is p(z | m, x) ∝ exp(−Σᵢ (1 − M(Sᵢ(x)))² / (2 σ²·g)): the matcher's
// cost, with σ the spread of an end point's occupancy and g > 1 discounting the beams'
// correlation (Gmapping's "gain").
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/laser_odometry.hpp"
#include "mavi/mapping/laser_scan.hpp"
#include "mavi/mapping/occupancy_grid.hpp"
#include "mavi/mapping/scan_matcher.hpp"
#include "mavi/mapping/tiled_map.hpp"

namespace mavi::mapping {

struct SlamParams {
  double resolution = 0.05;  // m per cell
  int particles = 30;
  double linear_update = 0.2;   // m travelled between updates
  double angular_update = 0.2;  // rad turned between updates
  double min_range = 0.05;      // m; shorter readings are dropped
  double usable_range = 15.0;   // m; longer readings only clear space up to here
  // A beam without a return (+inf, or at max_range) clears up to usable_range or the sensor's
  // max_range, the shorter. Off by default: a real lidar also misses dark and shiny surfaces.
  // On in the simulator (slam_sim.yaml), whose lidar misses nothing within its range.
  bool clear_on_no_return = false;
  double likelihood_sigma = 0.5;  // σ of an end point's (1 − occupancy)
  double likelihood_gain = 1.0;   // g (1: measured best on Intel, 0.023 m against 0.029 m with 3)
  // Odometry noise (standard deviations), as Gmapping's srr, srt, str, stt: translation per
  // metre and per radian, rotation per metre and per radian of the motion since the last update.
  double srr = 0.1, srt = 0.1, str = 0.1, stt = 0.2;
  double min_translation_sigma = 0.01, min_rotation_sigma = 0.01;  // m, rad
  double resample_threshold = 0.5;                                 // of N
  double occupied_above = 0.25;  // hits / visits over which a cell shows occupied
  bool prior_in_match =
      false;  // the matcher looks for the mode of likelihood × motion model
              // (off: the mode of the likelihood alone, 0.023 m against 0.024 m on Intel)
  // Added to every range for matching only (m). A map drawn with solid cells (a floor plan, the
  // simulator's world, map_server files made from them) has its surfaces on the cells' edges; a
  // laser's hits, and a SLAM map made from them, put them at the centres of the cells hit, where
  // the matcher (1 − occupancy) pulls every end point. Localizing in the former, each end point is
  // then pulled half a cell into its wall, and the pose with them wherever the walls it sees
  // are not balanced by opposite ones: 2–3 cm along the flat's corridor. Half a cell
  // (localization.yaml) puts the end points where such a map has its surfaces' centres.
  double match_range_offset = 0.0;
  int max_match_points = 360;  // points used for matching (every k-th beam beyond that)
  MatcherParams matcher;
  LaserOdometryParams odometry;  // the motion input; odometry.enabled = false: wheel odometry alone

  BeamLimits beam_limits() const { return {min_range, usable_range, clear_on_no_return}; }

  // Throws std::invalid_argument naming the first parameter out of range.
  void validate() const;
};

struct PoseEstimate {
  Pose2D pose;                 // robot in the map frame (the best particle's)
  Eigen::Matrix3d covariance;  // x, y, θ: the particles' weighted spread and the proposal's
  bool updated = false;        // this scan was an update (matched and added to the maps)
};

struct SlamStats {
  std::size_t scans = 0, updates = 0, resamples = 0, rejected_matches = 0;
  std::size_t odometry_corrected = 0, odometry_rejected = 0;  // scans, see LaserOdometry
  double neff = 0;  // after the last update, as a share of N
};

class RbpfSlam {
 public:
  RbpfSlam(const SlamParams& params, std::uint64_t seed, int threads = 1);
  ~RbpfSlam();
  RbpfSlam(const RbpfSlam&) = delete;
  RbpfSlam& operator=(const RbpfSlam&) = delete;

  // Localization only: the map is fixed to `map` (cells occupied, free, unknown) and the particles
  // start around `initial` with the given standard deviations (m, m, rad).
  void localize_in(const OccupancyGrid& map, const Pose2D& initial,
                   const Eigen::Vector3d& initial_std);
  bool localizing() const { return fixed_map_; }

  // The first scan starts the map at `initial` (default: the map frame's origin).
  void set_initial_pose(const Pose2D& initial) { initial_pose_ = initial; }

  // Throws std::invalid_argument for a scan that cannot be used (no beams, NaN pose, bad angles);
  // the filter is unchanged then.
  PoseEstimate add_scan(const ScanInput& scan);

  // One pose per scan so far, the best particle's; between two updates the correction found at
  // the second is spread over the scans before it in proportion to the motion (the particle's
  // own poses there are odometry from the first).
  std::vector<Pose2D> trajectory() const;
  OccupancyGrid map() const;  // the best particle's
  const TiledMap& best_map() const;
  const SlamStats& stats() const { return stats_; }
  const SlamParams& params() const { return params_; }

 private:
  struct Node;
  struct Particle;
  // Returns whether the match was rejected (the proposal then sampled around the prediction).
  bool update_particle(Particle& p, std::size_t index, const std::vector<ScanPoint>& points,
                       const Eigen::Matrix3d& motion_information) const;
  void resample();
  std::size_t best_index() const;
  Eigen::Matrix3d covariance() const;

  SlamParams params_;
  std::uint64_t seed_;
  std::vector<Particle> particles_;
  std::unique_ptr<class ParallelFor> pool_;
  bool started_ = false, fixed_map_ = false;
  Pose2D initial_pose_;
  LaserOdometry odometry_;
  Pose2D update_odom_;                 // the laser odometry at the last update
  double travelled_ = 0, turned_ = 0;  // since the last update
  SlamStats stats_;
};

}  // namespace mavi::mapping
