// mavi_bench_kinematics: the cost of the kinematics calls of the control loops, printed as
// `name=<case> ns_per_call=<x>` (target: Mecanum IK + FK ≤ 100 ns). The manipulator's will join.
#include <chrono>
#include <cstdio>

#include "mavi/cli/cli.hpp"
#include "mavi/locomotion/mecanum_kinematics.hpp"
#include "mavi/locomotion/odometry.hpp"
#include "mavi/manipulator/arm_kinematics.hpp"
#include "mavi/manipulator/numeric_ik.hpp"

#include <random>
#include <vector>

namespace {

template <class F>
double ns_per_call(F&& f, int calls) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) f(i);
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start)
             .count() /
         calls;
}

volatile double g_sink;  // keeps the optimizer from dropping the work

}  // namespace

int main(int argc, char** argv) {
  using mavi::Twist2D;
  CLI::App app(
      "The cost of the kinematics calls of the control loops: name=<case> ns_per_call=<x> "
      "(target: Mecanum IK + FK <= 100 ns).",
      "mavi_bench_kinematics");
  if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
  using namespace mavi::locomotion;
  const MecanumGeometry g;
  constexpr int kCalls = 10'000'000;
  const double ik_fk = ns_per_call(
      [&](int i) {
        const Twist2D t{0.3 + 1e-9 * i, 0.1, 0.5};
        const Twist2D back = forward_kinematics(g, inverse_kinematics(g, t));
        g_sink = back.vx + back.vy + back.wz;
      },
      kCalls);
  std::printf("name=mecanum_ik_fk ns_per_call=%.1f\n", ik_fk);
  const double saturation = ns_per_call(
      [&](int i) {
        WheelSpeeds w = inverse_kinematics(g, {1.0 + 1e-9 * i, 0.8, 2.0});
        g_sink = saturate(w, 5.0);
      },
      kCalls);
  std::printf("name=mecanum_ik_saturate ns_per_call=%.1f\n", saturation);
  Odometry odom;
  const double odometry = ns_per_call(
      [&](int i) {
        odom.update({0.3, 0.1, 0.2 + 1e-9 * i}, 0.01);
      },
      kCalls / 10);
  g_sink = odom.pose().x;
  std::printf("name=odometry_update ns_per_call=%.1f\n", odometry);

  // The arm: the same 10 000 reachable poses for the analytic IK (nearest branch), the FK and the
  // numeric damped-least-squares IK (to 1e-9, started 0.1 rad / 0.1 m off in every joint).
  namespace arm = mavi::manipulator;
  const arm::ArmGeometry geometry;
  const arm::JointLimits limits;
  std::mt19937 rng(5);
  std::vector<arm::JointVector> joints;
  std::vector<arm::ArmPose> poses;
  for (int i = 0; i < 10000; ++i) {
    arm::JointVector q;
    for (int j = 0; j < 6; ++j) {
      std::uniform_real_distribution<double> d(limits.lower[static_cast<std::size_t>(j)] * 0.8,
                                               limits.upper[static_cast<std::size_t>(j)] * 0.8);
      q[static_cast<std::size_t>(j)] = d(rng);
    }
    joints.push_back(q);
    poses.push_back(arm::forward_kinematics(geometry, q));
  }
  const int n = static_cast<int>(poses.size());
  const double ik = ns_per_call(
      [&](int i) {
        const auto r =
            arm::inverse_kinematics(geometry, limits, poses[static_cast<std::size_t>(i % n)],
                                    joints[static_cast<std::size_t>(i % n)]);
        g_sink = r.ok() ? (*r.joints)[1] : 0.0;
      },
      1'000'000);
  std::printf("name=arm_analytic_ik ns_per_call=%.1f\n", ik);
  const double fk = ns_per_call(
      [&](int i) {
        g_sink = arm::forward_kinematics(geometry, joints[static_cast<std::size_t>(i % n)]).x;
      },
      1'000'000);
  std::printf("name=arm_fk ns_per_call=%.1f\n", fk);
  // Two starts: near the answer (teleoperation: the last joints, 0.1 off each), and the arm's home
  // pose (a goal from nowhere).
  for (const bool from_home : {false, true}) {
    long iterations = 0;
    int converged = 0;
    const double numeric = ns_per_call(
        [&](int i) {
          arm::JointVector start = joints[static_cast<std::size_t>(i % n)];
          for (auto& v : start) v += 0.1;
          if (from_home) start = {0.3, 0.5, 1.0, -1.5, 0.0, 0.0};
          const auto r = arm::numeric_ik(geometry, poses[static_cast<std::size_t>(i % n)], start);
          iterations += r.iterations;
          converged += r.converged;
          g_sink = r.joints[1];
        },
        n);
    std::printf(
        "name=arm_numeric_dls_ik_%s ns_per_call=%.1f iterations_mean=%.2f converged=%d/%d "
        "analytic_speedup=%.1f\n",
        from_home ? "from_home" : "near_start", numeric, static_cast<double>(iterations) / n,
        converged, n, numeric / ik);
  }
  return 0;
}
