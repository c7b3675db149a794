#pragma once
// The relative-motion metric of Kümmerle et al., "On measuring the accuracy of SLAM
// algorithms" (Autonomous Robots 27(4), 2009): a trajectory is judged by the motions it gives
// between pairs of its poses, against reference motions δ* from a human-checked alignment of
// the scans, so no global ground truth is needed and a local error is not counted again in
// every pose after it.
//
// The relations of the benchmark logs relate laser timestamps (CARMEN ipc_ts): Intel's are
// ipc_ts verbatim, CSAIL's are ipc_ts rounded to 10 µs (all within 5 µs of one). The nearest
// stamp is taken, not the first within the tolerance: Intel logs bursts of scans about 1 ms
// apart (1479 pairs of its stamps are closer than 1 ms), which still match exactly.
//
// Both benchmark logs have the laser at the robot's centre (every FLASER line's laser pose
// equals its odometry pose, and Intel's robot_frontlaser_offset is 0), so robot-frame and
// laser-frame trajectories score the same on them. The relations come from aligned scans, so
// with a real offset they are motions of the laser.
#include <cstddef>
#include <string>
#include <vector>

#include "mavi/geometry/pose2d.hpp"

namespace mavi::mapping {

// delta: the pose at t2 in the frame of the pose at t1.
struct Relation {
  double t1 = 0, t2 = 0;
  Pose2D delta;
};

// Lines "t1 t2 x y z roll pitch yaw"; blank lines and '#' comments are skipped. z, roll and
// pitch must be 0 (this is a planar metric: a 3-D relation would be scored wrongly, not
// approximately). Throws std::runtime_error "path:LINE: what" for a malformed line.
std::vector<Relation> read_relations(const std::string& path);

struct StampedPose {
  double stamp = 0;
  Pose2D pose;
};

// Mean and standard deviation over the used relations of |e_t| (m) and |e_θ| (deg). The std
// is the sample one (divide by N − 1), the convention that reproduces the published raw-odometry
// figures: on CSAIL it gives 5.29447 m and 8.24457°, whose rounding in steps (5.2945, 5.295;
// 8.2446, 8.245) is the published 5.30 and 8.25, where the population std's 5.29221 m and
// 8.24106° cannot round to them; on Intel both give the published 14.35 m and 53.8°.
// With one relation used the std is 0; with none, all four are NaN.
struct RelationError {
  double trans_mean_m = 0, trans_std_m = 0, rot_mean_deg = 0, rot_std_deg = 0;
  std::size_t used = 0, unmatched = 0;
};

// For each relation: e = δ*⁻¹ ⊕ δ with δ = x_i⁻¹ ⊕ x_j, x_i and x_j the trajectory poses whose
// stamps are nearest t1 and t2. A relation either of whose stamps has no trajectory stamp within
// `tolerance` seconds is counted in `unmatched` and not used. The trajectory may be in any
// order (Intel's stamps step back); among equal stamps the first in the trajectory is taken.
// Throws std::runtime_error for a negative or NaN tolerance, or a trajectory stamp or pose
// that is not finite.
RelationError relation_error(const std::vector<StampedPose>& trajectory,
                             const std::vector<Relation>& relations, double tolerance = 1e-3);

}  // namespace mavi::mapping
