// mavi_bench_kinematics: the cost of the kinematics calls of the control loops, printed as
// `name=<case> ns_per_call=<x>` (target: Mecanum IK + FK ≤ 100 ns). The manipulator's will join.
#include <chrono>
#include <cstdio>

#include "mavi/locomotion/mecanum_kinematics.hpp"
#include "mavi/locomotion/odometry.hpp"

namespace {

template <class F>
double ns_per_call(F&& f, int calls) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) f(i);
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / calls;
}

volatile double g_sink;  // keeps the optimizer from dropping the work

}  // namespace

int main() {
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
  const double odometry = ns_per_call([&](int i) { odom.update({0.3, 0.1, 0.2 + 1e-9 * i}, 0.01); }, kCalls / 10);
  g_sink = odom.pose().x;
  std::printf("name=odometry_update ns_per_call=%.1f\n", odometry);
  return 0;
}
