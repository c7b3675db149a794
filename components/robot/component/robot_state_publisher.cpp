// mavi::RobotStatePublisher — the robot description on tf, as ROS 2's robot_state_publisher does.
// The maths is the library's (frame_transforms.hpp); this only turns it into messages.
//
// Reads       urdf_file         the URDF (params/mavi.urdf), at construction: a bad file stops the
//                               launch with an error naming it
// Publishes   robot_description std_msgs/String     latched: the URDF text, once
//             tf_static         tf2_msgs/TFMessage  latched: every fixed joint, in ONE message, at
//                                                   start (a late subscriber gets all of them)
//             tf                tf2_msgs/TFMessage  per joint_states: the movable joints it names,
//                                                   stamped with its stamp
// Subscribes  joint_states      sensor_msgs/JointState  (the DCM, 100 Hz)
// Diagnostics: joint_states taken, joints skipped for a NaN or infinite position, names ignored
// (no movable joint of the description), messages ignored (names and positions differ in number).
#include <cstdint>
#include <memory>

#include "mavi/robot/frame_transforms.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::robot {
namespace {

// Its topics, declared once: they create the endpoints and describe() lists them.
const auto kJointStates = subscribes<sensor_msgs::msg::JointState>(
    "joint_states", Qos::sensor_data(), "100 Hz", "the joints' positions");
const auto kTf = publishes<tf2_msgs::msg::TFMessage>("tf", Qos::reliable(100), "per joint_states",
                                                     "the movable joints it names, at its stamp");
const auto kTfStatic = publishes<tf2_msgs::msg::TFMessage>(
    "tf_static", Qos::latched(1), "latched, once", "every fixed joint, in one message");
const auto kRobotDescription = publishes<std_msgs::msg::String>(
    "robot_description", Qos::latched(1), "latched, once", "the URDF text");

geometry_msgs::msg::TransformStamped to_message(const FrameTransform& f) {
  geometry_msgs::msg::TransformStamped t;
  t.header().frame_id(f.parent);
  t.child_frame_id(f.child);
  const Eigen::Vector3d p = f.transform.translation();
  t.transform().translation().x(p.x());
  t.transform().translation().y(p.y());
  t.transform().translation().z(p.z());
  const Eigen::Quaterniond q(f.transform.linear());
  t.transform().rotation().w(q.w());
  t.transform().rotation().x(q.x());
  t.transform().rotation().y(q.y());
  t.transform().rotation().z(q.z());
  return t;
}

}  // namespace

class RobotStatePublisher : public Component {
 public:
  static ComponentDescription describe();
  explicit RobotStatePublisher(ComponentContext& context);
  void on_start() override;

 private:
  void on_joint_states(const sensor_msgs::msg::JointState& m);
  void update_diagnostics();

  const RobotDescription description_;
  std::shared_ptr<Publisher<std_msgs::msg::String>> description_pub_;
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_static_pub_, tf_pub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> joint_states_sub_;
  std::uint64_t joint_states_ = 0, non_finite_ = 0, unknown_ = 0, invalid_ = 0;
};

ComponentDescription RobotStatePublisher::describe() {
  ComponentDescription d;
  d.summary =
      "the robot description on tf: fixed joints on tf_static, movable ones from joint_states on "
      "tf, the URDF on robot_description";
  d.parameters.declare("urdf_file", "mavi.urdf",
                       {.description = "the robot description (URDF); relative: looked up in the "
                                       "working directory, then params/"});
  d.topics = {kJointStates.describe(), kTf.describe(), kTfStatic.describe(),
              kRobotDescription.describe()};
  return d;
}

RobotStatePublisher::RobotStatePublisher(ComponentContext& context)
    : Component(context),
      description_(RobotDescription::load(
          find_params_file(params().get<std::string>("urdf_file"), "urdf_file"))) {
  description_pub_ = context.create_publisher(kRobotDescription);
  tf_static_pub_ = context.create_publisher(kTfStatic);
  tf_pub_ = context.create_publisher(kTf);
  joint_states_sub_ = context.create_subscription(
      kJointStates,
      [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) { on_joint_states(*m); });
}

void RobotStatePublisher::on_start() {
  auto text = std::make_unique<std_msgs::msg::String>();
  text->data(description_.urdf_text());
  description_pub_->publish(std::move(text));
  auto fixed = std::make_unique<tf2_msgs::msg::TFMessage>();
  const Time now = context().now();
  for (const FrameTransform& f : fixed_frame_transforms(description_)) {
    fixed->transforms().push_back(to_message(f));
    write_time(fixed->transforms().back().header().stamp(), now);
  }
  log().info(str("'", description_.robot_name(), "' from ", description_.source(), ": ",
                 fixed->transforms().size(), " fixed frames on tf_static"));
  tf_static_pub_->publish(std::move(fixed));
  update_diagnostics();
}

void RobotStatePublisher::on_joint_states(const sensor_msgs::msg::JointState& m) {
  const JointStateTransforms moved = joint_state_transforms(description_, m.name(), m.position());
  ++joint_states_;
  non_finite_ += moved.non_finite;
  unknown_ += moved.unknown;
  if (moved.invalid) {
    if (invalid_++ % 100 == 0)
      log().warn(str("joint_states with ", m.name().size(), " names and ", m.position().size(),
                     " positions ignored"));
  }
  if (!moved.transforms.empty()) {
    auto tf = std::make_unique<tf2_msgs::msg::TFMessage>();
    for (const FrameTransform& f : moved.transforms) {
      tf->transforms().push_back(to_message(f));
      tf->transforms().back().header().stamp(m.header().stamp());
    }
    tf_pub_->publish(std::move(tf));
  }
  update_diagnostics();
}

void RobotStatePublisher::update_diagnostics() {
  Diagnostics& d = context().diagnostics();
  d.set_status(non_finite_ + invalid_ > 0 ? Diagnostics::Level::kWarn : Diagnostics::Level::kOk,
               non_finite_ + invalid_ > 0 ? "joint_states with NaN, infinite or unpaired positions"
                                          : "publishing");
  d.set_value("joint_states", static_cast<double>(joint_states_));
  d.set_value("skipped_non_finite", static_cast<double>(non_finite_));
  d.set_value("ignored_unknown", static_cast<double>(unknown_));
  d.set_value("ignored_invalid", static_cast<double>(invalid_));
}

static const RegisterComponent<RobotStatePublisher> kRegistration{"mavi::RobotStatePublisher"};

}  // namespace mavi::robot
