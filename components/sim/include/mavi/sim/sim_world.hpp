#pragma once
// The simulated MAVI in its world: the base moved by its wheel servos (mecanum_plant.hpp), and the
// sensor modules of the bus fed from the true motion — so the DCM reads them exactly as it would
// read the robot's. The body (wheels, footprint, sensor mounts, head) is the robot description's
// (robot_body.hpp); the devices that carry its joints and sensors are the bus emulation's
// (bus_devices.hpp), found by the description's names.
//
//   wheels      each wheel joint's servo's Present Velocity → wheel speed through the servo's
//               mounting (direction and gear, as the DCM also knows them); a collision stops the
//               base and loads the wheel motors with their stall current.
//   body IMU    100 Hz, BNO055 fusion output: the true yaw plus a slowly wandering heading error
//               (random walk), angular velocity with a constant bias and white noise, linear
//               acceleration at its mount r (gravity removed: dv/dt + ω × v + α × r + ω × (ω × r)
//               in the body frame) with white noise.
//   head IMU    the body's orientation composed with the head's pan (z), tilt (y) and roll (x),
//               from the PTRU servos' present positions; its rate is the body's yaw rate plus the
//               pan rate (the tilt and roll rates are left out).
//   ultrasonic  25 Hz: each sensor (ultrasonic_<n>) casts 5 rays across its cone from its mount,
//               along its x, and reports the nearest hit in mm with Gaussian noise; nothing within
//               range reads 0.
//   arm         (with an arm description) the loads on the arm's servos, as motor currents:
//               gravity on the lift and the wrist pitch, and a push on the tool (push_tool(), a
//               person or an obstacle) through the Jacobian's transpose — the same statics the
//               manipulator inverts (arm_statics.hpp); each must hold −(τ_gravity + τ_push).
//   grippers    an object of a given width between a gripper's fingers resists their closing
//               like a firm pad (F = k · squeeze + c · d(squeeze)/dt, never pulling), so
//               current-based position stalls them on it.
// Every noise has its seed. step() runs on the thread that serves the bus; snapshot() may be
// called from any thread.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mavi/manipulator/arm_description.hpp"
#include "mavi/manipulator/arm_statics.hpp"
#include "mavi/sim/bus_devices.hpp"
#include "mavi/sim/mecanum_plant.hpp"
#include "mavi/sim/occupancy_map.hpp"
#include "mavi/sim/priority_inheriting_mutex.hpp"
#include "mavi/sim/robot_body.hpp"
#include "mavi/sim/simulated_bus.hpp"

namespace mavi::sim {

struct ImuNoise {
  double gyro_white_dps = 0.14;    // σ per 100 Hz sample: 0.014 °/s/√Hz over 100 Hz
  double gyro_bias_dps = 0.2;      // σ of each axis' constant bias
  double accel_white = 0.015;      // m/s², σ per sample: 150 µg/√Hz over 100 Hz
  double heading_walk_dps = 0.05;  // °/√s: how fast the fused heading wanders
};

struct UltrasonicSetup {        // where each sensor sits is the body's (RobotBody::ultrasonics)
  double field_of_view = 0.52;  // rad
  double min_range = 0.02, max_range = 4.0;  // m
  double noise = 0.01;                       // m, σ
};

struct SimWorldOptions {
  Pose2D start{1.0, 7.25, 0.0};  // the west end of the default flat's corridor
  SlipNoise slip;
  ImuNoise imu;
  UltrasonicSetup ultrasonic;
  double stall_current_a = 4.5;                    // what a wheel motor draws against a wall
  std::optional<manipulator::ArmDescription> arm;  // none: the arm's servos carry no load
  std::vector<double> gripper_objects;  // m, per gripper of the arm description (0: nothing held)
  double object_stiffness_n_per_m = 20000.0;  // a firm object between rubber finger pads
  double object_damping_n_s_per_m =
      200.0;  // the pads' losses: without them the fingers ring at 20 Hz
  std::uint64_t seed = 1;
};

class SimWorld {
 public:
  // Throws std::invalid_argument if the start pose collides, or an arm joint or gripper has no
  // servo on the bus. A wheel, an IMU or an ultrasonic sensor missing from the bus is not moved
  // or fed (as a device taken off the bus).
  SimWorld(RobotBody body, BusDevices devices, OccupancyMap map, SimWorldOptions options);

  void step(SimulatedBus& bus, std::chrono::nanoseconds dt);

  struct Snapshot {
    double time_s = 0;
    Pose2D pose;
    Twist2D twist;  // in base_link
    bool colliding = false;
    std::uint64_t collisions = 0;        // collision starts since the beginning
    double pan = 0, tilt = 0, roll = 0;  // the head's joints, rad
    std::vector<double> ultrasonic_m;    // the last measurements, per mount (0: no echo)
    manipulator::JointVector arm{};      // the arm's true joints (m, rad), with an arm description
    std::vector<double> gripper_width;   // m, per gripper
  };
  // A force and torque on the tool point, in the arm frame, held until changed.
  void push_tool(const manipulator::Wrench& w);
  const SimWorldOptions& options() const { return options_; }
  const RobotBody& body() const { return body_; }
  Snapshot snapshot() const;
  const OccupancyMap& map() const { return map_; }

  // A box put into the world while it runs (the map's cells in [min, max] become occupied), or
  // taken out again (its cells get back what they were). Any thread; the others see each cell
  // change atomically. Returns an empty string, or why nothing changed: a corner not finite, an
  // empty box or one larger than 10 m, a box outside the map, one on the robot (its footprint's
  // circle grown by 5 cm), a name in use, or no box of that name.
  std::string place_box(const std::string& name, double min_x, double min_y, double max_x,
                        double max_y);
  std::string remove_box(const std::string& name);

 private:
  void write_imus(SimulatedBus& bus, double dt_since_last);
  void write_ultrasonics(SimulatedBus& bus);
  double joint_position(SimulatedBus& bus, const ServoOnBus* servo) const;
  double true_joint_position(SimulatedBus& bus, const ServoOnBus* servo) const;
  void load_arm(SimulatedBus& bus, double dt);

  const RobotBody body_;
  const BusDevices devices_;  // the pointers below point into it
  OccupancyMap map_;
  SimWorldOptions options_;
  MecanumPlant plant_;
  std::mt19937_64 rng_;
  std::array<const ServoOnBus*, 4> wheels_{};
  std::optional<std::uint8_t> body_imu_, head_imu_;
  const ServoOnBus* pan_ = nullptr;
  const ServoOnBus* tilt_ = nullptr;
  const ServoOnBus* roll_ = nullptr;
  std::vector<std::optional<std::uint8_t>> ultrasonics_;  // per mount
  std::array<const ServoOnBus*, 6> arm_joints_{};
  std::vector<const ServoOnBus*> grippers_;
  manipulator::JointVector arm_{};
  std::vector<double> gripper_width_;
  std::vector<double> squeeze_;         // per gripper, m, at the last step
  PriorityInheritingMutex push_mutex_;  // shared with the real-time serving thread
  manipulator::Wrench push_;
  double time_s_ = 0;
  double imu_phase_s_ = 0, ultrasonic_phase_s_ = 0;
  Twist2D last_imu_twist_;
  double last_pan_ = 0;
  double pan_angle_ = 0, tilt_angle_ = 0,
         roll_angle_ = 0;  // the head joints at the last IMU sample
  double heading_error_ = 0;
  std::array<double, 3> gyro_bias_{};
  bool was_colliding_ = false;
  std::vector<double> ultrasonic_m_;
  std::uint64_t collisions_ = 0;
  mutable PriorityInheritingMutex snapshot_mutex_;
  struct PlacedBox {
    std::string name;
    std::vector<std::size_t> cells;  // ix + iy·width
  };
  PriorityInheritingMutex boxes_mutex_;
  std::vector<PlacedBox> boxes_;
  std::vector<std::uint16_t> cover_;        // per cell, the boxes on it (allocated with the first)
  std::vector<OccupancyMap::Cell> before_;  // per cell, what it was before the first box
  Snapshot snapshot_;
};

}  // namespace mavi::sim
