#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "mavi/mapping/carmen_log.hpp"

namespace mavi::mapping {
namespace {

constexpr double kDeg = M_PI / 180;

CarmenLog parse(const std::string& text) {
  std::istringstream in(text);
  return parse_carmen_log(in, "test.clf");
}

// A FLASER line with n beams of ranges 1.00, 1.01, ...; the laser 0.2 m ahead of the robot.
std::string flaser(int n, const Pose2D& odom, double stamp) {
  std::ostringstream s;
  s.precision(9);
  s << "FLASER " << n;
  for (int i = 0; i < n; ++i) s << ' ' << 1.0 + 0.01 * i;
  const Pose2D laser = compose(odom, {0.2, 0, 0});
  s << ' ' << laser.x << ' ' << laser.y << ' ' << laser.yaw << ' ' << odom.x << ' ' << odom.y << ' '
    << odom.yaw << ' ' << stamp << " nohost " << stamp - 1000 << '\n';
  return s.str();
}

// ROBOTLASER1 with n beams starting at -2 rad, 0.01 rad apart, 30 m maximum, m remissions; the
// laser 0.1 m ahead and 0.05 m left of the robot, turned by 0.1 rad.
std::string robotlaser1(int n, int m, const Pose2D& robot, double stamp) {
  std::ostringstream s;
  s.precision(9);
  s << "ROBOTLASER1 0 -2.0 " << 0.01 * (n - 1) << " 0.01 30.0 0.01 0 " << n;
  for (int i = 0; i < n; ++i) s << ' ' << 2.0 + 0.5 * i;
  s << ' ' << m;
  for (int i = 0; i < m; ++i) s << " 0.5";
  const Pose2D laser = compose(robot, {0.1, 0.05, 0.1});
  s << ' ' << laser.x << ' ' << laser.y << ' ' << laser.yaw << ' ' << robot.x << ' ' << robot.y
    << ' ' << robot.yaw << " 0.3 0.1 0.5 0.2 0.0 " << stamp << " host " << stamp - 1000 << '\n';
  return s.str();
}

void expect_pose(const Pose2D& p, double x, double y, double theta) {
  EXPECT_NEAR(p.x, x, 1e-7);
  EXPECT_NEAR(p.y, y, 1e-7);
  EXPECT_NEAR(p.yaw, theta, 1e-7);
}

TEST(CarmenLog, Flaser180BeamsAreOneDegreeApartFromMinus90) {
  const auto log = parse("# a comment\n" + flaser(180, {1, 2, 0.5}, 1000.25));
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserReading& r = log.scans[0];
  EXPECT_EQ(r.line, 2u);
  EXPECT_DOUBLE_EQ(r.stamp, 1000.25);  // ipc_ts, not logger_ts
  EXPECT_DOUBLE_EQ(r.angle_min, -M_PI / 2);
  EXPECT_DOUBLE_EQ(r.angle_increment, 1 * kDeg);
  // CARMEN's 180-beam convention: the last beam is at +89°, the +90° one is not in the log.
  EXPECT_NEAR(r.angle_min + 179 * r.angle_increment, 89 * kDeg, 1e-12);
  ASSERT_EQ(r.ranges.size(), 180u);
  EXPECT_FLOAT_EQ(r.ranges[0], 1.0f);
  EXPECT_FLOAT_EQ(r.ranges[179], 2.79f);
  EXPECT_DOUBLE_EQ(r.max_range, kDefaultMaxRange);  // no PARAM says otherwise
  expect_pose(r.odom, 1, 2, 0.5);
  expect_pose(r.laser_offset, 0.2, 0, 0);
  EXPECT_EQ(log.skipped_lines, 1u);
}

TEST(CarmenLog, Flaser361BeamsSpanTheFull180Degrees) {
  const auto log = parse(flaser(361, {-3, 4, -2.5}, 5.5));
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserReading& r = log.scans[0];
  EXPECT_DOUBLE_EQ(r.angle_min, -M_PI / 2);
  EXPECT_DOUBLE_EQ(r.angle_increment, 0.5 * kDeg);
  EXPECT_NEAR(r.angle_min + 360 * r.angle_increment, M_PI / 2, 1e-12);
  ASSERT_EQ(r.ranges.size(), 361u);
  EXPECT_FLOAT_EQ(r.ranges[360], 4.6f);
  expect_pose(r.odom, -3, 4, -2.5);
  expect_pose(r.laser_offset, 0.2, 0, 0);
}

TEST(CarmenLog, FlaserEvenAndOddCountsOfOtherSizes) {
  // 181 → 1° over the full 180°; 360 → 0.5° without the last beam.
  const auto log = parse(flaser(181, {}, 1) + flaser(360, {}, 2));
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_DOUBLE_EQ(log.scans[0].angle_increment, 1 * kDeg);
  EXPECT_DOUBLE_EQ(log.scans[1].angle_increment, 0.5 * kDeg);
}

TEST(CarmenLog, RobotLaser1TakesItsAnglesRangeAndLaserPoseFromTheLine) {
  const auto log = parse(robotlaser1(4, 4, {10, -5, 3.0}, 77.125));
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserReading& r = log.scans[0];
  EXPECT_EQ(r.line, 1u);
  EXPECT_DOUBLE_EQ(r.stamp, 77.125);
  EXPECT_DOUBLE_EQ(r.angle_min, -2.0);
  EXPECT_DOUBLE_EQ(r.angle_increment, 0.01);
  EXPECT_DOUBLE_EQ(r.max_range, 30.0);
  ASSERT_EQ(r.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(r.ranges[3], 3.5f);
  expect_pose(r.odom, 10, -5, 3.0);
  expect_pose(r.laser_offset, 0.1, 0.05, 0.1);
}

TEST(CarmenLog, MixedBeamCountsAndMessagesInFileOrder) {
  const std::string text = flaser(180, {}, 10) + "ODOM 0 0 0 0 0 0 10.5 host 0.5\n" +
                           flaser(361, {}, 11) + robotlaser1(7, 0, {}, 12) +
                           "SYNC tag 12.1 host 2.1\n" + robotlaser1(2, 2, {}, 13) + "\n   \n" +
                           "RLASER 2 1 1 0 0 0 0 0 0 13.5 host 3.5\n" + "NMEAGGA 1 2 3\n" +
                           "SOMETHINGNEW 1 2 3\n" + "TRUEPOS 0 0 0 0 0 0 14 host 4\n" +
                           "ODOM 1 0 0 0 0 0 14.5 host 4.5\n";
  const auto log = parse(text);
  ASSERT_EQ(log.scans.size(), 4u);
  EXPECT_EQ(log.scans[0].ranges.size(), 180u);
  EXPECT_EQ(log.scans[1].ranges.size(), 361u);
  EXPECT_EQ(log.scans[2].ranges.size(), 7u);
  EXPECT_EQ(log.scans[3].ranges.size(), 2u);
  EXPECT_EQ(log.scans[1].line, 3u);
  EXPECT_EQ(log.scans[3].line, 6u);
  EXPECT_EQ(log.odom_lines, 2u);
  // SYNC, two blank lines, RLASER, NMEAGGA, the unknown type and TRUEPOS.
  EXPECT_EQ(log.skipped_lines, 7u);
}

TEST(CarmenLog, TimestampsThatStepBackAreKeptInFileOrder) {
  const auto log =
      parse(flaser(180, {}, 577.998) + flaser(180, {}, 577.100) + flaser(180, {}, 578.2));
  ASSERT_EQ(log.scans.size(), 3u);
  EXPECT_DOUBLE_EQ(log.scans[0].stamp, 577.998);
  EXPECT_DOUBLE_EQ(log.scans[1].stamp, 577.100);
  EXPECT_DOUBLE_EQ(log.scans[2].stamp, 578.2);
}

TEST(CarmenLog, ParamsAreKeptAndSetTheFrontLasersRange) {
  // Intel writes no ipc_ts in its PARAM lines; a value may hold spaces.
  const auto log = parse(
      "PARAM robot_frontlaser_offset 0.2 nohost 0\n"
      "PARAM robot_front_laser_max 50.0 123.5 host 0.1\n"
      "PARAM robot_sonar_offsets 0.1 0.2 0.3 0.4 123.5 host 0.1\n" +
      flaser(180, {}, 1) + robotlaser1(3, 0, {}, 2));
  EXPECT_EQ(log.params.at("robot_frontlaser_offset"), "0.2");
  EXPECT_EQ(log.params.at("robot_front_laser_max"), "50.0");
  EXPECT_EQ(log.params.at("robot_sonar_offsets"), "0.1 0.2 0.3 0.4");
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_DOUBLE_EQ(log.scans[0].max_range, 50.0);
  EXPECT_DOUBLE_EQ(log.scans[1].max_range, 30.0);  // ROBOTLASER1 says its own
  EXPECT_EQ(log.offset_mismatches, 0u);  // the FLASER laser is 0.2 m ahead, as the PARAM says
  EXPECT_EQ(log.skipped_lines, 0u);
}

TEST(CarmenLog, AFrontLaserOffsetThatDisagreesWithTheLinesIsCounted) {
  const auto log = parse("PARAM robot_frontlaser_offset 0.0 nohost 0\n" + flaser(180, {}, 1) +
                         flaser(180, {}, 2));
  EXPECT_EQ(log.offset_mismatches, 2u);
  expect_pose(log.scans[0].laser_offset, 0.2, 0, 0);  // the lines' poses are kept
}

TEST(CarmenLog, WindowsLineEndingsAndAMissingFinalNewline) {
  std::string text = flaser(180, {}, 1);
  text.insert(text.size() - 1, "\r");
  text += "ODOM 0 0 0 0 0 0 2 host 1";
  const auto log = parse(text);
  EXPECT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.odom_lines, 1u);
}

TEST(CarmenLog, NoReturnReadingsAreKeptAsWritten) {
  std::string text = flaser(180, {}, 1);
  text.replace(0, 13, "FLASER 180 81.83 ");  // the first range, 1, becomes SICK's "no return"
  text.replace(text.find(" 1.01 "), 6, " nan ");
  const auto log = parse(text);
  const auto& r = log.scans.at(0).ranges;
  EXPECT_FLOAT_EQ(r[0], 81.83f);
  EXPECT_GE(r[0], log.scans[0].max_range);
  EXPECT_TRUE(std::isnan(r[1]));
}

// The message of parsing `bad` as line 3 of a log, or "" if it parsed.
std::string error_of(const std::string& bad) {
  try {
    parse(flaser(180, {}, 1) + "ODOM 0 0 0 0 0 0 2 host 1\n" + bad + "\n" + flaser(180, {}, 3));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string ranges(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += " 1.5";
  return s;
}

TEST(CarmenLog, MalformedLinesThrowWithTheirLineNumber) {
  const std::string tail = " 0 0 0 0 0 0 5 host 1";
  const std::string rl_head = "ROBOTLASER1 0 -1.57 3.14 0.01 30 0.01 0 ";
  const std::string rl_tail = " 0 0 0 0 0 0 0 0 0 0 0 5 host 1";
  const std::string cases[] = {
      "FLASER 3" + ranges(2) + tail,                       // one range short
      "FLASER 3" + ranges(4) + tail,                       // one range too many
      "FLASER",                                            // no beam count
      "FLASER -1" + tail,                                  // negative count
      "FLASER 99999999999" + ranges(3) + tail,             // huge count
      "FLASER 2.5" + ranges(2) + tail,                     // count not an integer
      "FLASER 3 1.5 x 1.5" + tail,                         // range not a number
      "FLASER 3" + ranges(3) + " 0 nan 0 0 0 0 5 host 1",  // NaN laser pose
      "FLASER 3" + ranges(3) + " 0 0 0 0 0 inf 5 host 1",  // infinite odometry
      "FLASER 3" + ranges(3) + " 0 0 0 0 0 0 nan host 1",  // NaN stamp
      "FLASER 3" + ranges(3) + " 0 0 0 0 0 0 5 host x",    // logger_ts not a number
      "ROBOTLASER1 0 -1.57 3.14",                          // cut short
      rl_head + "3" + ranges(3) + " 2 0.5" + rl_tail,      // one remission short
      rl_head + "3" + ranges(3) + " -2" + rl_tail,         // negative remission count
      rl_head + "3" + ranges(3) + " 0" + " 0 0 nan" + rl_tail.substr(6),       // NaN laser pose
      "ROBOTLASER1 0 nan 3.14 0.01 30 0.01 0 3" + ranges(3) + " 0" + rl_tail,  // NaN start angle
      "ODOM 0 0 0 0 0 0 2 host",                                               // too few
      "ODOM 0 0 0 0 0 0 2 host 1 7",                                           // too many
      "ODOM 0 zero 0 0 0 0 2 host 1",                                          // not a number
      "ODOM 0 0 nan 0 0 0 2 host 1",                                           // NaN pose
      "PARAM name host 1",                                                     // no value
      "PARAM name value host x",                   // logger_ts not a number
      "PARAM robot_front_laser_max fifty host 1",  // a used PARAM that is not a number
      "PARAM robot_front_laser_max -5 host 1",     // a maximum range must be positive
  };
  for (const std::string& bad : cases) {
    const std::string what = error_of(bad);
    EXPECT_EQ(what.rfind("test.clf:3: ", 0), 0u) << "line: " << bad << "\nerror: " << what;
  }
}

TEST(CarmenLog, AMissingFileIsAnError) {
  try {
    read_carmen_log("/nonexistent/log.clf");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/log.clf"), std::string::npos);
  }
}

#ifdef MAVI_DATA_DIR
TEST(CarmenLog, TheIntelLog) {
  const auto log = read_carmen_log(MAVI_DATA_DIR "/slam/intel.clf");
  ASSERT_EQ(log.scans.size(), 13631u);
  EXPECT_EQ(log.odom_lines, 26915u);
  EXPECT_EQ(log.skipped_lines, 9u);  // the header comments
  EXPECT_EQ(log.params.at("robot_frontlaser_offset"), "0.0");
  EXPECT_EQ(log.offset_mismatches, 0u);
  std::size_t steps_back = 0;
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    const LaserReading& r = log.scans[i];
    ASSERT_EQ(r.ranges.size(), 180u) << "line " << r.line;
    EXPECT_DOUBLE_EQ(r.angle_increment, 1 * kDeg);
    EXPECT_DOUBLE_EQ(r.max_range, kDefaultMaxRange);
    EXPECT_NEAR(std::hypot(r.laser_offset.x, r.laser_offset.y), 0, 1e-9);
    if (i > 0 && r.stamp < log.scans[i - 1].stamp) ++steps_back;
  }
  EXPECT_EQ(steps_back, 631u);  // kept as logged
  EXPECT_DOUBLE_EQ(log.scans[0].stamp, 976052857.337530);
  EXPECT_EQ(log.scans[0].line, 13u);
}

TEST(CarmenLog, TheCsailLog) {
  const auto log = read_carmen_log(MAVI_DATA_DIR "/slam/mit-csail.clf");
  ASSERT_EQ(log.scans.size(), 1988u);
  EXPECT_EQ(log.odom_lines, 0u);
  for (const LaserReading& r : log.scans) {
    ASSERT_EQ(r.ranges.size(), 361u) << "line " << r.line;
    EXPECT_DOUBLE_EQ(r.angle_increment, 0.5 * kDeg);
  }
  EXPECT_DOUBLE_EQ(log.scans[0].stamp, 1134864629.895182);
}
#endif

}  // namespace
}  // namespace mavi::mapping
