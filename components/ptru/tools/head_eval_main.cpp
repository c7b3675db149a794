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
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "mavi/ptru/head_trace.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "mavi_head_eval: " << why
            << "\nusage: mavi_head_eval <trace.csv>... [--latency-ms L] [--predictor "
               "hold|constant_velocity|damped_velocity|linear]"
               " [--model FILE] [--leave-one-out] [--fit OUT.yaml] [--fit-lag-ms L] [--fit-order "
               "N] [--fit-power P] [--fit-ridge R]"
               " [--speed-terms] [--isotropic] [--dejitter N] [--unlimited] [--joint-speed W] "
               "[--display-ms D] [--window-ms W]"
               " [--decay-ms T] [--accel-gain G] [--span-ms S] [--camera-fov-deg F] [--pinhole] "
               "[--display-fov-deg F]\n";
  return 2;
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
  ReplayOptions o;
  std::vector<std::string> files;
  double latency_ms = 100;
  std::string model_file = std::string(MAVI_SOURCE_DIR) + "/params/head_predictor.yaml", fit_out;
  bool leave_one_out = false;
  LinearFitOptions fit_options;
  o.predictor = "linear";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--pinhole") {
      o.camera_fisheye = false;
      continue;
    }
    if (arg == "--isotropic") {  // one coefficient set for all three axes
      fit_options.per_axis = false;
      continue;
    }
    if (arg == "--speed-terms") {
      fit_options.speed_terms = true;
      continue;
    }
    if (arg == "--leave-one-out") {
      leave_one_out = true;
      continue;
    }
    if (arg == "--unlimited") {  // a head without joint limits: the predictors alone
      o.limits.lower = {-1e3, -1e3, -1e3};
      o.limits.upper = {1e3, 1e3, 1e3};
      continue;
    }
    if (arg.rfind("--", 0) != 0) {
      files.push_back(arg);
      continue;
    }
    if (i + 1 >= argc) return usage("missing value after " + arg);
    const std::string value = argv[++i];
    if (arg == "--predictor") {
      if (std::find(predictor_names().begin(), predictor_names().end(), value) ==
          predictor_names().end()) {
        return usage("unknown predictor '" + value + "'");
      }
      o.predictor = value;
      continue;
    }
    if (arg == "--model") {
      model_file = value;
      continue;
    }
    if (arg == "--fit") {
      fit_out = value;
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v) || v < 0)
      return usage(arg + ": '" + value + "' is not a number >= 0");
    if (arg == "--latency-ms") {
      latency_ms = v;
    } else if (arg == "--display-ms") {
      o.display_latency = v / 1000;
    } else if (arg == "--window-ms" && v > 0) {
      o.params.window_s = v / 1000;
    } else if (arg == "--fit-lag-ms" && v > 0) {
      fit_options.lag_s = v / 1000;
    } else if (arg == "--fit-power" && v >= 1 && v <= 8) {
      fit_options.tail_power = v;
    } else if (arg == "--fit-ridge") {
      fit_options.ridge = v;
    } else if (arg == "--fit-order" && v >= 1 && v <= 100 && v == std::floor(v)) {
      fit_options.lags = static_cast<std::size_t>(v);
    } else if (arg == "--dejitter" && v <= 64 && v == std::floor(v)) {
      fit_options.dejitter_samples = o.params.dejitter_samples = static_cast<std::size_t>(v);
    } else if (arg == "--joint-speed" && v > 0) {
      o.joint_speed = v;
    } else if (arg == "--accel-gain") {
      o.params.accel_gain = v;
    } else if (arg == "--decay-ms") {
      o.params.decay_s = v / 1000;
    } else if (arg == "--span-ms" && v > 0) {
      o.params.velocity_span_s = v / 1000;
    } else if (arg == "--camera-fov-deg" && v > 0 && v <= 360) {
      o.camera_fov = v * M_PI / 180;
    } else if (arg == "--display-fov-deg" && v > 0 && v < 179) {
      o.display_fov = v * M_PI / 180;
    } else {
      return usage("bad option or value: " + arg + " " + value);
    }
  }
  if (files.empty()) return usage("no trace given");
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
