// mavi::Ptru — the pan-tilt-roll head following the user's HMD (library: head_mapping.hpp,
// head_prediction.hpp, latency_estimator.hpp).
//
// Subscribes hmd/orientation (geometry_msgs/QuaternionStamped: the HMD's orientation relative to
// the robot's body, frame base_link, stamped when the HMD measured it), joint_states (the PTRU's
// joints), headset/downlink_latency (std_msgs/Float64: camera capture to display, as the
// client measures it) and estop (the emergency stop, mavi/runtime/emergency_stop.hpp). Publishes
// joint_commands (ptru_pan, ptru_tilt, ptru_roll) and ptru/state (mavi_msgs/PtruState) at rate_hz.
//
// Each cycle the head is pointed where the HMD will be when the picture taken now is shown:
// the prediction's horizon is the newest sample's age (uplink) + the servos' delay (measured
// online from commands and joint states) + the downlink the client reports — the motion-to-photon
// delay. No HMD sample for hmd_timeout_s: the head holds where it is (a dropped link must not
// leave it sweeping). NaN or degenerate quaternions and other frames are refused and counted.
// The emergency stop (estop true) holds the head too: one goal at the angles measured then (the
// last goal sent leads the head, so holding that would let it move on), and nothing more until
// estop says false; then it follows the HMD again, whose samples it has gone on taking meanwhile.
#include <cmath>
#include <tuple>

#include "geometry_msgs/msg/QuaternionStamped.hpp"
#include "mavi/geometry/time_conversions.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/ptru/head_prediction.hpp"
#include "mavi/ptru/latency_estimator.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi_msgs/msg/JointCommand.hpp"
#include "mavi_msgs/msg/PtruState.hpp"
#include "sensor_msgs/msg/JointState.hpp"
#include "std_msgs/msg/Float64.hpp"

namespace mavi::ptru {
namespace {

constexpr const char* kJoints[3] = {"ptru_pan", "ptru_tilt", "ptru_roll"};

// Its topics, declared once: they create the endpoints and describe() lists them.
const auto kHmd = subscribes<geometry_msgs::msg::QuaternionStamped>(
    "hmd/orientation", Qos::sensor_data(), "60-90 Hz", "base_link, stamped at measurement");
const auto kJointStates = subscribes<sensor_msgs::msg::JointState>(
    "joint_states", Qos::sensor_data(), "100 Hz", "the PTRU joints");
const auto kDownlink = subscribes<std_msgs::msg::Float64>(
    "headset/downlink_latency", Qos::reliable(5), "1 Hz", "capture to display, from the client");
const auto kEstop = obeys_emergency_stop("true: the head holds where it is until false");
// Only while following: a head that holds (no HMD for hmd_timeout_s) sends nothing; one held by
// the emergency stop, its hold goal once.
const auto kJointCommands = publishes<mavi_msgs::msg::JointCommand>(
    "joint_commands", Qos::reliable(10),
    "rate_hz while following the HMD; once on an emergency stop", "ptru_pan, ptru_tilt, ptru_roll");
const auto kState = publishes<mavi_msgs::msg::PtruState>(
    "ptru/state", Qos::sensor_data(), "rate_hz", "angles, orientations, errors, latencies");

template <class Q>
void write(Q& out, const Eigen::Quaterniond& q) {
  out.w(q.w());
  out.x(q.x());
  out.y(q.y());
  out.z(q.z());
}

}  // namespace

class PtruComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit PtruComponent(ComponentContext& context);

 private:
  void cycle();
  void send(const PtruAngles& angles);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  PtruLimits limits_;
  std::unique_ptr<HeadPredictor> predictor_;
  std::string predictor_name_;
  LatencyEstimator servo_delay_;
  double fixed_latency_s_, hmd_timeout_s_, default_servo_s_, default_downlink_s_;
  std::optional<double> downlink_s_;
  std::optional<double> last_sample_received_;
  Eigen::Quaterniond requested_ = Eigen::Quaterniond::Identity();
  std::optional<PtruAngles> measured_;
  PtruAngles commanded_;
  bool holding_ = true;
  bool estop_ = false;  // estop: true engages, false releases; none received: released
  std::uint64_t refused_ = 0, cycles_ = 0;

  std::shared_ptr<Publisher<mavi_msgs::msg::JointCommand>> commands_;
  std::shared_ptr<Publisher<mavi_msgs::msg::PtruState>> state_;
  std::shared_ptr<Subscription<geometry_msgs::msg::QuaternionStamped>> hmd_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> joints_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Float64>> downlink_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::Bool>> estop_sub_;
};

ComponentDescription PtruComponent::describe() {
  ComponentDescription d;
  d.summary =
      "the pan-tilt-roll head: follows the HMD, pointed where the head will be when the picture is "
      "shown";
  d.parameters
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the PTRU joints' limits"})
      .declare("rate_hz", 100.0,
               {.unit = "Hz", .description = "command rate", .min = 10, .max = 1000})
      .declare("predictor", "linear",
               {.description = "head-motion predictor",
                .choices = {"hold", "constant_velocity", "damped_velocity", "linear"}})
      .declare("predictor_file", "head_predictor.yaml",
               {.description = "the linear predictor's coefficients"})
      .declare("knee", 0.1,
               {.description = "share of each joint's range where the saturation bends",
                .min = 0,
                .max = 0.5})
      .declare("fixed_latency_s", 0.0,
               {.unit = "s",
                .description = "motion-to-photon delay to compensate (0: measured online)",
                .min = 0,
                .max = 1})
      .declare(
          "default_servo_latency_s", 0.08,
          {.unit = "s", .description = "until the servos' delay is measured", .min = 0, .max = 1})
      .declare("default_downlink_latency_s", 0.05,
               {.unit = "s", .description = "until the client reports it", .min = 0, .max = 1})
      .declare("hmd_timeout_s", 0.5,
               {.unit = "s",
                .description = "no HMD sample for this long: hold",
                .min = 0.05,
                .max = 10});
  d.topics = {kHmd.describe(),   kJointStates.describe(),   kDownlink.describe(),
              kEstop.describe(), kJointCommands.describe(), kState.describe()};
  return d;
}

PtruComponent::PtruComponent(ComponentContext& context)
    : Component(context),
      predictor_name_(params().get<std::string>("predictor")),
      fixed_latency_s_(params().get<double>("fixed_latency_s")),
      hmd_timeout_s_(params().get<double>("hmd_timeout_s")),
      default_servo_s_(params().get<double>("default_servo_latency_s")),
      default_downlink_s_(params().get<double>("default_downlink_latency_s")) {
  // The joints' limits are the robot description's (the DCM holds the servos to the same).
  const robot::RobotDescription robot = robot::RobotDescription::load(
      find_params_file(params().get<std::string>("urdf_file"), "urdf_file"));
  double* lower[3] = {&limits_.lower.pan, &limits_.lower.tilt, &limits_.lower.roll};
  double* upper[3] = {&limits_.upper.pan, &limits_.upper.tilt, &limits_.upper.roll};
  for (int k = 0; k < 3; ++k) std::tie(*lower[k], *upper[k]) = robot.position_limits(kJoints[k]);
  limits_.knee = params().get<double>("knee");
  PredictorParams p;
  if (predictor_name_ == "linear")
    p.linear = load_linear_predictor(
        find_params_file(params().get<std::string>("predictor_file"), "predictor_file"));
  predictor_ = make_predictor(predictor_name_, p);

  commands_ = context.create_publisher(kJointCommands);
  state_ = context.create_publisher(kState);
  hmd_sub_ = context.create_subscription(
      kHmd, [this](std::shared_ptr<const geometry_msgs::msg::QuaternionStamped> m) {
        const auto& q = m->quaternion();
        const Eigen::Quaterniond quat{q.w(), q.x(), q.y(), q.z()};
        const std::string& frame = m->header().frame_id();
        if ((!frame.empty() && frame != "base_link") || !command_for(quat, limits_)) {
          if (refused_++ % 100 == 0) {
            log().warn("hmd/orientation refused (" + std::to_string(refused_) + " so far): " +
                       (frame.empty() || frame == "base_link"
                            ? "NaN or not a rotation"
                            : "frame '" + frame + "', not base_link"));
          }
          this->context().diagnostics().set_value("refused_orientations",
                                                  static_cast<double>(refused_));
          return;
        }
        const std::uint64_t before = predictor_->rejected();
        predictor_->add(seconds(m->header().stamp()), quat);
        if (predictor_->rejected() != before) return;  // out of order: a late duplicate
        requested_ = canonical(quat);
        last_sample_received_ = now_s();
      });
  joints_sub_ = context.create_subscription(
      kJointStates, [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
        std::array<std::optional<double>, 3> a;
        for (std::size_t i = 0; i < m->name().size() && i < m->position().size(); ++i) {
          for (std::size_t k = 0; k < 3; ++k) {
            if (m->name()[i] == kJoints[k]) a[k] = m->position()[i];
          }
        }
        if (!a[0] || !a[1] || !a[2]) return;
        measured_ = PtruAngles{*a[0], *a[1], *a[2]};
        servo_delay_.measured(seconds(m->header().stamp()), {*a[0], *a[1], *a[2]});
      });
  downlink_sub_ = context.create_subscription(
      kDownlink, [this](std::shared_ptr<const std_msgs::msg::Float64> m) {
        if (std::isfinite(m->data()) && m->data() >= 0 && m->data() < 2.0) downlink_s_ = m->data();
      });
  estop_sub_ =
      context.create_subscription(kEstop, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
        if (m->data() == estop_) return;
        estop_ = m->data();
        if (!estop_) {
          log().info("emergency stop released: the head follows the HMD again");
          return;
        }
        holding_ = true;
        if (measured_) {
          commanded_ = *measured_;
          send(commanded_);
        }
        log().warn("emergency stop: the head holds until it is released");
      });
  context.create_timer(from_seconds(1.0 / params().get<double>("rate_hz")), [this] { cycle(); });
}

void PtruComponent::cycle() {
  const double now = now_s();
  ++cycles_;
  if (cycles_ % 100 == 0) servo_delay_.update();
  const double servo = servo_delay_.estimate().value_or(default_servo_s_);
  const double downlink = downlink_s_.value_or(default_downlink_s_);
  const bool fresh =
      !estop_ && last_sample_received_ && now - *last_sample_received_ <= hmd_timeout_s_;
  double uplink = 0, latency = 0;
  Eigen::Quaterniond target = orientation_of(commanded_);
  if (fresh && !predictor_->empty()) {
    // The newest sample's age on this clock (the hosts' clocks are to be synchronized, chrony or
    // PTP; an unsynchronized age is clamped to something plausible rather than trusted).
    uplink = std::clamp(now - predictor_->last_time(), 0.0, 0.5);
    latency = fixed_latency_s_ > 0 ? fixed_latency_s_ : uplink + servo + downlink;
    target = predictor_->predict(fixed_latency_s_ > 0 ? fixed_latency_s_ : latency);
    holding_ = false;
  } else if (!holding_) {  // (an emergency stop has set it already)
    holding_ = true;
    if (measured_) commanded_ = *measured_;
    log().warn("no HMD orientation for " + std::to_string(hmd_timeout_s_) + " s: the head holds");
  }
  const auto command = command_for(target, limits_, measured_.value_or(commanded_));
  if (!holding_ && command) {
    commanded_ = command->angles;
    send(commanded_);
    // (Not the emergency stop's hold: a step back to where the head is says nothing of its delay.)
    servo_delay_.command(now, {commanded_.pan, commanded_.tilt, commanded_.roll});
  }
  auto s = std::make_unique<mavi_msgs::msg::PtruState>();
  stamp(s->header(), context().now(), "base_link");
  write(s->requested(), requested_);
  write(s->commanded(), orientation_of(commanded_));
  const PtruAngles actual = measured_.value_or(commanded_);
  write(s->actual(), orientation_of(actual));
  s->pan(actual.pan);
  s->tilt(actual.tilt);
  s->roll(actual.roll);
  s->view_error(view_angle(requested_, orientation_of(actual)));
  s->limit_error(command ? command->view_error : 0.0);
  s->latency(latency);
  s->uplink_latency(uplink);
  s->servo_latency(servo);
  s->downlink_latency(downlink);
  s->predictor(predictor_name_);
  state_->publish(std::move(s));
}

void PtruComponent::send(const PtruAngles& a) {
  auto m = std::make_unique<mavi_msgs::msg::JointCommand>();
  stamp(m->header(), context().now(), "");
  m->mode(mavi_msgs::msg::JointCommand_Constants::MODE_POSITION);
  m->name({kJoints[0], kJoints[1], kJoints[2]});
  m->position({a.pan, a.tilt, a.roll});
  commands_->publish(std::move(m));
}

static const RegisterComponent<PtruComponent> kRegistration{"mavi::Ptru"};

}  // namespace mavi::ptru
