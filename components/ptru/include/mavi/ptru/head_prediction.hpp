#pragma once
// Where the user's head will be: predictors of the HMD's orientation at t + horizon (pure maths).
//
// The robot sees the head through a delay, and its camera's picture reaches the user through
// another; pointing the cameras where the head will be when the picture is shown hides both
// (after Aykut et al., "Delay compensation for actuated stereoscopic 360 degree telepresence
// systems with probabilistic head motion prediction", WACV 2018, and their earlier work on MAVI).
// Every predictor works on SO(3), in the tangent space at the newest sample: the samples become
// rotation vectors r_i = log(q_i · q_last⁻¹), so no Euler angle and no gimbal lock is involved.
//   hold                 the newest sample (no compensation).
//   constant_velocity    ω from the newest sample and the one `velocity_span_s` before it
//                        (33 ms: the reference of ../shared/data/head/README.md);
//                        q(t + h) = exp(ω h) · q_last.
//   damped_velocity      ours: ω from a weighted least-squares line through the window's r_i
//                        (exponential weights with time constant `window_s`), then extrapolated as
//                        a velocity that decays with time constant `decay_s`:
//                        r(h) = ω τ (1 − e^{−h/τ}). Heads accelerate and stop in saccade-like
//                        turns; a velocity held for the whole horizon overshoots every stop, a
//                        decaying one hedges. `accel_gain` adds that share of a fitted
//                        acceleration.
//   linear               ours, the default: a linear predictor learnt from recorded heads. The
//                        history is resampled every `lag_s` (slerp between the samples) into
//                        r_1 … r_N, where the head was 1 … N lags ago seen from the newest sample;
//                        the prediction is r(h) = Σ c_i(h) r_i, one set of coefficients per horizon
//                        on a grid, interpolated between. With `per_axis` the vectors are taken in
//                        the heading frame (turned about the vertical to the newest line of sight's
//                        heading) and each axis has its own set: heads turn differently about the
//                        vertical than up and down or about the line of sight (on the recorded
//                        traces this is 6 % better than one set for all axes).
//                        fit_linear_predictor() finds them by least absolute deviations (IRLS) over
//                        traces.
// Every predictor first takes the jitter out of the samples' stamps (dejittered_stamp below).
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "mavi/ptru/rotation.hpp"

namespace mavi::ptru {

// One orientation of a head at a time (a trace is a vector of them, in time order).
struct TraceSample {
  double t;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

// An HMD samples at its frame rate, but the stamps carry the jitter of when the client read them:
// the recorded traces have 1 ms steps, 15–19 ms apart at 60 Hz, so a velocity from two stamps
// 17 ms apart is off by a few per cent. While the last `window` stamps come at an even rate (every
// interval within 30 % of their median), the newest is replaced by the newest point of the
// least-squares line of stamp against sample count through them: a clock estimate. Otherwise (a
// dropped frame, a pause, too few samples) it stays as it is. `stamps` are in time order, newest
// last; window < 2 turns it off.
double dejittered_stamp(const std::deque<double>& stamps, std::size_t window);
// The same, causally, over a whole trace (each sample from its own and the earlier stamps).
std::vector<TraceSample> dejittered(const std::vector<TraceSample>& trace, std::size_t window);

// The learnt linear predictor's parameters (params/head_predictor.yaml).
struct LinearPredictorModel {
  double lag_s = 0.01;
  std::size_t order = 10;            // lags
  std::size_t dejitter_samples = 0;  // the stamps' clock window it was fitted with
  bool speed_terms = false;          // also |ω| r_i (see head_prediction.cpp)
  bool per_axis = false;             // one set per axis of the heading frame (see above)
  std::vector<double> horizons_s;    // increasing
  std::vector<std::vector<double>> coefficients;  // [horizon][lag]
};

struct PredictorParams {
  std::size_t dejitter_samples = 24;  // every predictor but linear, which has its fit's
  double velocity_span_s = 0.033;     // constant_velocity
  double window_s = 0.05;             // damped_velocity: weight time constant of the fit
  double decay_s = 0.12;              // damped_velocity: how long the velocity lasts
  double accel_gain = 0.0;      // damped_velocity: share of the fitted acceleration extrapolated
  LinearPredictorModel linear;  // linear
};

class HeadPredictor {
 public:
  virtual ~HeadPredictor() = default;
  // Samples must come in time order; a sample with NaN, or a little earlier than the newest (a late
  // duplicate), is ignored and counted. One from more than 0.5 s back (the HMD's clock restarted)
  // or after a gap longer than the history starts the history again.
  void add(double t, const Eigen::Quaterniond& q);
  // The orientation at `t_last + horizon`; the identity before any sample was added.
  Eigen::Quaterniond predict(double horizon) const;
  bool empty() const { return samples_.empty(); }
  // The newest sample's stamp as received (horizons count from it).
  double last_time() const { return stamps_.empty() ? 0.0 : stamps_.back(); }
  std::uint64_t rejected() const { return rejected_; }
  virtual std::string name() const = 0;

 protected:
  struct Sample {
    double t;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  };
  // The rotation vector to apply to the newest sample for `horizon`.
  virtual Vec3 extrapolate(double horizon) const = 0;
  double keep_s_ = 0.5;  // history kept
  std::size_t dejitter_samples_ = 0;
  std::deque<Sample>
      samples_;  // stamps de-jittered; the extrapolation counts from the newest of them

 private:
  std::deque<double> stamps_;  // as received, the newest few, for the clock estimate
  std::uint64_t rejected_ = 0;
};

// "hold", "constant_velocity", "damped_velocity", "linear" (which needs params.linear to hold
// coefficients); nullptr for an unknown name.
std::unique_ptr<HeadPredictor> make_predictor(const std::string& name,
                                              const PredictorParams& params = {});
const std::vector<std::string>& predictor_names();

// How fit_linear_predictor() fits. The defaults are the shipped model's
// (params/head_predictor.yaml).
struct LinearFitOptions {
  double lag_s = 0.008;
  std::size_t lags = 12;
  std::vector<double> horizons_s = default_horizons();  // the grid, increasing
  bool speed_terms = false;
  bool per_axis = true;
  // Ridge on the normal equations, relative to their mean diagonal. The lags of a smooth motion
  // are nearly collinear; more than this (1e-5 and up) damps what they tell apart.
  double ridge = 1e-7;
  // The fit minimizes Σ |e|^p of the view's error. p = 1 (least absolute deviations) lowers the
  // p95 below least squares' (p = 2), whose coefficients are pulled by the few largest errors:
  // the onsets of fast turns, which no predictor of the past sees coming.
  double tail_power = 1.0;
  std::size_t dejitter_samples = 24;  // 0.4 s at 60 Hz (12–48 do as well on the recorded traces)
  static std::vector<double> default_horizons();  // every 10 ms up to 400 ms
};
// The linear predictor's coefficients for every horizon of the grid, over every sample of every
// trace (after the first lags × lag_s seconds) that has a future `horizon` ahead in the trace.
LinearPredictorModel fit_linear_predictor(const std::vector<std::vector<TraceSample>>& traces,
                                          const LinearFitOptions& options = {});
// params/head_predictor.yaml: {lag_s, order, dejitter_samples, speed_terms, per_axis, horizons_s:
// [...], coefficients: [[...], ...]} (dejitter_samples, speed_terms and per_axis may be left out:
// 0, false, false). Throws std::runtime_error naming the file for a missing key or inconsistent
// sizes.
LinearPredictorModel load_linear_predictor(const std::string& path);
void save_linear_predictor(const LinearPredictorModel& model, const std::string& path,
                           const std::string& comment);

}  // namespace mavi::ptru
