// The simulated world without any bus traffic: the map, ray casting, the Mecanum base, and the
// sensor modules it feeds; the body from the robot description.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mavi/sim/bus_from_layout.hpp"
#include "mavi/sim/mecanum_plant.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/robot_body.hpp"
#include "mavi/sim/sim_world.hpp"
#include "mavi/sim/stereo_renderer.hpp"
#include "mavi/sim/world_regions.hpp"

namespace mavi::sim {
namespace {

const std::string kFlat = std::string(MAVI_SOURCE_DIR) + "/params/worlds/flat.yaml";
const std::string kLayout = std::string(MAVI_SOURCE_DIR) + "/params/robot_bus.yaml";

const robot::RobotDescription& mavi() {
  static const robot::RobotDescription d =
      robot::RobotDescription::load(std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf");
  return d;
}

// The shipped URDF with every `from` replaced by `to`.
robot::RobotDescription urdf_with(const std::string& from, const std::string& to) {
  std::string text = mavi().urdf_text();
  std::size_t n = 0;
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
    ++n;
  }
  EXPECT_GT(n, 0u) << from;
  return robot::RobotDescription::parse(text, "edited.urdf");
}

// Every wheel's servo asked to turn its wheel at `speed` rad/s (as joints: the mirrored right-hand
// motors turn the other way), torque on.
void drive_wheels(SimulatedBus& bus, const RobotBody& body, const BusDevices& devices,
                  const std::array<double, 4>& speed) {
  for (std::size_t i = 0; i < 4; ++i) {
    const ServoOnBus& servo = *devices.servo(body.wheels.joints[i]);
    SimulatedDevice& d = *bus.device(servo.id);
    d.set_value("operating_mode", 1);
    d.set_value("torque_enable", 1);
    d.set_value("goal_velocity", std::llround(speed[i] / servo.per_velocity_unit));
  }
}

void run(SimWorld& world, SimulatedBus& bus, int ms) {
  for (int k = 0; k < ms; ++k) {
    bus.step(std::chrono::milliseconds(1));
    world.step(bus, std::chrono::milliseconds(1));
  }
}

TEST(OccupancyMap, TheDefaultFlatLoadsAsMapServerReadsIt) {
  const OccupancyMap map = OccupancyMap::load(kFlat);
  EXPECT_EQ(map.width(), 420);
  EXPECT_EQ(map.height(), 320);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  EXPECT_GE(map.size_x(), 20.0);
  EXPECT_GE(map.size_y(), 15.0);
  EXPECT_TRUE(map.blocked(0.0, 5.0));    // outer wall
  EXPECT_FALSE(map.blocked(2.0, 7.25));  // the corridor
  EXPECT_TRUE(map.blocked(2.0, 2.0));    // the bed
  EXPECT_TRUE(map.blocked(-0.3, 5.0));   // unknown margin counts as an obstacle
  EXPECT_TRUE(map.blocked(100, 100));    // outside the map
  // From the corridor: the wall above is at y = 7.95, the outer wall to the left at x = 0.05; at
  // x = 2.5 the ray goes through the living room's door and stops at the sofa (y = 12).
  EXPECT_NEAR(map.raycast(1.0, 7.25, M_PI / 2, 10), 0.70, 0.051);
  EXPECT_NEAR(map.raycast(1.0, 7.25, M_PI, 10), 0.95, 0.051);
  EXPECT_NEAR(map.raycast(2.5, 7.25, M_PI / 2, 10), 4.75, 0.051);
  EXPECT_DOUBLE_EQ(map.raycast(1.0, 7.25, 0.0, 1.0), 1.0);  // nothing within 1 m ahead
}

TEST(OccupancyMap, RaysStopAtTheFirstBlockedCellExactly) {
  OccupancyMap map(100, 100, 0.1, 0.0, 0.0);
  for (int iy = 0; iy < 100; ++iy)
    map.set(50, iy, OccupancyMap::Cell::kOccupied);  // wall at x = 5.0 m
  EXPECT_NEAR(map.raycast(2.0, 5.0, 0.0, 20), 3.0, 1e-9);
  EXPECT_NEAR(map.raycast(2.05, 5.05, M_PI / 4, 20), 2.95 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(map.raycast(2.0, 5.0, std::atan2(1, 3), 20), std::hypot(3.0, 1.0), 1e-9);
  EXPECT_DOUBLE_EQ(map.raycast(2.0, 5.0, M_PI, 1.5), 1.5);  // away from the wall: max range
  EXPECT_NEAR(map.raycast(2.0, 5.0, M_PI, 20), 2.0, 1e-9);  // the map's edge is an obstacle
}

TEST(OccupancyMap, BadMapFilesNameTheProblem) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("mavi_map_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  auto error_of = [&](const std::string& yaml) {
    std::ofstream(dir / "m.yaml") << yaml;
    try {
      OccupancyMap::load((dir / "m.yaml").string());
    } catch (const MapError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::ofstream(dir / "tiny.pgm", std::ios::binary) << "P2\n2 2\n255\n0 255\n255 100\n";
  EXPECT_EQ(error_of("image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"), "");
  EXPECT_NE(error_of("image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegat: 1\n")
                .find("unknown key 'negat'"),
            std::string::npos);
  EXPECT_NE(error_of("resolution: 0.1\norigin: [0, 0, 0]\n").find("missing 'image'"),
            std::string::npos);
  EXPECT_NE(
      error_of("image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n").find("rotated origin"),
      std::string::npos);
  EXPECT_NE(error_of("image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n").find("cannot open"),
            std::string::npos);
  EXPECT_NE(error_of("image: tiny.pgm\nresolution: -1\norigin: [0, 0, 0]\n").find("resolution"),
            std::string::npos);
  // Pixel semantics: black occupied, white free, grey unknown; image row 0 is the top.
  error_of("image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const OccupancyMap map = OccupancyMap::load((dir / "m.yaml").string());
  EXPECT_EQ(map.cell(0, 1), OccupancyMap::Cell::kOccupied);  // top-left pixel 0
  EXPECT_EQ(map.cell(1, 1), OccupancyMap::Cell::kFree);
  EXPECT_EQ(map.cell(1, 0), OccupancyMap::Cell::kUnknown);  // 100 → occupancy 0.61
  std::filesystem::remove_all(dir);
}

class Plant : public ::testing::Test {
 protected:
  RobotBody body = robot_body(mavi());
  MecanumPlant plant{body.wheels, body.footprint, {}, 1};
};

TEST_F(Plant, WheelSignsOfTheBasicMotions) {
  const double w = 2.0;
  const Twist2D forward = plant.floor_twist({w, w, w, w});
  EXPECT_NEAR(forward.vx, w * 0.076, 1e-12);
  EXPECT_NEAR(forward.vy, 0, 1e-12);
  EXPECT_NEAR(forward.wz, 0, 1e-12);
  const Twist2D left = plant.floor_twist({-w, w, w, -w});
  EXPECT_NEAR(left.vx, 0, 1e-12);
  EXPECT_NEAR(left.vy, w * 0.076, 1e-12);
  const Twist2D turn = plant.floor_twist({-w, w, -w, w});
  EXPECT_NEAR(turn.vx, 0, 1e-12);
  EXPECT_NEAR(turn.wz, w * 0.076 / (0.225 + 0.215), 1e-12);  // counter-clockwise
}

TEST_F(Plant, InconsistentWheelsGiveTheLeastSlipTwist) {
  // The front-left wheel stopped while the others drive forward: the floor takes the least-squares
  // compromise, 3/4 of the speed forward, a quarter of it to the left, and a turn to the left.
  const Twist2D t = plant.floor_twist({0, 1, 1, 1});
  EXPECT_NEAR(t.vx, 0.75 * 0.076, 1e-12);
  EXPECT_NEAR(t.vy, 0.25 * 0.076, 1e-12);
  EXPECT_NEAR(t.wz, 0.25 * 0.076 / (0.225 + 0.215), 1e-12);
}

TEST(Integrate, ConstantTwistFollowsTheExactArc) {
  const Twist2D t{0.5, 0.0, 0.5};  // a circle of radius 1 m
  Pose2D p;
  for (int i = 0; i < 1000; ++i) p = integrate(p, t, 2 * M_PI / 0.5 / 1000);
  EXPECT_NEAR(p.x, 0, 1e-9);
  EXPECT_NEAR(p.y, 0, 1e-9);
  const Pose2D quarter = integrate({}, t, M_PI / 2 / 0.5);  // one step, a quarter circle
  EXPECT_NEAR(quarter.x, 1.0, 1e-12);
  EXPECT_NEAR(quarter.y, 1.0, 1e-12);
  EXPECT_NEAR(quarter.yaw, M_PI / 2, 1e-12);
}

TEST_F(Plant, AWallStopsTheBase) {
  OccupancyMap map(100, 100, 0.1, 0.0, 0.0);
  for (int iy = 0; iy < 100; ++iy) map.set(50, iy, OccupancyMap::Cell::kOccupied);
  plant.set_pose({3.0, 5.0, 0.0});
  for (int i = 0; i < 5000 && !plant.colliding(); ++i) plant.step({5, 5, 5, 5}, 0.001, map);
  EXPECT_TRUE(plant.colliding());
  EXPECT_NEAR(plant.pose().x, 5.0 - 0.33, 0.02);  // the bumper at the wall
  EXPECT_EQ(plant.twist().vx, 0.0);
}

TEST(SimWorld, WheelsDriveTheBaseAndTheSensorsSeeTheWorld) {
  SimulatedBus bus = make_simulated_bus(kLayout, {}, nullptr);
  const BusDevices devices = bus_devices(kLayout);
  SimWorldOptions options;
  options.start = {1.0, 7.25, 0.0};
  SimWorld world(robot_body(mavi()), devices, OccupancyMap::load(kFlat), options);
  // All wheels forward at 2 rad/s.
  drive_wheels(bus, world.body(), devices, {2.0, 2.0, 2.0, 2.0});
  run(world, bus, 2000);
  const auto s = world.snapshot();
  EXPECT_NEAR(s.time_s, 2.0, 1e-9);
  // 2 rad/s × 0.076 m, less the servos' 50 ms lag at the start (and the 0.229 rpm step).
  EXPECT_NEAR(s.pose.x, 1.0 + 2 * 0.076 * (2.0 - 0.05), 0.02);
  EXPECT_NEAR(s.pose.y, 7.25, 1e-6);
  EXPECT_NEAR(s.twist.vx, 2 * 0.076, 0.003);
  EXPECT_FALSE(s.colliding);
  // The body IMU: level, heading ≈ 0, yaw rate ≈ its small bias; the module counts samples.
  const SimulatedDevice& imu = *bus.device(*devices.sensor("body_imu"));
  EXPECT_NEAR(imu.value("quaternion_w"), 16384, 5);
  EXPECT_LT(std::abs(imu.value("gyro_z")), 16 * 2);  // < 2 °/s
  EXPECT_NEAR(imu.value("sample_counter"), 200, 1);
  // Ultrasonic 9 looks right (270°): the corridor wall at y = 6.55 is 0.70 − 0.30 = 0.40 m away.
  EXPECT_NEAR(bus.device(*devices.sensor("ultrasonic_9"))->value("distance_mm"), 400, 60);
  // Ultrasonic 0 looks along the corridor: the edges of its 30° cone meet the corridor's walls
  // 0.70 / sin 15° = 2.70 m away.
  EXPECT_NEAR(bus.device(*devices.sensor("ultrasonic_0"))->value("distance_mm"), 2705, 60);
}

TEST(SimWorld, TheSimulatedWheelRadiusIsTheRobotDescriptions) {
  // The same wheel turns under a base whose wheels are 0.1 m in radius instead of 0.076 m: it
  // goes 0.1 / 0.076 as far.
  auto travel = [](const robot::RobotDescription& robot) {
    SimulatedBus bus = make_simulated_bus(kLayout, {}, nullptr);
    const BusDevices devices = bus_devices(kLayout);
    SimWorldOptions options;
    options.start = {1.0, 7.25, 0.0};
    SimWorld world(robot_body(robot), devices, OccupancyMap::load(kFlat), options);
    drive_wheels(bus, world.body(), devices, {2.0, 2.0, 2.0, 2.0});
    run(world, bus, 2000);
    EXPECT_FALSE(world.snapshot().colliding);
    return world.snapshot().pose.x - 1.0;
  };
  const double mavi_m = travel(mavi());
  const double big_m = travel(urdf_with("radius=\"0.076\"", "radius=\"0.1\""));
  EXPECT_NEAR(mavi_m, 2 * 0.076 * (2.0 - 0.05), 0.02);
  EXPECT_NEAR(big_m / mavi_m, 0.1 / 0.076, 1e-9);
}

TEST(SimWorld, TheUltrasonicSensorsSitWhereTheDescriptionMountsThem) {
  // Sensor 0 moved back to 0.10 m ahead of the base's centre (MAVI's is at 0.30 m): a box 1 m
  // ahead of the centre is 0.90 m from it.
  SimulatedBus bus = make_simulated_bus(kLayout, {}, nullptr);
  const BusDevices devices = bus_devices(kLayout);
  SimWorldOptions options;
  options.start = {1.0, 7.25, 0.0};
  SimWorld world(robot_body(urdf_with("<origin xyz=\"0.300000 0.000000 0.20\"",
                                      "<origin xyz=\"0.100000 0.000000 0.20\"")),
                 devices, OccupancyMap::load(kFlat), options);
  EXPECT_DOUBLE_EQ(world.body().ultrasonics[0].x, 0.10);
  ASSERT_EQ(world.place_box("crate", 2.0, 6.9, 2.4, 7.6), "");
  run(world, bus, 50);
  EXPECT_NEAR(bus.device(*devices.sensor("ultrasonic_0"))->value("distance_mm"), 900, 40);
  EXPECT_NEAR(world.snapshot().ultrasonic_m[0], 0.90, 0.04);
}

TEST(SimWorld, AnImuAwayFromTheCentreFeelsTheTurn) {
  // Turning on the spot at ω, an IMU r ahead of the centre is pulled inwards by ω² r (along −x);
  // one at the centre feels nothing. The accelerometer's noise is off here.
  auto accel_x = [](const robot::RobotDescription& robot) {
    SimulatedBus bus = make_simulated_bus(kLayout, {}, nullptr);
    const BusDevices devices = bus_devices(kLayout);
    SimWorldOptions options;
    options.start = {1.0, 7.25, 0.0};  // the corridor: room to turn on the spot
    options.imu.accel_white = 0;
    SimWorld world(robot_body(robot), devices, OccupancyMap::load(kFlat), options);
    drive_wheels(bus, world.body(), devices, {-5.0, 5.0, -5.0, 5.0});
    run(world, bus, 1000);
    EXPECT_FALSE(world.snapshot().colliding);
    return bus.device(*devices.sensor("body_imu"))->value("linear_acceleration_x") / 100.0;
  };
  const double w = 5.0 * 0.076 / (0.225 + 0.215);
  EXPECT_NEAR(accel_x(mavi()), 0.0, 0.011);
  const auto ahead = urdf_with("<child link=\"body_imu_link\"/><origin xyz=\"0 0 0.15\"/>",
                               "<child link=\"body_imu_link\"/><origin xyz=\"0.2 0 0.15\"/>");
  EXPECT_DOUBLE_EQ(robot_body(ahead).body_imu_x, 0.2);
  EXPECT_NEAR(accel_x(ahead), -w * w * 0.2, 0.011);
}

TEST(SimWorld, ABoxPutIntoTheWorldIsSeenAndTakenOutAgain) {
  SimulatedBus bus = make_simulated_bus(kLayout, {}, nullptr);
  const BusDevices devices = bus_devices(kLayout);
  SimWorldOptions options;
  options.start = {1.0, 7.25, 0.0};
  SimWorld world(robot_body(mavi()), devices, OccupancyMap::load(kFlat), options);
  auto sonar0 = [&] {
    for (int ms = 0; ms < 50; ++ms) world.step(bus, std::chrono::milliseconds(1));
    return bus.device(*devices.sensor("ultrasonic_0"))->value("distance_mm");
  };
  EXPECT_GT(sonar0(), 2000) << "along the corridor";
  // A box 1 m ahead of the base's centre: sonar 0 (at 0.30 m) sees it at 0.70 m.
  EXPECT_EQ(world.place_box("crate", 2.0, 6.9, 2.4, 7.6), "");
  EXPECT_EQ(
      world.map().cell(static_cast<int>((2.2 + 0.5) / 0.05), static_cast<int>((7.25 + 0.5) / 0.05)),
      OccupancyMap::Cell::kOccupied);
  EXPECT_NEAR(sonar0(), 700, 40);
  // Bad boxes change nothing and say why.
  EXPECT_NE(world.place_box("crate", 5.0, 7.0, 5.5, 7.5), "") << "the name is in use";
  EXPECT_NE(world.place_box("nan", NAN, 7.0, 5.5, 7.5), "");
  EXPECT_NE(world.place_box("empty", 5.5, 7.0, 5.0, 7.5), "");
  EXPECT_NE(world.place_box("outside", 30.0, 7.0, 31.0, 7.5), "");
  EXPECT_NE(world.place_box("on the robot", 1.2, 7.0, 1.4, 7.5), "");
  // An overlapping box stays when the first is taken out; each restores what it found.
  EXPECT_EQ(world.place_box("second", 2.3, 6.9, 2.6, 7.6), "");
  EXPECT_EQ(world.remove_box("crate"), "");
  EXPECT_NE(world.remove_box("crate"), "") << "taken out already";
  EXPECT_NEAR(sonar0(), 700 + 300, 40) << "the second box, from x = 2.3";
  EXPECT_EQ(world.remove_box("second"), "");
  EXPECT_GT(sonar0(), 2000) << "the corridor is clear again";
}

TEST(SimWorld, AStartPoseInsideAnObstacleIsRefused) {
  SimWorldOptions options;
  options.start = {2.0, 2.0, 0.0};  // the bed
  EXPECT_THROW(
      SimWorld(robot_body(mavi()), bus_devices(kLayout), OccupancyMap::load(kFlat), options),
      std::invalid_argument);
}

}  // namespace
}  // namespace mavi::sim

namespace mavi::sim {
namespace {

// Disparity by block matching: the shift along the row that best matches a patch of the left view.
double disparity_at(const RgbImage& left, const RgbImage& right, int u, int v) {
  auto gray = [](const RgbImage& im, int x, int y) {
    const auto* p = &im.data[(static_cast<std::size_t>(y) * im.width + x) * 3];
    return p[0] + p[1] + p[2];
  };
  double best = 1e18;
  int best_d = -1;
  std::vector<double> cost(200, 1e18);
  for (int d = 0; d < 200; ++d) {
    double sad = 0;
    for (int dy = -7; dy <= 7; ++dy) {
      for (int dx = -7; dx <= 7; ++dx)
        sad += std::abs(gray(left, u + dx, v + dy) - gray(right, u + dx - d, v + dy));
    }
    cost[static_cast<std::size_t>(d)] = sad;
    if (sad < best) {
      best = sad;
      best_d = d;
    }
  }
  // Sub-pixel: the parabola through the best cost and its neighbours.
  if (best_d <= 0 || best_d >= 199) return best_d;
  const double c0 = cost[best_d - 1], c1 = cost[best_d], c2 = cost[best_d + 1];
  return best_d + 0.5 * (c0 - c2) / (c0 - 2 * c1 + c2);
}

TEST(StereoRenderer, AWallAtAKnownDistanceHasTheDisparityOfPinholeStereo) {
  // A wall across the whole map at x = 5 m; the head 2 m before it at 1.2 m height, level.
  OccupancyMap map(200, 200, 0.05, 0.0, 0.0);
  for (int iy = 0; iy < 200; ++iy) map.set(100, iy, OccupancyMap::Cell::kOccupied);
  CameraModel camera;  // pinhole 640 × 480, 69°
  const double baseline = 0.06;
  StereoRenderer renderer(map, {}, camera, baseline);
  RgbImage left, right;
  renderer.render(head_pose(3.0, 5.0, 0.0, {0, 0, 1.2}, 0, 0, 0), left, right);
  ASSERT_EQ(left.data.size(), 640u * 480 * 3);
  // The wall is 5.0 − 3.0 = 2.0 m ahead: d = f·b/Z.
  const double expected = camera.focal_px() * baseline / 2.0;
  EXPECT_NEAR(disparity_at(left, right, 320, 240), expected, 0.5);
  EXPECT_NEAR(disparity_at(left, right, 200, 150), expected, 0.5);
  // Lower down (the head at 0.5 m), the lowest rows see the floor 0.98 m ahead: larger disparity.
  renderer.render(head_pose(3.0, 5.0, 0.0, {0, 0, 0.5}, 0, 0, 0), left, right);
  EXPECT_GT(disparity_at(left, right, 320, 470), expected + 5);
}

TEST(StereoRenderer, OverALowObstacleTheWallBehindShows) {
  // A 0.5 m high block 1.5 m ahead, a wall 3 m ahead; the head at 1.2 m sees the block's side
  // low in the picture, its top above that, and the wall above the top.
  OccupancyMap map(200, 200, 0.05, 0.0, 0.0);
  for (int iy = 0; iy < 200; ++iy) map.set(120, iy, OccupancyMap::Cell::kOccupied);  // x = 6 m
  for (int ix = 90; ix < 100; ++ix) {
    for (int iy = 80; iy < 120; ++iy) map.set(ix, iy, OccupancyMap::Cell::kOccupied);  // x 4.5..5 m
  }
  const std::vector<WorldRegion> regions{{"block", {4.5, 4.0, 5.0, 6.0}, 0.5, {200, 40, 40}}};
  CameraModel camera;
  StereoRenderer renderer(map, {}, camera, 0.06, regions);
  RgbImage left, right;
  renderer.render(head_pose(3.0, 5.0, 0.0, {0, 0, 1.2}, 0, 0.3, 0), left,
                  right);  // tilted down 0.3 rad
  const double f = camera.focal_px();
  // A wall point seen at row v: the ray is α = atan((v − cy)/f) below the optical axis, which is
  // 0.3 rad below the horizon; it meets the wall 3 m away at t = 3 / cos(0.3 + α), whose depth
  // along the axis is Z = t · cos α, and disparity is f·b/Z.
  const auto wall_disparity = [&](int v) {
    const double alpha = std::atan((v - 239.5) / f);
    return f * 0.06 / (3.0 * std::cos(alpha) / std::cos(0.3 + alpha));
  };
  EXPECT_NEAR(disparity_at(left, right, 320, 100), wall_disparity(100), 0.5);
  // Low in the picture the block's side, 1.5 m ahead: about twice the wall's disparity.
  const double wall = disparity_at(left, right, 320, 100),
               block = disparity_at(left, right, 320, 420);
  EXPECT_GT(block, 1.6 * wall);
  const std::size_t px = (420u * 640 + 320) * 3;
  EXPECT_GT(left.data[px], 2 * left.data[px + 1]);  // red: the block's colour
}

TEST(WorldRegions, TheDefaultFlatsFurnitureAndBadEntries) {
  const auto regions = load_world_regions(kFlat);
  ASSERT_GE(regions.size(), 10u);
  EXPECT_EQ(regions[0].name, "bed");
  EXPECT_DOUBLE_EQ(regions[0].wall_height, 0.55);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mavi_regions_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(dir) << "regions:\n  - {name: a, box: [1, 1, 0, 2], wall_height: 1}\n";
  EXPECT_THROW(load_world_regions(dir.string()), MapError);
  std::ofstream(dir) << "regions:\n  - {name: a, box: [0, 0, 1, 1], hight: 1}\n";
  EXPECT_THROW(load_world_regions(dir.string()), MapError);
  std::filesystem::remove(dir);
}

TEST(StereoRenderer, TheHeadsPanTurnsTheView) {
  const OccupancyMap map = OccupancyMap::load(kFlat);
  StereoRenderer renderer(map, {}, {}, 0.06);
  RgbImage a, b, c, d;
  renderer.render(head_pose(1.0, 7.25, 0.0, {0.05, 0, 1.3}, 0.0, 0, 0), a, b);
  renderer.render(head_pose(1.0, 7.25, 0.0, {0.05, 0, 1.3}, M_PI / 2, 0, 0), c, d);
  EXPECT_NE(a.data, c.data);
  // Panned to the corridor wall 0.7 m away instead of along the corridor: the disparity grows.
  const double along = disparity_at(a, b, 320, 120), wall = disparity_at(c, d, 320, 240);
  EXPECT_GT(wall, along);
  EXPECT_NEAR(wall, renderer.camera().focal_px() * 0.06 / 0.7, 1.5);
}

TEST(StereoRenderer, AFisheyeSeesNothingOutsideItsImageCircle) {
  const OccupancyMap map = OccupancyMap::load(kFlat);
  CameraModel fisheye;
  fisheye.kind = CameraModel::Kind::kFisheye;
  fisheye.horizontal_fov = M_PI;  // 180°: the circle touches the image's sides
  StereoRenderer renderer(map, {}, fisheye, 0.06);
  RgbImage l, r;
  renderer.render(head_pose(1.0, 7.25, 0.0, {0.05, 0, 1.3}, 0, 0, 0), l, r);
  EXPECT_EQ(l.data[0] + l.data[1] + l.data[2], 0);  // the corner
  const std::size_t centre = (240u * 640 + 320) * 3;
  EXPECT_GT(l.data[centre] + l.data[centre + 1] + l.data[centre + 2], 0);
}

}  // namespace
}  // namespace mavi::sim
