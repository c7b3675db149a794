// mavi::Manipulator — the cylindrical arm and the grippers (library: arm_controller.hpp,
// gripper_control.hpp, arm_statics.hpp, tool_frame.hpp; the arm itself: its geometry and limits
// from the robot description, params/mavi.urdf, the rest from params/arm.yaml).
//
// Subscribes arm/pose_goal (geometry_msgs/PoseStamped in base_link), arm/joint_goal
// (sensor_msgs/JointState: names and positions of some arm joints), arm/twist
// (geometry_msgs/TwistStamped in base_link, teleoperation), arm/stop (std_msgs/Bool, true stops),
// <gripper>/command (mavi_msgs/GripperCommand) for each gripper of arm.yaml, joint_states and
// estop (the emergency stop, mavi/runtime/emergency_stop.hpp).
// Publishes joint_commands (position goals with the current limits, by joint name, to the DCM) at
// rate_hz, arm/wrench (geometry_msgs/WrenchStamped: the force and torque the surroundings exert on
// the tool point, in base_link axes) and arm/tool_pose (PoseStamped, measured) at rate_hz,
// arm/status (mavi_msgs/ArmStatus: latched, on change and at 10 Hz while moving),
// <gripper>/state (mavi_msgs/GripperState, on change and at 10 Hz). Torque is the DCM's
// (torque_on_start, dcm/torque), not this controller's.
//
// Safe by default: no joint data for joint_state_timeout_s while moving stops the arm where its
// setpoint is (the DCM holds it); a goal in another frame, with NaN, unknown joints or beyond the
// workspace is refused with its reason on arm/status and nothing moves.
//
// The emergency stop (estop true) stops the arm as arm/stop does: it holds its setpoint of now,
// the goal running is aborted ("emergency stop") and arm/status says holding. Until estop says
// false, every pose, joint and twist goal is refused ("emergency stop engaged", on arm/status;
// logged once per topic) and so is every gripper command (in the log). The grippers keep their
// goals: a gripper that holds an object goes on squeezing it at its capped current, since opening
// or going limp would drop the object, which is a hazard of its own (a tool onto a foot, a cup of
// tea); a gripper on its way finishes, at the force the command allowed (gripper_max_force_n at
// most).
// After the release the arm holds until the next goal: nothing resumes by itself.
#include <cmath>
#include <map>
#include <set>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/TwistStamped.hpp"
#include "geometry_msgs/msg/WrenchStamped.hpp"
#include "mavi/dcm/servo_info.hpp"
#include "mavi/manipulator/arm_controller.hpp"
#include "mavi/manipulator/gripper_control.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/Bool.hpp"

namespace mavi::manipulator {
namespace {

// Its topics, declared once: they create the endpoints and describe() lists them. The grippers'
// commands and states: one port each for all of them, filled with each gripper's role.
const auto kPoseGoal = subscribes<geometry_msgs::msg::PoseStamped>(
    "arm/pose_goal", Qos::reliable(10), "any", "base_link: a straight-line move of the tool");
const auto kJointGoal = subscribes<sensor_msgs::msg::JointState>(
    "arm/joint_goal", Qos::reliable(10), "any", "names and positions of arm joints");
const auto kTwist = subscribes<geometry_msgs::msg::TwistStamped>(
    "arm/twist", Qos::reliable(10), "100 Hz", "base_link: teleoperation of the tool");
const auto kStop =
    subscribes<std_msgs::msg::Bool>("arm/stop", Qos::reliable(10), "any", "true: hold here");
const auto kGripperCommand =
    subscribes<mavi_msgs::msg::GripperCommand>("<gripper>/command", Qos::reliable(10), "any",
                                               "each gripper of arm_file (gripper, base_gripper)");
const auto kJointStates = subscribes<sensor_msgs::msg::JointState>(
    "joint_states", Qos::sensor_data(), "100 Hz", "the arm's joints and the grippers");
const auto kEstop = obeys_emergency_stop(
    "true: the arm holds, its goal aborted; goals and gripper commands refused until false");
const auto kJointCommands = publishes<mavi_msgs::msg::JointCommand>(
    "joint_commands", Qos::reliable(10),
    "rate_hz while joint_states come; a gripper's goal when asked",
    "position goals with current limits");
const auto kWrench = publishes<geometry_msgs::msg::WrenchStamped>(
    "arm/wrench", Qos::sensor_data(), "rate_hz while joint_states come",
    "estimated, at the tool point, base_link axes");
const auto kToolPose = publishes<geometry_msgs::msg::PoseStamped>(
    "arm/tool_pose", Qos::sensor_data(), "rate_hz while joint_states come", "measured, base_link");
const auto kStatus =
    publishes<mavi_msgs::msg::ArmStatus>("arm/status", Qos::latched(1), "on change, 10 Hz moving",
                                         "latched: state, goal, progress, result and reason");
const auto kGripperState =
    publishes<mavi_msgs::msg::GripperState>("<gripper>/state", Qos::latched(1), "on change, 10 Hz",
                                            "latched: state, width, force, what it grasped");

bool in_base_link(const std::string& frame) { return frame.empty() || frame == "base_link"; }

// The arm, checked against the servos the DCM drives (the bus layout, through dcm::servo_info()):
// each joint and gripper must be a servo in current-based position mode (the compliance needs the
// Goal Current), the current limits must be within its Current Limit, and the statics' lead must
// be the lift servo's. The joints' position and velocity limits need no check: the DCM takes them
// from the same robot description.
void check_against_bus(const ArmDescription& arm, const std::string& bus_file,
                       const std::vector<double>& current_limits) {
  auto check = [&](const std::string& role, std::optional<double> current) {
    const auto servo = dcm::servo_info(bus_file, role);
    if (!servo)
      throw std::invalid_argument("arm joint '" + role + "' is not a servo of the bus layout " +
                                  bus_file);
    if (!servo->current_based_position) {
      throw std::invalid_argument(
          "arm joint '" + role +
          "' must run in current_based_position mode (the bus layout says otherwise)");
    }
    if (current && servo->max_current_a > 0 && *current > servo->max_current_a + 1e-9) {
      throw std::invalid_argument("current_limit_a " + std::to_string(*current) + " A for " + role +
                                  " is beyond its max_current " +
                                  std::to_string(servo->max_current_a) + " A in the bus layout");
    }
    return *servo;
  };
  for (std::size_t j = 0; j < 6; ++j) {
    const dcm::ServoInfo servo = check(arm.joint_names[j], current_limits[j]);
    if (j == 0 && std::abs(servo.lead_m_per_rev - arm.statics.lift_lead_m_per_rev) > 1e-12) {
      throw std::invalid_argument("statics.lift_lead_m_per_rev " +
                                  std::to_string(arm.statics.lift_lead_m_per_rev) +
                                  " is not the lift servo's lead_m_per_rev " +
                                  std::to_string(servo.lead_m_per_rev) + " in " + bus_file);
    }
  }
  for (const auto& g : arm.grippers) check(g.role, std::nullopt);
}

}  // namespace

class ManipulatorComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit ManipulatorComponent(ComponentContext& context);
  void on_start() override;

 private:
  struct Gripper {
    GripperController controller;
    bool send = false;
    std::string last_state;
    std::optional<double> last_seen;
    std::shared_ptr<Publisher<mavi_msgs::msg::GripperState>> state;
    std::shared_ptr<Subscription<mavi_msgs::msg::GripperCommand>> commands;
  };
  void cycle();
  void on_joint_states(const sensor_msgs::msg::JointState& m);
  void publish_status();
  void publish_gripper(Gripper& g);
  void refused(const char* topic, const std::optional<std::string>& why);
  // While the emergency stop is engaged: refuses what came on `topic` and says so (an arm goal on
  // arm/status as well); else false.
  bool refused_by_estop(const std::string& topic, bool arm_goal = true);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  ArmDescription arm_;
  ArmController controller_;
  std::vector<double> current_limits_;
  double joint_timeout_s_;
  std::vector<std::unique_ptr<Gripper>> grippers_;
  MeasuredJoints measured_;
  std::array<std::optional<double>, 6> seen_{};  // per arm joint: when last in joint_states
  std::map<std::string, std::size_t> joint_index_;
  std::uint64_t published_version_ = ~0ull;
  std::uint64_t cycles_ = 0, tenth_ = 10;  // cycles per 0.1 s
  bool warned_stale_ = false;
  bool estop_ = false;                    // estop: true engages, false releases; none: released
  std::set<std::string> estop_refusals_;  // topics refused during this engagement, logged once

  std::shared_ptr<Publisher<mavi_msgs::msg::JointCommand>> commands_;
  std::shared_ptr<Publisher<mavi_msgs::msg::ArmStatus>> status_;
  std::shared_ptr<Publisher<geometry_msgs::msg::WrenchStamped>> wrench_;
  std::shared_ptr<Publisher<geometry_msgs::msg::PoseStamped>> tool_pose_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> joints_sub_;
  std::shared_ptr<Subscription<geometry_msgs::msg::PoseStamped>> pose_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> joint_goal_sub_;
  std::shared_ptr<Subscription<geometry_msgs::msg::TwistStamped>> twist_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> stop_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> estop_sub_;
};

ComponentDescription ManipulatorComponent::describe() {
  ComponentDescription d;
  d.summary =
      "the arm: straight-line pose goals, joint goals, twist teleoperation, compliance and wrench "
      "estimate; the grippers";
  d.parameters
      .declare("arm_file", "arm.yaml",
               {.description = "the arm: motion limits, statics, the grippers' opening"})
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the arm's mount, links, joints and limits"})
      .declare("bus_file", "robot_bus.yaml",
               {.description = "bus layout, checked against the arm's joints"})
      .declare("rate_hz", 100.0,
               {.unit = "Hz", .description = "control rate", .min = 10, .max = 1000})
      // The lift's lead screw multiplies its torque into ~470 N/A. It needs 0.06 A for the arm's
      // weight and 0.27 A for its friction at full speed, and more for the rotor's acceleration
      // at a start; a cap of 1.5 A leaves that headroom (a lower one saturates at every start and
      // corrupts the force estimate) and stops the screw from pushing with more than ~550 N.
      .declare("current_limit_a", std::vector<double>{1.5, 3.0, 3.0, 2.5, 2.5, 2.0},
               {.unit = "A",
                .description = "Goal Current per arm joint (lift, θ1..θ5): the compliance",
                .min = 0.05,
                .max = 6.8})
      .declare("collision_force_n", 15.0,
               {.unit = "N",
                .description = "an estimated force at the tool above this stops a motion (the "
                               "lift's lead screw reads up to ~12 N of its own while moving)",
                .min = 1,
                .max = 500})
      .declare("collision_time_s", 0.05,
               {.unit = "s", .description = "for this long", .min = 0, .max = 1})
      .declare("twist_timeout_s", 0.2,
               {.unit = "s",
                .description = "teleoperation ends this long after the last twist",
                .min = 0.02,
                .max = 5})
      .declare("max_linear_speed", 0.2,
               {.unit = "m/s",
                .description = "of a teleop twist, capped as a whole",
                .min = 0.001,
                .max = 2})
      .declare("max_angular_speed", 1.0,
               {.unit = "rad/s", .description = "of a teleop twist", .min = 0.001, .max = 10})
      .declare(
          "servo_lag_s", 0.125,
          {.unit = "s",
           .description =
               "1/Kp of the servos' position loop: the velocity feedforward along a plan (0: none)",
           .min = 0,
           .max = 1})
      .declare("joint_state_timeout_s", 0.1,
               {.unit = "s",
                .description = "an arm joint silent this long stops a motion",
                .min = 0.02,
                .max = 5})
      .declare(
          "gripper_default_force_n", 20.0,
          {.unit = "N", .description = "squeeze when a command gives 0", .min = 0.5, .max = 200})
      .declare("gripper_max_force_n", 40.0,
               {.unit = "N",
                .description = "the most a command may ask for (within each gripper's max_current)",
                .min = 0.5,
                .max = 200});
  d.topics = {kPoseGoal.describe(), kJointGoal.describe(),      kTwist.describe(),
              kStop.describe(),     kGripperCommand.describe(), kJointStates.describe(),
              kEstop.describe(),    kJointCommands.describe(),  kWrench.describe(),
              kToolPose.describe(), kStatus.describe(),         kGripperState.describe()};
  return d;
}

ManipulatorComponent::ManipulatorComponent(ComponentContext& context)
    : Component(context),
      arm_(load_arm_description(find_params_file(params().get<std::string>("arm_file"), "arm_file"),
                                robot::RobotDescription::load(find_params_file(
                                    params().get<std::string>("urdf_file"), "urdf_file")))),
      controller_(
          arm_, ArmControllerOptions{.collision_force_n = params().get<double>("collision_force_n"),
                                     .collision_time_s = params().get<double>("collision_time_s"),
                                     .twist_timeout_s = params().get<double>("twist_timeout_s"),
                                     .max_linear_speed = params().get<double>("max_linear_speed"),
                                     .max_angular_speed = params().get<double>("max_angular_speed"),
                                     .servo_lag_s = params().get<double>("servo_lag_s")}),
      current_limits_(params().get<std::vector<double>>("current_limit_a")),
      joint_timeout_s_(params().get<double>("joint_state_timeout_s")) {
  if (current_limits_.size() != 6)
    throw std::invalid_argument("current_limit_a needs 6 values: lift, θ1, θ2, θ3, θ4, θ5");
  const std::string bus_file = find_params_file(params().get<std::string>("bus_file"), "bus_file");
  check_against_bus(arm_, bus_file, current_limits_);
  tenth_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::lround(params().get<double>("rate_hz") / 10)));
  for (std::size_t j = 0; j < 6; ++j) joint_index_[arm_.joint_names[j]] = j;

  commands_ = context.create_publisher(kJointCommands);
  status_ = context.create_publisher(kStatus);
  wrench_ = context.create_publisher(kWrench);
  tool_pose_ = context.create_publisher(kToolPose);

  GripperTuning tuning;
  tuning.default_force_n = params().get<double>("gripper_default_force_n");
  tuning.max_force_n = params().get<double>("gripper_max_force_n");
  if (tuning.default_force_n > tuning.max_force_n)
    throw std::invalid_argument("gripper_default_force_n is beyond gripper_max_force_n");
  for (const GripperSpec& spec : arm_.grippers) {
    // The most a command may ask must be within what the servo's Current Limit can give.
    const double amps =
        tuning.max_force_n * spec.metres_per_rad() / arm_.statics.torque_constant_nm_per_a;
    const auto servo = dcm::servo_info(bus_file, spec.role);
    if (servo && servo->max_current_a > 0 && amps > servo->max_current_a + 1e-9) {
      throw std::invalid_argument("gripper_max_force_n " + std::to_string(tuning.max_force_n) +
                                  " N needs " + std::to_string(amps) + " A on " + spec.role +
                                  ", beyond its max_current " +
                                  std::to_string(servo->max_current_a) + " A in the bus layout");
    }
    auto g = std::make_unique<Gripper>(Gripper{GripperController(spec, arm_.statics, tuning), false,
                                               "", std::nullopt, nullptr, nullptr});
    Gripper* raw = g.get();
    g->state = context.create_publisher(kGripperState, spec.role);
    g->commands = context.create_subscription(
        kGripperCommand,
        [this, raw](std::shared_ptr<const mavi_msgs::msg::GripperCommand> m) {
          if (refused_by_estop(raw->controller.spec().role + "/command", false)) return;
          GripperAction action;
          switch (m->action()) {
            case mavi_msgs::msg::GripperCommand_Constants::OPEN:
              action = GripperAction::kOpen;
              break;
            case mavi_msgs::msg::GripperCommand_Constants::CLOSE:
              action = GripperAction::kClose;
              break;
            case mavi_msgs::msg::GripperCommand_Constants::MOVE:
              action = GripperAction::kMove;
              break;
            default:
              log().warn(raw->controller.spec().role + "/command: unknown action " +
                         std::to_string(m->action()) + " refused");
              return;
          }
          if (const auto why = raw->controller.command(action, m->width(), m->max_force())) {
            log().warn(raw->controller.spec().role + "/command refused: " + *why);
            return;
          }
          raw->send = true;
          publish_gripper(*raw);
        },
        spec.role);
    grippers_.push_back(std::move(g));
  }

  joints_sub_ = context.create_subscription(
      kJointStates,
      [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) { on_joint_states(*m); });
  pose_sub_ = context.create_subscription(
      kPoseGoal, [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) {
        if (refused_by_estop("arm/pose_goal")) return;
        if (!in_base_link(m->header().frame_id())) {
          refused("arm/pose_goal",
                  "frame '" + m->header().frame_id() + "': pose goals are in base_link");
          return;
        }
        const auto& p = m->pose();
        const auto pose = arm_pose_from_base(
            arm_.mount, {p.position().x(), p.position().y(), p.position().z()},
            {p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z()});
        if (!pose) {
          refused("arm/pose_goal",
                  std::string("the pose has NaN or Inf, or its quaternion is not of unit length"));
          return;
        }
        refused("arm/pose_goal", controller_.pose_goal(*pose));
      });
  joint_goal_sub_ = context.create_subscription(
      kJointGoal, [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
        if (refused_by_estop("arm/joint_goal")) return;
        if (m->name().size() != m->position().size() || m->name().empty()) {
          refused("arm/joint_goal", std::string("needs one position per name"));
          return;
        }
        std::array<std::optional<double>, 6> goal{};
        for (std::size_t i = 0; i < m->name().size(); ++i) {
          const auto it = joint_index_.find(m->name()[i]);
          if (it == joint_index_.end()) {
            refused("arm/joint_goal", "'" + m->name()[i] + "' is not an arm joint");
            return;
          }
          goal[it->second] = m->position()[i];
        }
        refused("arm/joint_goal", controller_.joint_goal(goal));
      });
  twist_sub_ = context.create_subscription(
      kTwist, [this](std::shared_ptr<const geometry_msgs::msg::TwistStamped> m) {
        if (refused_by_estop("arm/twist")) return;
        if (!in_base_link(m->header().frame_id())) {
          refused("arm/twist", "frame '" + m->header().frame_id() + "': twists are in base_link");
          return;
        }
        const auto& t = m->twist();
        refused("arm/twist",
                controller_.twist(
                    to_arm_frame(arm_.mount, {t.linear().x(), t.linear().y(), t.linear().z()}),
                    to_arm_frame(arm_.mount, {t.angular().x(), t.angular().y(), t.angular().z()}),
                    now_s()));
      });
  stop_sub_ =
      context.create_subscription(kStop, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
        if (m->data()) controller_.stop("stop requested");
      });
  estop_sub_ =
      context.create_subscription(kEstop, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
        if (m->data() == estop_) return;
        estop_ = m->data();
        estop_refusals_.clear();
        if (estop_) {
          // arm/stop's path: the setpoint of now is held, the goal running is aborted.
          controller_.stop("emergency stop");
          log().warn("emergency stop: the arm holds; goals and gripper commands are refused");
        } else {
          log().info("emergency stop released: the arm holds until the next goal");
        }
      });
  context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { cycle(); });
}

void ManipulatorComponent::refused(const char* topic, const std::optional<std::string>& why) {
  if (!why) return;
  // A refused goal leaves a running one alone: the status says why, and so does the log.
  if (controller_.status().result != "rejected" || controller_.status().reason != *why)
    controller_.refuse(*why);
  log().warn(std::string(topic) + " refused: " + *why);
}

bool ManipulatorComponent::refused_by_estop(const std::string& topic, bool arm_goal) {
  if (!estop_) return false;
  const std::string why = "emergency stop engaged";
  if (arm_goal && (controller_.status().result != "rejected" || controller_.status().reason != why))
    controller_.refuse(why);
  // Once per topic: a twist comes at 100 Hz.
  if (estop_refusals_.insert(topic).second)
    log().warn(topic + " refused: " + why + " (said once until the release)");
  return true;
}

void ManipulatorComponent::on_start() { publish_status(); }

void ManipulatorComponent::on_joint_states(const sensor_msgs::msg::JointState& m) {
  const double now = now_s();
  const bool full = m.position().size() == m.name().size() &&
                    m.velocity().size() == m.name().size() && m.effort().size() == m.name().size();
  if (!full) return;  // the DCM always fills all three; anything else is not from it
  // The arm's reading is taken only when all six joints are in it: the DCM leaves out a joint
  // whose reply was lost, and an old velocity under a new stamp would be an acceleration the arm
  // never had (for the lift, 0.02 m/s² reads as 30 N at the tool).
  std::size_t arm_joints = 0;
  for (const auto& name : m.name()) arm_joints += joint_index_.count(name);
  const bool whole_arm = arm_joints == joint_index_.size();
  if (whole_arm) measured_.stamp = m.header().stamp().sec() + m.header().stamp().nanosec() * 1e-9;
  for (std::size_t i = 0; i < m.name().size(); ++i) {
    const auto it = joint_index_.find(m.name()[i]);
    if (it != joint_index_.end()) {
      seen_[it->second] = now;
      if (!whole_arm) continue;
      measured_.position[it->second] = m.position()[i];
      measured_.velocity[it->second] = m.velocity()[i];
      measured_.current[it->second] = m.effort()[i];
      continue;
    }
    for (auto& g : grippers_) {
      if (g->controller.spec().role == m.name()[i]) {
        g->controller.update(m.position()[i], m.velocity()[i], m.effort()[i],
                             g->last_seen ? std::clamp(now - *g->last_seen, 0.0, 0.1) : 0.0);
        g->last_seen = now;
      }
    }
  }
}

void ManipulatorComponent::cycle() {
  const double now = now_s();
  ++cycles_;
  std::string silent;
  bool waiting = false;  // for the DCM's first joint_states: nothing to say yet
  for (std::size_t j = 0; j < 6; ++j) {
    if (!seen_[j]) waiting = true;
    if (!seen_[j] || now - *seen_[j] > joint_timeout_s_)
      silent += (silent.empty() ? "" : ", ") + arm_.joint_names[j];
  }
  auto command = std::make_unique<mavi_msgs::msg::JointCommand>();
  stamp(command->header(), context().now(), "");
  command->mode(mavi_msgs::msg::JointCommand_Constants::MODE_POSITION);
  if (silent.empty()) {
    warned_stale_ = false;
    const auto setpoint = controller_.step(measured_, now);
    if (setpoint) {
      for (std::size_t j = 0; j < 6; ++j) {
        command->name().push_back(arm_.joint_names[j]);
        command->position().push_back((*setpoint)[j]);
        command->effort().push_back(current_limits_[j]);
      }
    }
    // The estimate, for the client's haptics.
    const Wrench& w = controller_.wrench();
    const Vec3 f = to_base_frame(arm_.mount, w.force), t = to_base_frame(arm_.mount, w.torque);
    auto wrench = std::make_unique<geometry_msgs::msg::WrenchStamped>();
    stamp(wrench->header(), context().now(), "base_link");
    wrench->wrench().force().x(f[0]);
    wrench->wrench().force().y(f[1]);
    wrench->wrench().force().z(f[2]);
    wrench->wrench().torque().x(t[0]);
    wrench->wrench().torque().y(t[1]);
    wrench->wrench().torque().z(t[2]);
    wrench_->publish(std::move(wrench));
    Vec3 position;
    Eigen::Quaterniond q;
    base_from_arm_pose(arm_.mount, controller_.measured_pose(), position, q);
    auto pose = std::make_unique<geometry_msgs::msg::PoseStamped>();
    stamp(pose->header(), context().now(), "base_link");
    pose->pose().position().x(position[0]);
    pose->pose().position().y(position[1]);
    pose->pose().position().z(position[2]);
    pose->pose().orientation().w(q.w());
    pose->pose().orientation().x(q.x());
    pose->pose().orientation().y(q.y());
    pose->pose().orientation().z(q.z());
    tool_pose_->publish(std::move(pose));
  } else if (!warned_stale_ && !waiting) {
    warned_stale_ = true;
    // The DCM holds the last goals; a motion must not go on blind. The last goal sent led the plan
    // by the servos' lag: hold at the setpoint itself instead.
    controller_.stop("no joint data from " + silent);
    log().warn("no joint data from " + silent + " for " + std::to_string(joint_timeout_s_) +
               " s: the arm holds");
    if (controller_.started()) {
      for (std::size_t j = 0; j < 6; ++j) {
        command->name().push_back(arm_.joint_names[j]);
        command->position().push_back(controller_.setpoint()[j]);
        command->effort().push_back(current_limits_[j]);
      }
    }
  }
  for (auto& g : grippers_) {
    if (g->send) {
      command->name().push_back(g->controller.spec().role);
      command->position().push_back(g->controller.goal_position());
      command->effort().push_back(g->controller.goal_current());
      g->send = false;
    }
    const std::string state = GripperController::to_string(g->controller.state());
    if (state != g->last_state || cycles_ % tenth_ == 0) publish_gripper(*g);
  }
  if (!command->name().empty()) commands_->publish(std::move(command));
  if (controller_.status_version() != published_version_ ||
      (controller_.status().state != "idle" && cycles_ % tenth_ == 0))
    publish_status();
}

void ManipulatorComponent::publish_status() {
  const ArmStatusView& s = controller_.status();
  // Refusals are logged where they are refused; here the ends of goals that ran.
  if (controller_.status_version() != published_version_ && !s.result.empty() &&
      s.result != "rejected") {
    const std::string line = "goal " + std::to_string(s.goal_id) + " (" + s.goal +
                             "): " + s.result + (s.reason.empty() ? "" : ": " + s.reason);
    if (s.result == "reached" || s.result == "stopped") {
      log().info(line);
    } else {
      log().warn(line);
    }
  }
  published_version_ = controller_.status_version();
  auto m = std::make_unique<mavi_msgs::msg::ArmStatus>();
  stamp(m->header(), context().now(), "base_link");
  m->state(s.state);
  m->goal(s.goal);
  m->goal_id(s.goal_id);
  m->progress(s.progress);
  m->result(s.result);
  m->reason(s.reason);
  status_->publish(std::move(m));
  context().diagnostics().set_value("state", s.state);
  context().diagnostics().set_value("last_result",
                                    s.result + (s.reason.empty() ? "" : ": " + s.reason));
}

void ManipulatorComponent::publish_gripper(Gripper& g) {
  const GripperController& c = g.controller;
  g.last_state = GripperController::to_string(c.state());
  auto m = std::make_unique<mavi_msgs::msg::GripperState>();
  // The gripper's link in params/mavi.urdf: its joint is named as its bus role, its link
  // <role>_link (gripper_link, base_gripper_link), so the state has a place on tf.
  stamp(m->header(), context().now(), c.spec().role + "_link");
  m->state(g.last_state);
  m->width(c.width());
  m->goal_width(c.goal_width());
  m->force(c.force());
  m->grasped(c.state() == GripperController::State::kGrasped);
  m->object_width(c.object_width().value_or(0.0));
  g.state->publish(std::move(m));
}

static const RegisterComponent<ManipulatorComponent> kRegistration{"mavi::Manipulator"};

}  // namespace mavi::manipulator
