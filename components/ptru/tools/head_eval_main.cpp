// mavi_head_eval <trace.csv>... [--latency-ms L] [--predictor NAME] [--model FILE] [--display-ms D]
//                [--leave-one-out] [--fit OUT.yaml] [--fit-lag-ms L] [--fit-order N] [--fit-power
//                P] [--fit-ridge R]
//                [--speed-terms] [--isotropic] [--dejitter N]
//                [--unlimited] [--joint-speed W]
//                [--window-ms W] [--decay-ms T] [--accel-gain G] [--span-ms S]
//                [--camera-fov-deg F] [--pinhole] [--display-fov-deg F]
//
// The default predictor is `linear`, with the coefficients of --model (params/head_predictor.yaml).
// --fit fits them on the given traces instead and writes them; --leave-one-out evaluates each
// trace with coefficients fitted on the others only (the honest figure for traces it learnt from).
// The fit's options default to the shipped model's (LinearFitOptions in head_prediction.hpp).
// --dejitter N sets the stamps' clock window of the fit and of the other predictors (0: stamps as
// recorded, as the dataset's reference figures take them).
//
// Replays head-orientation traces through the PTRU model (joint limits, servo speed) with a
// motion-to-photon delay of L ms (head_trace.hpp has the timeline and the trace formats) and
// prints, per trace, last:
//   latency_ms=<L> raw_p50_deg=<x> raw_p95_deg=<x> predicted_p50_deg=<x> predicted_p95_deg=<x>
//   reprojected_p95_deg=<x> uncovered_p95=<0..1>
// the great-circle angle between the head's line of sight and the view shown: uncompensated, with
// the prediction, and with the prediction and the client's re-projection. The line before gives
// how often and how far the head was beyond the PTRU's range (head_trace.hpp). With several traces
// a final line `mean` averages each figure over them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "mavi/cli/cli.hpp"
#include "mavi/ptru/head_trace.hpp"

namespace {

// An option in the unit people think in (ms, deg), stored in the library's (s, rad) when given:
// the defaults stay the library's own values, bit for bit.
void add_scaled(CLI::App& app, const std::string& name, double& field, double unit,
                const mavi::cli::Interval& allowed, const std::string& description) {
  char shown[32];
  std::snprintf(shown, sizeof shown, "%g", field / unit);
  app.add_option(
         name,
         [&field, unit](const CLI::results_t& results) {
           field = *mavi::cli::parse_number<double>(results.back()) * unit;
           return true;
         },
         description)
      ->type_name("FLOAT")
      ->check(mavi::cli::number_check<double>(allowed))
      ->default_str(shown);
}

void print(const char* name, double latency_ms, const mavi::ptru::ReplayResult& r) {
  std::printf(
      "%slatency_ms=%g raw_p50_deg=%.2f raw_p95_deg=%.2f predicted_p50_deg=%.2f "
      "predicted_p95_deg=%.2f reprojected_p95_deg=%.2f uncovered_p95=%.3f\n",
      name, latency_ms, r.raw_p50, r.raw_p95, r.predicted_p50, r.predicted_p95, r.reprojected_p95,
      r.uncovered_p95);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mavi::ptru;
  using mavi::cli::Interval;
  ReplayOptions o;
  std::vector<std::string> files;
  double latency_ms = 100;
  std::string model_file = std::string(MAVI_SOURCE_DIR) + "/params/head_predictor.yaml", fit_out;
  bool leave_one_out = false;
  LinearFitOptions fit_options;
  std::optional<std::size_t> dejitter;
  o.predictor = "linear";
  constexpr double kMs = 1e-3, kDeg = M_PI / 180;
  CLI::App app(
      "Replays head-orientation traces through the PTRU model (joint limits, servo speed) with a "
      "motion-to-photon delay and prints, per trace, the great-circle angle between the head's "
      "line of sight and the view shown: uncompensated, predicted, and predicted and "
      "re-projected. The default predictor is linear, with the coefficients of --model; --fit "
      "fits them on the traces instead and writes them; --leave-one-out evaluates each trace "
      "with coefficients fitted on the others only.",
      "mavi_head_eval");
  app.add_option("traces", files, "head traces (head_trace.hpp's formats)")->required();
  mavi::cli::add_number(app, "--latency-ms", latency_ms, Interval::at_least(0),
                        "motion-to-photon delay, ms");
  app.add_option("--predictor", o.predictor, "the head-motion predictor")
      ->capture_default_str()
      ->check(CLI::IsMember(predictor_names()));
  app.add_option("--model", model_file, "the linear predictor's coefficients")
      ->capture_default_str();
  app.add_flag("--leave-one-out", leave_one_out,
               "linear: fit on the other traces for each trace (the honest figure)");
  app.add_option("--fit", fit_out, "fit the linear predictor on the traces and write it here");
  add_scaled(app, "--fit-lag-ms", fit_options.lag_s, kMs, Interval::above(0),
             "the fit's lag spacing, ms");
  mavi::cli::add_number(app, "--fit-order", fit_options.lags, Interval::closed(1, 100),
                        "the fit's number of lags");
  mavi::cli::add_number(app, "--fit-power", fit_options.tail_power, Interval::closed(1, 8),
                        "the fit minimizes the sum of |error|^this");
  mavi::cli::add_number(app, "--fit-ridge", fit_options.ridge, Interval::at_least(0),
                        "the fit's ridge, relative to the mean diagonal");
  app.add_flag("--speed-terms", fit_options.speed_terms, "the fit: add speed terms");
  app.add_flag_callback(
      "--isotropic", [&] { fit_options.per_axis = false; },
      "the fit: one coefficient set for all three axes");
  mavi::cli::add_number(app, "--dejitter", dejitter, Interval::closed(0, 64),
                        "the stamps' clock window of the fit and the other predictors, samples (0: "
                        "stamps as recorded; default 24)");
  app.add_flag_callback(
      "--unlimited",
      [&] {
        o.limits.lower = {-1e3, -1e3, -1e3};
        o.limits.upper = {1e3, 1e3, 1e3};
      },
      "a head without joint limits: the predictors alone");
  mavi::cli::add_number(app, "--joint-speed", o.joint_speed, Interval::above(0),
                        "the PTRU servos' velocity limit, rad/s");
  add_scaled(app, "--display-ms", o.display_latency, kMs, Interval::at_least(0),
             "from the client's freshest head sample to the photons, ms");
  add_scaled(app, "--window-ms", o.params.window_s, kMs, Interval::above(0),
             "damped_velocity: weight time constant, ms");
  add_scaled(app, "--decay-ms", o.params.decay_s, kMs, Interval::at_least(0),
             "damped_velocity: how long the velocity lasts, ms");
  mavi::cli::add_number(app, "--accel-gain", o.params.accel_gain, Interval::at_least(0),
                        "damped_velocity: share of the fitted acceleration extrapolated");
  add_scaled(app, "--span-ms", o.params.velocity_span_s, kMs, Interval::above(0),
             "constant_velocity: the span of the velocity estimate, ms");
  add_scaled(app, "--camera-fov-deg", o.camera_fov, kDeg, Interval::left_open(0, 360),
             "the camera's full angle, deg");
  app.add_flag_callback(
      "--pinhole", [&] { o.camera_fisheye = false; },
      "a pinhole camera with that horizontal fov (4:3), not a fisheye");
  add_scaled(app, "--display-fov-deg", o.display_fov, kDeg, Interval::open(0, 179),
             "one eye's horizontal view, deg");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  if (dejitter) fit_options.dejitter_samples = o.params.dejitter_samples = *dejitter;
  o.latency = latency_ms / 1000;
  std::vector<HeadTrace> traces;
  try {
    for (const std::string& f : files) traces.push_back(load_head_trace(f));
  } catch (const std::exception& e) {
    std::cerr << "mavi_head_eval: " << e.what() << "\n";
    return 1;
  }
  auto fit = [&](std::size_t skip) {
    std::vector<HeadTrace> train;
    for (std::size_t i = 0; i < traces.size(); ++i) {
      if (i != skip) train.push_back(traces[i]);
    }
    return fit_linear_predictor(train, fit_options);
  };
  ReplayResult mean;
  try {
    if (!fit_out.empty()) {
      std::string comment =
          "# The linear head predictor (head_prediction.hpp), fitted by `mavi_head_eval --fit` "
          "on:\n";
      for (const std::string& f : files)
        comment += "#   " + f.substr(f.find_last_of('/') + 1) + "\n";
      char how[200];
      std::snprintf(how, sizeof how,
                    "# with %zu lags of %g ms, %s, the L%g norm of the view's error, ridge %g, "
                    "clock window %zu.\n",
                    fit_options.lags, fit_options.lag_s * 1000,
                    fit_options.per_axis ? "per axis" : "isotropic", fit_options.tail_power,
                    fit_options.ridge, fit_options.dejitter_samples);
      comment += how;
      save_linear_predictor(fit(traces.size()), fit_out, comment);
      std::printf("wrote %s from %zu traces\n", fit_out.c_str(), traces.size());
      return 0;
    }
    if (o.predictor == "linear" && !leave_one_out) {
      try {
        o.params.linear = load_linear_predictor(model_file);
      } catch (const std::exception& e) {
        std::cerr << "mavi_head_eval: " << e.what() << "\n";
        return 1;
      }
    }
    for (std::size_t i = 0; i < traces.size(); ++i) {
      if (o.predictor == "linear" && leave_one_out) o.params.linear = fit(i);
      const ReplayResult r = replay(traces[i], o);
      std::printf(
          "trace=%s samples=%zu predictor=%s%s out_of_range_share=%.3f out_of_range_p95_deg=%.2f "
          "horizon_mean_ms=%.1f\n",
          files[i].c_str(), r.samples, o.predictor.c_str(),
          leave_one_out && o.predictor == "linear" ? " (fitted on the other traces)" : "",
          r.out_of_range_share, r.out_of_range_p95, r.horizon_mean_ms);
      print("", latency_ms, r);
      const double n = static_cast<double>(traces.size());
      mean.raw_p50 += r.raw_p50 / n;
      mean.raw_p95 += r.raw_p95 / n;
      mean.predicted_p50 += r.predicted_p50 / n;
      mean.predicted_p95 += r.predicted_p95 / n;
      mean.reprojected_p95 += r.reprojected_p95 / n;
      mean.uncovered_p95 += r.uncovered_p95 / n;
    }

  } catch (const std::exception& e) {  // too little data to fit, an unwritable file, a bad model
    std::cerr << "mavi_head_eval: " << e.what() << "\n";
    return 1;
  }
  if (traces.size() > 1) print("mean ", latency_ms, mean);
  return 0;
}
