#pragma once
// Head-orientation traces: loading, and replaying them through the PTRU with a delay (pure).
//
// Formats, told apart by the column count of the first data line (lines starting with '#' are
// comments, blank lines are skipped):
//   5 columns  `t, qw, qx, qy, qz` — ours: seconds, a unit quaternion in the ROS frame (x the line
//              of sight, z up).
//   8 columns  `t, qx, qy, qz, qw, vx, vy, vz` — the recorded traces of ../shared/data/head/
//              (Unity: +z forward; their view vector is R(q)·(0, 0, 1) with y negated, so in the
//              quaternion's own frame y points down). The orientation is turned into the ROS frame
//              by q = P · q_unity · P⁻¹ with P taking z to x, −y to z and x to −y (P = (0.5, −0.5,
//              0.5, −0.5)): the line of sight becomes x, up z, and the line of sight in the ROS
//              frame is (vz, −vx, vy) of the file's view vector — checked against it on load.
// Throws std::runtime_error naming the file and line for a malformed line, a NaN, a time that
// does not increase, or a quaternion far from unit length.
#include <string>
#include <vector>

#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/head_prediction.hpp"

namespace mavi::ptru {

using HeadTrace = std::vector<TraceSample>;

HeadTrace load_head_trace(const std::string& path);
// The orientation at t, by slerp between the samples around it (clamped to the trace's ends).
Eigen::Quaterniond orientation_at(const HeadTrace& trace, double t);

// The replay. Timeline: the head's sample taken at t reaches the robot at t + latency/2; the
// robot commands the PTRU at 100 Hz with the orientation predicted for when its picture will be
// shown (latency/2 later); the PTRU's joints follow within their limits and speed; the picture
// captured at t reaches the display at t + latency/2. Re-projection, on the client, rotates that
// picture from the orientation it was captured at to where the client expects the head at
// display, predicting over `display_latency` from its freshest sample; it can only show what the
// camera saw, so the share of the display's field of view left without picture is measured too.
struct ReplayOptions {
  double latency = 0.1;            // s, motion to photon without compensation
  double display_latency = 0.016;  // s, from the client's freshest head sample to the photons
  std::string predictor = "damped_velocity";
  PredictorParams params;
  PtruLimits limits;
  double joint_speed = 5.0;                 // rad/s, the PTRU servos' velocity limit
  double camera_fov = 185.0 * M_PI / 180;   // full angle; a fisheye sees a cone of half that
  bool camera_fisheye = true;               // else a pinhole with that horizontal fov, 4:3
  double display_fov = 100.0 * M_PI / 180;  // full horizontal angle of one eye's view, square
  double warm_up = 1.0;                     // s of the trace before errors count
};

// Every error is the great-circle angle between the head's line of sight and the view shown. A user
// looking beyond the PTRU's range (behind the robot: the base must turn for that) adds an error no
// delay compensation can remove; how often and how far is reported on its own, and `--unlimited`
// replays with a head without joint limits to measure the delay compensation alone.
struct ReplayResult {
  double raw_p50 = 0, raw_p95 = 0;              // deg: the PTRU following the delayed head
  double predicted_p50 = 0, predicted_p95 = 0;  // deg: the PTRU following the prediction
  double out_of_range_share = 0;  // of the samples, the head beyond the PTRU's reach (> 0.5°)
  double out_of_range_p95 = 0;    // deg, of the range's own error over all samples
  double reprojected_p95 = 0;     // deg: after the client's re-projection
  double uncovered_p95 = 0;       // share of the display's view without picture
  std::size_t samples = 0;
  // ms, the mean time from the newest head sample the robot had to the picture's display: the
  // latency plus the sample's age when the robot used it (up to a frame of the HMD and a tick of
  // the 100 Hz loop). The dataset's reference horizons are this time.
  double horizon_mean_ms = 0;
};

ReplayResult replay(const HeadTrace& trace, const ReplayOptions& options);

// The share of a display view (square, `display_fov` wide, looking along `view`) that a camera
// looking along `camera` does not see.
double uncovered_share(const Eigen::Quaterniond& view, const Eigen::Quaterniond& camera,
                       const ReplayOptions& options);

}  // namespace mavi::ptru
