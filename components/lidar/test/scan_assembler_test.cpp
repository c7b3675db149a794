#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mavi/lidar/scan_assembler.hpp"

namespace mavi::lidar {
namespace {

// One revolution of 200 samples, 1.8° apart, every range `range_m` except sample 50 (no echo).
std::vector<Sample> revolution(double range_m) {
  std::vector<Sample> out;
  for (int i = 0; i < 200; ++i) {
    Sample s{i == 0, 47, static_cast<std::uint16_t>(std::lround(i * 1.8 * 64)),
             static_cast<std::uint16_t>(range_m * 4000)};
    if (i == 50) s.distance_q2 = 0;
    out.push_back(s);
  }
  return out;
}

TEST(ScanAssembler, OnlyWholeRevolutionsComeOut) {
  ScanAssembler a;
  double t = 0;
  std::vector<Scan> scans;
  // Half a revolution first (the device was already turning): dropped.
  for (int i = 100; i < 200; ++i) {
    Sample s = revolution(2.0)[static_cast<std::size_t>(i)];
    if (auto scan = a.add(s, t += 0.0005)) scans.push_back(*scan);
  }
  for (int r = 0; r < 3; ++r) {
    for (const Sample& s : revolution(1.0 + r)) {
      if (auto scan = a.add(s, t += 0.0005)) scans.push_back(*scan);
    }
  }
  ASSERT_EQ(scans.size(), 2u);  // the third is closed only by the next start flag
  EXPECT_EQ(scans[0].samples, 200u);
  EXPECT_EQ(scans[0].valid, 199u);
  EXPECT_NEAR(scans[0].scan_time, 0.1, 1e-9);
  EXPECT_EQ(scans[0].ranges.size(), 200u);
  EXPECT_FLOAT_EQ(scans[1].ranges[100], 2.0f);
}

TEST(ScanAssembler, ClockwiseDeviceAnglesBecomeCounterClockwiseRosAngles) {
  ScanAssembler a;
  double t = 0;
  std::optional<Scan> scan;
  for (int r = 0; r < 2 && !scan; ++r) {
    for (int i = 0; i < 200; ++i) {
      // A wall only at the device's 90° (clockwise: to the right of the robot), nothing elsewhere.
      Sample s{i == 0, 47, static_cast<std::uint16_t>(std::lround(i * 1.8 * 64)), 0};
      if (i == 50) s.distance_q2 = 4000;  // 90°, 1 m
      if (auto done = a.add(s, t += 0.0005)) scan = done;
    }
  }
  for (int i = 0; i < 200 && !scan; ++i)
    scan =
        a.add({i == 0, 47, static_cast<std::uint16_t>(std::lround(i * 1.8 * 64)), 0}, t += 0.0005);
  ASSERT_TRUE(scan);
  // ROS: −90° is to the right. angle_min −π, 200 bins of 1.8°: −90° is bin 50.
  const int bin =
      static_cast<int>(std::lround((-M_PI / 2 - scan->angle_min) / scan->angle_increment));
  EXPECT_FLOAT_EQ(scan->ranges[static_cast<std::size_t>(bin)], 1.0f);
  int finite = 0;
  for (float r : scan->ranges) finite += std::isfinite(r);
  EXPECT_EQ(finite, 1);
}

TEST(ScanAssembler, ARevolutionWhoseStartFlagWasLostStillBeginsAtTheWrap) {
  ScanAssembler a;
  double t = 0;
  std::vector<Scan> scans;
  for (int r = 0; r < 4; ++r) {
    for (Sample s : revolution(2.0)) {
      if (r == 2) s.start = false;  // that flag byte was hit
      if (auto scan = a.add(s, t += 0.0005)) scans.push_back(*scan);
    }
  }
  ASSERT_EQ(scans.size(), 3u);
  for (const Scan& scan : scans) EXPECT_EQ(scan.samples, 200u);
  EXPECT_EQ(a.rejected_samples(), 0u);
}

TEST(ScanAssembler, StraySamplesAndStartFlagsAreRejected) {
  ScanAssembler a;
  double t = 0;
  std::vector<Scan> scans;
  std::mt19937 rng(3);
  for (int r = 0; r < 4; ++r) {
    for (const Sample& s : revolution(3.0)) {
      if (auto scan = a.add(s, t += 0.0005)) scans.push_back(*scan);
      if (r >= 1 && rng() % 20 == 0) {
        // Garbage that passed the protocol's checks: any angle, any range, sometimes a start flag.
        Sample junk{rng() % 4 == 0, 10, static_cast<std::uint16_t>(rng() % (360 * 64)),
                    static_cast<std::uint16_t>(rng() % 40000)};
        if (auto scan = a.add(junk, t)) scans.push_back(*scan);
      }
    }
  }
  ASSERT_GE(scans.size(), 2u);
  for (const Scan& scan : scans) {
    for (float r : scan.ranges) {
      if (std::isfinite(r)) {
        ASSERT_FLOAT_EQ(r, 3.0f) << "a stray sample made it into a scan";
      }
    }
  }
  EXPECT_GT(a.rejected_samples(), 0u);
}

}  // namespace
}  // namespace mavi::lidar
