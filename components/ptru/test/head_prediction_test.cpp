#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include "mavi/ptru/head_trace.hpp"

namespace mavi::ptru {
namespace {

const std::string kSource = MAVI_SOURCE_DIR;

TEST(HeadPrediction, ConstantVelocityIsExactOnAConstantRateRotation) {
  const Vec3 omega{0.3, -0.8, 1.1};  // rad/s, any axis
  const Eigen::Quaterniond start = orientation_of({0.2, -0.1, 0.05});
  auto p = make_predictor("constant_velocity");
  for (int i = 0; i <= 30; ++i) {
    const double t = i / 60.0;
    p->add(t, exp_map({omega[0] * t, omega[1] * t, omega[2] * t}) * start);
  }
  const double t = 30 / 60.0 + 0.1;
  const Eigen::Quaterniond truth = exp_map({omega[0] * t, omega[1] * t, omega[2] * t}) * start;
  EXPECT_LT(p->predict(0.1).angularDistance(truth), 1e-9);
}

TEST(HeadPrediction, BadSamplesAreIgnored) {
  auto p = make_predictor("constant_velocity");
  p->add(0.0, {1, 0, 0, 0});
  p->add(0.0, {1, 0, 0, 0});  // not later
  p->add(0.1, {std::numeric_limits<double>::quiet_NaN(), 0, 0, 0});
  p->add(0.2, {0, 0, 0, 0});
  EXPECT_EQ(p->rejected(), 3u);
  EXPECT_LT(p->predict(0.1).angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_EQ(make_predictor("telepathy"), nullptr);
  EXPECT_EQ(make_predictor("linear"), nullptr) << "the linear predictor needs its coefficients";
}

TEST(HeadPrediction, AClockThatStartsAgainStartsTheHistoryAgain) {
  auto p = make_predictor("constant_velocity");
  for (int i = 0; i < 10; ++i) p->add(100.0 + i / 60.0, exp_map({0, 0, 0.5 * i / 60.0}));
  p->add(0.5, {1, 0, 0, 0});  // the client restarted: its clock is back near zero
  p->add(0.5 + 1 / 60.0, exp_map({0, 0, -0.01}));
  EXPECT_NEAR(p->last_time(), 0.5 + 1 / 60.0, 1e-12);
  EXPECT_LT(p->predict(1 / 60.0).angularDistance(exp_map({0, 0, -0.02})), 1e-9)
      << "the velocity of the new samples";
}

TEST(HeadPrediction, PredictionLowersTheErrorOnBothSyntheticTracesAt100Ms) {
  for (const char* name : {"/tests/data/head_sinusoids.csv", "/tests/data/head_saccades.csv"}) {
    const HeadTrace trace = load_head_trace(kSource + name);
    ReplayOptions o;
    o.latency = 0.1;
    o.params.linear = load_linear_predictor(kSource + "/params/head_predictor.yaml");
    for (const char* predictor : {"constant_velocity", "linear"}) {
      o.predictor = predictor;
      const ReplayResult r = replay(trace, o);
      EXPECT_LT(r.predicted_p95, 0.6 * r.raw_p95) << name << " " << predictor;
      EXPECT_LT(r.reprojected_p95, r.predicted_p95) << name << " " << predictor;
      EXPECT_GT(r.samples, 3000u);
    }
  }
}

TEST(HeadPrediction, AFittedLinearPredictorReproducesAConstantRateRotation) {
  HeadTrace trace;
  for (int i = 0; i < 600; ++i) {
    const double t = i / 60.0;
    trace.push_back({t, exp_map({0.0, 0.2 * t, 0.9 * t})});
  }
  const LinearPredictorModel m =
      fit_linear_predictor({trace}, {.lag_s = 0.01, .lags = 6, .horizons_s = {0.05, 0.1, 0.2}});
  PredictorParams params;
  params.linear = m;
  auto p = make_predictor("linear", params);
  ASSERT_TRUE(p);
  for (int i = 0; i < 300; ++i)
    p->add(trace[static_cast<std::size_t>(i)].t, trace[static_cast<std::size_t>(i)].q);
  const double t = trace[299].t + 0.1;
  EXPECT_LT(p->predict(0.1).angularDistance(exp_map({0.0, 0.2 * t, 0.9 * t})), 1e-4);
}

// Stamps of a 60 Hz HMD read with up to ±1 ms of jitter and kept to whole milliseconds, as in the
// recorded traces.
std::vector<double> jittered_stamps(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.001, 0.001);
  std::vector<double> t;
  for (std::size_t i = 0; i < n; ++i)
    t.push_back(std::round((static_cast<double>(i) / 60.0 + jitter(rng)) * 1000) / 1000);
  return t;
}

TEST(HeadPrediction, TheClockEstimateTakesTheJitterOutOfEvenStamps) {
  const std::vector<double> t = jittered_stamps(600, 7);
  HeadTrace trace;
  for (const double s : t) trace.push_back({s, {1, 0, 0, 0}});
  const HeadTrace clocked = dejittered(trace, 24);
  double raw = 0, fixed = 0;  // sums of squared errors
  for (std::size_t i = 24; i < t.size(); ++i) {
    const double truth = static_cast<double>(i) / 60.0;
    raw += (t[i] - truth) * (t[i] - truth);
    fixed += (clocked[i].t - truth) * (clocked[i].t - truth);
  }
  EXPECT_LT(std::sqrt(fixed), 0.4 * std::sqrt(raw))
      << "the line through 24 stamps is within a fraction of the jitter";
  // A dropped frame breaks the even rate: the stamps after it are kept as they are until the
  // window is even again.
  std::deque<double> window(t.begin(), t.begin() + 23);
  window.push_back(t[23] + 1 / 60.0);
  EXPECT_EQ(dejittered_stamp(window, 24), window.back());
  EXPECT_EQ(dejittered_stamp(window, 0), window.back());
}

TEST(HeadPrediction, ConstantVelocityFromJitteredStampsIsCloserWithTheClockEstimate) {
  const Vec3 omega{0.0, 0.4, 2.0};  // rad/s: a quick turn
  const std::vector<double> t = jittered_stamps(120, 3);
  double error[2] = {0, 0};
  for (const std::size_t window : {std::size_t{0}, std::size_t{24}}) {
    PredictorParams p;
    p.dejitter_samples = window;
    auto predictor = make_predictor("constant_velocity", p);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double truth_t = static_cast<double>(i) / 60.0;  // when the HMD sampled
      predictor->add(t[i], exp_map({omega[0] * truth_t, omega[1] * truth_t, omega[2] * truth_t}));
      if (i < 30) continue;
      const double at = truth_t + 0.1;
      error[window ? 1 : 0] += predictor->predict(0.1).angularDistance(
          exp_map({omega[0] * at, omega[1] * at, omega[2] * at}));
    }
  }
  EXPECT_LT(error[1], 0.5 * error[0]) << "raw " << error[0] << " clocked " << error[1];
}

TEST(HeadPrediction, TheLeastAbsoluteDeviationsFitIsNotPulledByTheRareTurnOnsets) {
  // Turns at a constant rate, a new random one every 3 s. The rows around each change (no
  // predictor of the past sees it coming) have large errors; least squares bends its coefficients
  // towards them, least absolute deviations (the default) keeps those of a steady turn.
  HeadTrace trace;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> rate(-1.5, 1.5);
  Vec3 omega{0, 0, 0};
  Eigen::Quaterniond q{1, 0, 0, 0};
  for (int i = 0; i < 60 * 120; ++i) {
    if (i % 180 == 0) omega = {0.2 * rate(rng), 0.5 * rate(rng), rate(rng)};
    trace.push_back({i / 60.0, q});
    q = exp_map({omega[0] / 60, omega[1] / 60, omega[2] / 60}) * q;
  }
  const Vec3 steady{0.05, 0.2, 0.9};
  const auto turn = [&](double t) {
    return exp_map({steady[0] * t, steady[1] * t, steady[2] * t});
  };
  double error[2];
  for (const double power : {2.0, 1.0}) {
    LinearFitOptions o;
    o.lag_s = 0.01;
    o.lags = 6;
    o.horizons_s = {0.05, 0.1};
    o.tail_power = power;
    PredictorParams params;
    params.linear = fit_linear_predictor({trace}, o);
    auto p = make_predictor("linear", params);
    for (int i = 0; i < 60; ++i) p->add(i / 60.0, turn(i / 60.0));
    error[power == 1.0 ? 1 : 0] = p->predict(0.1).angularDistance(turn(59 / 60.0 + 0.1));
  }
  EXPECT_LT(error[1], 0.5 * error[0])
      << "least squares " << error[0] << " rad, least absolute deviations " << error[1];
}

TEST(HeadPrediction, TheShippedCoefficientsLoadAndBrokenFilesAreNamed) {
  const LinearPredictorModel m = load_linear_predictor(kSource + "/params/head_predictor.yaml");
  EXPECT_EQ(m.horizons_s.size(), m.coefficients.size());
  EXPECT_THROW(load_linear_predictor("/nonexistent.yaml"), std::runtime_error);
  const std::string bad = ::testing::TempDir() + "/bad_predictor.yaml";
  std::ofstream(bad) << "lag_s: 0.01\norder: 2\nhorizons_s: [0.1]\ncoefficients:\n  - [1, 2, 3]\n";
  try {
    load_linear_predictor(bad);
    FAIL() << "three coefficients for order 2";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_predictor.yaml"), std::string::npos);
  }
}

TEST(HeadTrace, BothFormatsLoadAndMalformedLinesAreNamed) {
  const HeadTrace ours = load_head_trace(kSource + "/tests/data/head_sinusoids.csv");
  EXPECT_EQ(ours.size(), 3600u);
  const std::string recorded = ::testing::TempDir() + "/recorded.csv";
  // The recorded format: looking straight ahead (identity) is +z in Unity, and must become x.
  std::ofstream(recorded) << "0,0,0,0,1,0,0,1\n0.017,0,0,0,1,0,0,1\n";
  const HeadTrace r = load_head_trace(recorded);
  const Vec3 sight = rotate(r[0].q, {1, 0, 0});
  EXPECT_NEAR(sight[0], 1.0, 1e-9);
  // Turned 90° about Unity's up (y): the view vector (1, 0, 0) in the file is to the right, which
  // is −y in the ROS frame; a file whose view vector disagrees with its quaternion is refused.
  const std::string turned = ::testing::TempDir() + "/turned.csv";
  std::ofstream(turned)
      << "0,0,0.70710678,0,0.70710678,1,0,0\n0.017,0,0.70710678,0,0.70710678,1,0,0\n";
  const Vec3 right = rotate(load_head_trace(turned)[0].q, {1, 0, 0});
  EXPECT_NEAR(right[1], -1.0, 1e-6);
  const std::string wrong = ::testing::TempDir() + "/wrong.csv";
  std::ofstream(wrong) << "0,0,0.70710678,0,0.70710678,-1,0,0\n";
  EXPECT_THROW(load_head_trace(wrong), std::runtime_error);
  const std::string broken = ::testing::TempDir() + "/broken.csv";
  std::ofstream(broken) << "0,1,0,0,0\n0.01,1,0,zero,0\n";
  try {
    load_head_trace(broken);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.csv:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mavi::ptru
