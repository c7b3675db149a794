#pragma once
// The simulated base: how the floor moves MAVI when its four Mecanum wheels turn.
//
// The geometry is the robot description's (robot::WheelBase: radius r, lx, ly; robot::Footprint).
// Wheel i sits at (x_i, y_i) in base_link (x forward, y left): front-left (lx, ly), front-right
// (lx, −ly), rear-left (−lx, ly), rear-right (−lx, −ly). Its rollers are at 45° to the wheel axle;
// at the ground contact the roller axis is a_i = (cos 45°, s_i sin 45°), with s = −1 for the
// front-left and rear-right wheels and s = +1 for the other two.
//
// A roller rolls freely across its own axis and cannot slide along it. The contact point is driven
// forward at r·ω_i by the wheel and moves with the hub at v_i = (v_x − ω y_i, v_y + ω x_i), so the
// velocity left to the roller, v_i − r ω_i x̂, must have no component along a_i:
//     (v_i − r ω_i x̂) · a_i = 0   ⇒   r ω_i = v_x + s_i v_y + ω (s_i x_i − y_i).
// Four wheels give four such equations in (v_x, v_y, ω). Wheels commanded consistently satisfy
// all four; otherwise the floor takes the twist that leaves the least squared slip, the
// least-squares solution of the four (this is not the locomotion controller's closed form, and
// deliberately so: the two are derived separately, so a sign error in one shows against the other).
//
// Slip: the achieved twist is scaled per axis by factors drawn from N(1, σ) and held for a
// correlation time (a roller skidding on a joint of the floor lasts a while, not a millisecond);
// strafing is less efficient than driving (lateral_efficiency). A pose whose footprint would
// overlap an obstacle is not taken: the robot stops there and reports the collision.
#include <array>
#include <random>

#include "mavi/geometry/pose2d.hpp"  // mavi::Pose2D (in the world), mavi::Twist2D (in base_link)
#include "mavi/robot/robot_description.hpp"
#include "mavi/sim/occupancy_map.hpp"

namespace mavi::sim {

struct SlipNoise {
  double linear = 0.0;              // σ of the forward and sideways factors
  double yaw = 0.0;                 // σ of the rotation factor
  double lateral_efficiency = 1.0;  // share of the sideways speed the rollers achieve
  double correlation_s = 0.2;       // a factor holds this long
};

class MecanumPlant {
 public:
  MecanumPlant(robot::WheelBase wheels, robot::Footprint footprint, SlipNoise slip,
               std::uint64_t seed);

  // The body twist the floor gives for wheel speeds (rad/s, positive rolls the robot forward;
  // order front-left, front-right, rear-left, rear-right), without slip.
  Twist2D floor_twist(const std::array<double, 4>& wheel_rad_s) const;

  // Advances by dt: the twist of the wheels, with slip, integrated exactly over dt (constant twist:
  // an arc of a circle). Returns false, leaving the pose, if the move would collide.
  bool step(const std::array<double, 4>& wheel_rad_s, double dt, const OccupancyMap& map);

  const Pose2D& pose() const { return pose_; }
  void set_pose(const Pose2D& p) { pose_ = p; }
  const Twist2D& twist() const {
    return twist_;
  }  // as achieved in the last step (zero on collision)
  bool colliding() const { return colliding_; }
  bool footprint_free(const Pose2D& p, const OccupancyMap& map) const;

 private:
  robot::WheelBase geometry_;
  robot::Footprint footprint_;
  SlipNoise slip_;
  std::mt19937_64 rng_;
  std::array<double, 3> factors_{1, 1, 1};
  double factor_age_s_ = 1e9;
  Pose2D pose_;
  Twist2D twist_;
  bool colliding_ = false;
};

}  // namespace mavi::sim
