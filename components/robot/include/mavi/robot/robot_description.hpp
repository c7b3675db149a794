#pragma once
// MAVI's robot description: the URDF (params/mavi.urdf) read once, strictly, into plain data.
// The one owner of the robot's geometry: joints and their limits, sensor mounts, the wheel base
// and the footprint. No middleware, no urdfdom in this header (it is read in the .cpp and dropped).
//
// What is derived, and from what:
//   - the wheel base: the four continuous joints on base_link whose child link has a cylinder
//     collision; the wheel radius is that cylinder's, lx and ly are half the distances between
//     the joint origins along x and y; the order front-left, front-right, rear-left, rear-right
//     comes from the signs of their positions. The four must sit symmetrically and share one
//     radius (the Mecanum kinematics assume it): anything else is an error naming the wheel;
//   - the footprint: base_link's collision box seen from above, which must be centred on
//     base_link in x and y (the collision monitor and the simulator assume it);
//   - a mount: the transform from base_link to a frame through fixed joints only.
// Errors (RobotDescriptionError) name the file and the joint, link or frame.
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace mavi::robot {

class RobotDescriptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };
const char* to_string(JointType type);

struct Joint {
  std::string name, parent, child;
  JointType type = JointType::kFixed;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // the child frame at q = 0, in parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, in the joint's own frame
  std::optional<double> lower, upper;  // position limits: rad, or m for a prismatic joint
  double velocity = 0;                 // rad/s or m/s; 0: none given
  double effort = 0;                   // N·m or N; 0: none given

  bool movable() const { return type != JointType::kFixed; }
  // parent -> child at joint position q (ignored for a fixed joint).
  Eigen::Isometry3d transform(double q) const;
};

// A frame's pose in base_link reduced to the plane: where it is and where its x axis points.
struct PlanarMount {
  std::string frame;
  double x = 0, y = 0, z = 0, yaw = 0;
};

struct WheelBase {
  double wheel_radius = 0;            // m
  double lx = 0, ly = 0;              // m: half the wheelbase (x), half the track (y)
  std::array<std::string, 4> joints;  // front-left, front-right, rear-left, rear-right
  double max_wheel_velocity = 0;      // rad/s: the smallest of the four limits; 0: none
};

struct Footprint {
  double half_length = 0, half_width = 0;  // m, about base_link
};

class RobotDescription {
 public:
  // Reads a URDF file; `parse` the same from text, `source` naming it in errors.
  static RobotDescription load(const std::string& path);
  static RobotDescription parse(const std::string& urdf_text, const std::string& source);

  const std::string& robot_name() const { return robot_name_; }
  const std::string& urdf_text() const { return urdf_text_; }
  const std::string& source() const { return source_; }
  const std::string& root_frame() const { return root_; }  // base_link

  const std::vector<Joint>& joints() const { return joints_; }
  const Joint* find_joint(const std::string& name) const;
  const Joint& joint(const std::string& name) const;  // or an error naming it and the file
  // The joint's limits; an error if it has none (a continuous joint) or no such joint.
  std::pair<double, double> position_limits(const std::string& joint_name) const;

  bool has_frame(const std::string& frame) const;
  std::vector<std::string> frames() const;  // every link, base_link first

  // base_link -> frame through fixed joints only; an error if the way passes a movable joint.
  Eigen::Isometry3d fixed_transform(const std::string& frame) const;
  // base_link -> frame with the movable joints on the way at position(joint name).
  Eigen::Isometry3d transform(const std::string& frame,
                              const std::function<double(const std::string&)>& position) const;
  // fixed_transform() in the plane; an error if the frame is tilted (roll or pitch not zero).
  PlanarMount planar_mount(const std::string& frame) const;
  // The joints from base_link down to frame, base_link's first.
  std::vector<const Joint*> chain(const std::string& frame) const;

  const WheelBase& wheel_base() const;  // an error if the description has no Mecanum base
  const Footprint& footprint() const { return footprint_; }
  // The frames named <prefix><n>, n = 0, 1, ... without a gap, as planar mounts.
  std::vector<PlanarMount> numbered_mounts(const std::string& prefix) const;

 private:
  RobotDescription() = default;
  void derive(const std::map<std::string, double>& cylinder_radius,
              const std::optional<std::array<double, 6>>& base_box);
  [[noreturn]] void fail(const std::string& what) const;

  std::string robot_name_, urdf_text_, source_, root_;
  std::vector<Joint> joints_;
  std::vector<std::string> links_;
  std::map<std::string, std::size_t> joint_to_child_;  // child link -> index of its joint
  std::optional<WheelBase> wheel_base_;
  Footprint footprint_;
};

}  // namespace mavi::robot
