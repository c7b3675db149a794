#include "mavi/sim/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mavi/geometry/quaternion.hpp"

namespace mavi::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The rotation by `angle` about the x (0), y (1) or z (2) axis.
Eigen::Quaterniond about(double angle, int axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)));
}

std::int64_t clamp16(double v) { return std::clamp<std::int64_t>(std::llround(v), -32768, 32767); }

}  // namespace

SimWorld::SimWorld(RobotBody body, BusDevices devices, OccupancyMap map, SimWorldOptions options)
    : body_(std::move(body)),
      devices_(std::move(devices)),
      map_(std::move(map)),
      options_(options),
      plant_(body_.wheels, body_.footprint, options.slip, options.seed),
      rng_(options.seed * 7919 + 1) {
  // The body's joints and sensors, found on the bus by the description's names.
  for (std::size_t i = 0; i < 4; ++i) wheels_[i] = devices_.servo(body_.wheels.joints[i]);
  body_imu_ = devices_.sensor("body_imu");
  head_imu_ = devices_.sensor("head_imu");
  pan_ = devices_.servo(body_.head_joints[0]);
  tilt_ = devices_.servo(body_.head_joints[1]);
  roll_ = devices_.servo(body_.head_joints[2]);
  for (const auto& mount : body_.ultrasonics) ultrasonics_.push_back(devices_.sensor(mount.frame));
  ultrasonic_m_.assign(body_.ultrasonics.size(), 0.0);
  if (options_.arm) {
    for (std::size_t j = 0; j < 6; ++j) {
      arm_joints_[j] = devices_.servo(options_.arm->joint_names[j]);
      if (!arm_joints_[j]) {
        throw std::invalid_argument("the arm joint " + options_.arm->joint_names[j] +
                                    " is not a servo of the bus layout");
      }
    }
    for (const auto& g : options_.arm->grippers) {
      grippers_.push_back(devices_.servo(g.role));
      if (!grippers_.back())
        throw std::invalid_argument("the gripper " + g.role + " is not on the bus layout");
    }
    options_.gripper_objects.resize(grippers_.size(), 0.0);
    gripper_width_.resize(grippers_.size(), 0.0);
    squeeze_.resize(grippers_.size(), 0.0);
  }
  plant_.set_pose(options.start);
  if (!plant_.footprint_free(options.start, map_)) {
    throw std::invalid_argument("the start pose (" + std::to_string(options.start.x) + ", " +
                                std::to_string(options.start.y) +
                                ") puts the robot into an obstacle");
  }
  std::normal_distribution<double> bias(0.0, options.imu.gyro_bias_dps * kDeg);
  for (auto& b : gyro_bias_) b = bias(rng_);
  snapshot_.pose = options.start;
  snapshot_.ultrasonic_m = ultrasonic_m_;
}

double SimWorld::true_joint_position(SimulatedBus& bus, const ServoOnBus* servo) const {
  const auto counts = bus.true_position(servo->id);
  return counts ? servo->position(*counts) : 0.0;
}

void SimWorld::push_tool(const manipulator::Wrench& w) {
  std::lock_guard<PriorityInheritingMutex> lock(push_mutex_);
  push_ = w;
}

void SimWorld::load_arm(SimulatedBus& bus, double dt) {
  using namespace manipulator;
  const ArmDescription& arm = *options_.arm;
  for (std::size_t j = 0; j < 6; ++j) arm_[j] = true_joint_position(bus, arm_joints_[j]);
  Wrench push;
  {
    std::lock_guard<PriorityInheritingMutex> lock(push_mutex_);
    push = push_;
  }
  const JointVector gravity = gravity_forces(arm.statics, arm_),
                    pushed = joint_forces(arm.geometry, arm_, push);
  for (std::size_t j = 0; j < 6; ++j) {
    // The motor must hold −(τ_gravity + τ_push): that is the current the load draws, as the joint;
    // the bus's current is the motor's, mirrored for a mirrored mounting.
    const double joint_amps = -(gravity[j] + pushed[j]) * amps_per_unit_force(arm.statics, j);
    bus.set_load_current(arm_joints_[j]->id, arm_joints_[j]->direction * joint_amps);
  }
  for (std::size_t i = 0; i < grippers_.size(); ++i) {
    const GripperSpec& g = arm.grippers[i];
    const double q = true_joint_position(bus, grippers_[i]);
    gripper_width_[i] = g.width(q);
    const double object = options_.gripper_objects[i];
    const double squeeze = object > 0 ? std::max(0.0, object - gripper_width_[i]) : 0.0;
    const double rate = (squeeze - squeeze_[i]) / dt;
    squeeze_[i] = squeeze;
    // The pad pushes the fingers open (it never pulls them shut): a torque against closing, F ·
    // dw/dq.
    const double force = squeeze > 0 ? std::max(0.0, options_.object_stiffness_n_per_m * squeeze +
                                                         options_.object_damping_n_s_per_m * rate)
                                     : 0.0;
    const double closing = g.closed_position > g.open_position ? 1.0 : -1.0;
    const double joint_amps =
        closing * force * g.metres_per_rad() / arm.statics.torque_constant_nm_per_a;
    bus.set_load_current(grippers_[i]->id, grippers_[i]->direction * joint_amps);
  }
}

double SimWorld::joint_position(SimulatedBus& bus, const ServoOnBus* servo) const {
  if (!servo) return 0.0;
  const SimulatedDevice* d = bus.device(servo->id);
  return d ? servo->position(static_cast<double>(d->value("present_position"))) : 0.0;
}

void SimWorld::step(SimulatedBus& bus, std::chrono::nanoseconds dt_ns) {
  const double dt = std::chrono::duration<double>(dt_ns).count();
  if (dt <= 0) return;
  std::array<double, 4> wheel{};
  for (int i = 0; i < 4; ++i) {
    const SimulatedDevice* d = wheels_[i] ? bus.device(wheels_[i]->id) : nullptr;
    if (d) wheel[i] = wheels_[i]->velocity(static_cast<double>(d->value("present_velocity")));
  }
  plant_.step(wheel, dt, map_);
  const bool colliding = plant_.colliding();
  if (colliding && !was_colliding_) ++collisions_;
  was_colliding_ = colliding;
  for (const auto* w : wheels_) {
    if (w) bus.set_load_current(w->id, colliding ? options_.stall_current_a : 0.0);
  }
  if (options_.arm) load_arm(bus, dt);
  time_s_ += dt;
  imu_phase_s_ += dt;
  ultrasonic_phase_s_ += dt;
  if (imu_phase_s_ >= 0.01) {
    write_imus(bus, imu_phase_s_);
    imu_phase_s_ = std::fmod(imu_phase_s_, 0.01);
  }
  if (ultrasonic_phase_s_ >= 0.04) {
    write_ultrasonics(bus);
    ultrasonic_phase_s_ = std::fmod(ultrasonic_phase_s_, 0.04);
  }
  std::lock_guard<PriorityInheritingMutex> lock(snapshot_mutex_);
  snapshot_ = {time_s_,     plant_.pose(), plant_.twist(), colliding, collisions_,   pan_angle_,
               tilt_angle_, roll_angle_,   ultrasonic_m_,  arm_,      gripper_width_};
}

void SimWorld::write_imus(SimulatedBus& bus, double interval) {
  const Twist2D t = plant_.twist();
  // Body-frame acceleration of a frame that turns at ω: dv/dt + ω × v at the centre; at the IMU's
  // mount r, + α × r + ω × (ω × r) (in the plane: α (−r_y, r_x) − ω² r).
  const double alpha = (t.wz - last_imu_twist_.wz) / interval;
  const double rx = body_.body_imu_x, ry = body_.body_imu_y;
  const double ax =
      (t.vx - last_imu_twist_.vx) / interval - t.wz * t.vy - alpha * ry - t.wz * t.wz * rx;
  const double ay =
      (t.vy - last_imu_twist_.vy) / interval + t.wz * t.vx + alpha * rx - t.wz * t.wz * ry;
  last_imu_twist_ = t;
  std::normal_distribution<double> unit(0.0, 1.0);
  heading_error_ += options_.imu.heading_walk_dps * kDeg * std::sqrt(interval) * unit(rng_);
  const Eigen::Quaterniond body = quaternion_from_yaw(plant_.pose().yaw + heading_error_);
  const double pan = joint_position(bus, pan_);
  const double pan_rate = (pan - last_pan_) / interval;
  last_pan_ = pan;
  pan_angle_ = pan;
  tilt_angle_ = joint_position(bus, tilt_);
  roll_angle_ = joint_position(bus, roll_);
  auto write = [&](std::optional<std::uint8_t> id, const Eigen::Quaterniond& q, double wz) {
    SimulatedDevice* d = id ? bus.device(*id) : nullptr;
    if (!d) return;
    const double white = options_.imu.gyro_white_dps * kDeg;
    d->set_value("quaternion_w", clamp16(q.w() * 16384));
    d->set_value("quaternion_x", clamp16(q.x() * 16384));
    d->set_value("quaternion_y", clamp16(q.y() * 16384));
    d->set_value("quaternion_z", clamp16(q.z() * 16384));
    const double gyro[3] = {gyro_bias_[0] + white * unit(rng_), gyro_bias_[1] + white * unit(rng_),
                            wz + gyro_bias_[2] + white * unit(rng_)};
    const char* const gyro_items[3] = {"gyro_x", "gyro_y", "gyro_z"};
    for (int k = 0; k < 3; ++k)
      d->set_value(gyro_items[k], clamp16(gyro[k] / kDeg * 16));  // 1/16 °/s
    const double acc[3] = {ax + options_.imu.accel_white * unit(rng_),
                           ay + options_.imu.accel_white * unit(rng_),
                           options_.imu.accel_white * unit(rng_)};
    const char* const acc_items[3] = {"linear_acceleration_x", "linear_acceleration_y",
                                      "linear_acceleration_z"};
    for (int k = 0; k < 3; ++k) d->set_value(acc_items[k], clamp16(acc[k] * 100));  // 1/100 m/s²
    d->set_value("calibration_status", 0xFF);
  };
  write(body_imu_, body, t.wz);
  const Eigen::Quaterniond head =
      body * about(pan, 2) * about(tilt_angle_, 1) * about(roll_angle_, 0);
  write(head_imu_, head, t.wz + pan_rate);
}

void SimWorld::write_ultrasonics(SimulatedBus& bus) {
  const Pose2D& p = plant_.pose();
  const auto& u = options_.ultrasonic;
  std::normal_distribution<double> noise(0.0, u.noise);
  const double c = std::cos(p.yaw), sn = std::sin(p.yaw);
  for (std::size_t i = 0; i < ultrasonics_.size(); ++i) {
    SimulatedDevice* d = ultrasonics_[i] ? bus.device(*ultrasonics_[i]) : nullptr;
    if (!d) continue;
    // Each sensor looks out along its mount's x, from its mount.
    const robot::PlanarMount& m = body_.ultrasonics[i];
    const double heading = p.yaw + m.yaw;
    const double sx = p.x + c * m.x - sn * m.y, sy = p.y + sn * m.x + c * m.y;
    double nearest = u.max_range;
    for (int ray = 0; ray < 5; ++ray) {
      const double a = heading + u.field_of_view * (ray / 4.0 - 0.5);
      nearest = std::min(nearest, map_.raycast(sx, sy, a, u.max_range));
    }
    const double measured = nearest + noise(rng_);
    const bool echo = nearest < u.max_range && measured >= u.min_range;
    d->set_value("distance_mm",
                 echo ? std::clamp<std::int64_t>(std::llround(measured * 1000), 1, 65535) : 0);
    ultrasonic_m_[i] = echo ? measured : 0.0;
  }
}

SimWorld::Snapshot SimWorld::snapshot() const {
  std::lock_guard<PriorityInheritingMutex> lock(snapshot_mutex_);
  return snapshot_;
}

}  // namespace mavi::sim

namespace mavi::sim {

std::string SimWorld::place_box(const std::string& name, double min_x, double min_y, double max_x,
                                double max_y) {
  if (!std::isfinite(min_x) || !std::isfinite(min_y) || !std::isfinite(max_x) ||
      !std::isfinite(max_y))
    return "a corner is not finite";
  if (!(min_x < max_x) || !(min_y < max_y)) return "the box is empty (min must be below max)";
  if (max_x - min_x > 10 || max_y - min_y > 10) return "the box is larger than 10 m";
  const double r = map_.resolution();
  // The cells whose centres lie in the box (at least the one holding its centre).
  int x0 = static_cast<int>(std::ceil((min_x - map_.origin_x()) / r - 0.5)),
      x1 = static_cast<int>(std::floor((max_x - map_.origin_x()) / r - 0.5));
  int y0 = static_cast<int>(std::ceil((min_y - map_.origin_y()) / r - 0.5)),
      y1 = static_cast<int>(std::floor((max_y - map_.origin_y()) / r - 0.5));
  if (x1 < x0) x0 = x1 = static_cast<int>(std::floor(((min_x + max_x) / 2 - map_.origin_x()) / r));
  if (y1 < y0) y0 = y1 = static_cast<int>(std::floor(((min_y + max_y) / 2 - map_.origin_y()) / r));
  if (x0 < 0 || y0 < 0 || x1 >= map_.width() || y1 >= map_.height())
    return "the box is not inside the map";
  // On the robot: the box against the footprint's circumscribed circle, grown by 5 cm (the
  // pose moves on the bus's thread meanwhile: a little room for that).
  const Pose2D p = snapshot().pose;
  const double reach = std::hypot(body_.footprint.half_length, body_.footprint.half_width) + 0.05;
  const double nx = std::clamp(p.x, min_x, max_x), ny = std::clamp(p.y, min_y, max_y);
  if (std::hypot(p.x - nx, p.y - ny) < reach) return "the box would be on the robot";
  std::lock_guard<PriorityInheritingMutex> lock(boxes_mutex_);
  for (const PlacedBox& b : boxes_)
    if (b.name == name) return "a box named '" + name + "' is already in the world";
  // Per cell, how many boxes cover it and what it was before the first did: boxes may overlap,
  // and taking one out must not clear another.
  if (cover_.empty()) {
    cover_.assign(static_cast<std::size_t>(map_.width()) * map_.height(), 0);
    before_.assign(cover_.size(), OccupancyMap::Cell::kFree);
  }
  PlacedBox box{name, {}};
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * map_.width() + ix;
      if (cover_[i]++ == 0) before_[i] = map_.cell(ix, iy);
      box.cells.push_back(i);
      map_.set(ix, iy, OccupancyMap::Cell::kOccupied);
    }
  boxes_.push_back(std::move(box));
  return "";
}

std::string SimWorld::remove_box(const std::string& name) {
  std::lock_guard<PriorityInheritingMutex> lock(boxes_mutex_);
  for (auto it = boxes_.begin(); it != boxes_.end(); ++it) {
    if (it->name != name) continue;
    for (const std::size_t i : it->cells)
      if (--cover_[i] == 0)
        map_.set(static_cast<int>(i % map_.width()), static_cast<int>(i / map_.width()),
                 before_[i]);
    boxes_.erase(it);
    return "";
  }
  return "no box named '" + name + "' is in the world";
}

}  // namespace mavi::sim
