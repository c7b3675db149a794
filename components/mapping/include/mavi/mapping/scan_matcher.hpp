#pragma once
// Scan-to-map matching by Gauss-Newton on the interpolated occupancy, coarse to fine.
//
// Kohlbrecher et al., "A flexible and scalable SLAM system with full 3D motion estimation"
// (Hector SLAM, SSRR 2011): the pose ξ = (x, y, θ) minimizes Σᵢ (1 − M(Sᵢ(ξ)))², where Sᵢ(ξ) is
// scan point i in the world and M the map's occupancy interpolated bilinearly between cell
// centres, which makes the cost smooth and the pose sub-cell accurate. With r = 1 − M(S(ξ)),
// ∂r/∂ξ = −∇M(S) · ∂S/∂ξ, ∂S/∂ξ = [1 0 −sinθ·pₓ − cosθ·p_y; 0 1 cosθ·pₓ − sinθ·p_y], and the
// step solves (JᵀJ + λ·diag(JᵀJ)) Δξ = −Jᵀr (Levenberg-Marquardt, a step kept only when it lowers
// the cost). Levels 2 and 1 of the map (4 × 4 and 2 × 2 cells maxed) widen the basin from one
// cell to four before level 0 refines.
#include <Eigen/Core>
#include <vector>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/mapping/tiled_map.hpp"

namespace mavi::mapping {

struct ScanPoint {
  double x, y;  // m, in the robot frame
};

struct MatcherParams {
  int iterations_per_level[kLevels] = {8, 4, 4};  // level 0, 1, 2
  double min_step = 1e-4;                         // m or rad: smaller steps end a level
};

struct MatchResult {
  Pose2D pose;
  double cost = 0;      // Σ r² at level 0 (the prior's term not included)
  Eigen::Matrix3d jtj;  // JᵀJ of the scan's residuals at level 0 at the pose (no prior)
  int points = 0;
};

// A Gaussian prior on the pose (the motion model's prediction): with it the matcher minimizes
// Σ r² + weight·eᵀ·information·e, e = (x − mean, y − mean, θ − mean), which is −2·weight·log of
// likelihood × prior when the likelihood is exp(−Σ r² / (2·weight)).
struct MatchPrior {
  Pose2D mean;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // in world axes
  double weight = 1;
};

MatchResult match_scan(const TiledMap& map, const std::vector<ScanPoint>& points,
                       const Pose2D& guess, const MatcherParams& params = {},
                       const MatchPrior* prior = nullptr);

// Σ r² at level 0 for the points at a pose (the score the proposal samples).
double scan_cost(const TiledMap& map, const std::vector<ScanPoint>& points, const Pose2D& pose);

}  // namespace mavi::mapping
