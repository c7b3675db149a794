#include "dcm_component.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "mavi/dcm/sensor_decoding.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/stamp.hpp"

namespace mavi::dcm {

struct DcmComponent::Connection {
  serial::SerialPort port;
  BusMaster master;
  BusCycle cycle;
  Connection(const std::string& path, const BusLayout& layout, const JointLimitsByName& limits,
             const BusCycleOptions& options)
      : port(path, layout.baud), master(port), cycle(master, layout, limits, options) {}
};

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string format(double v, int precision = 3) {
  std::ostringstream out;
  out.precision(precision);
  out << std::fixed << v;
  return out.str();
}

std::int64_t s32(const std::vector<std::uint8_t>& data, std::size_t offset) {
  return static_cast<std::int32_t>(get_le(data, offset, 4));
}

std::int64_t s16(const std::vector<std::uint8_t>& data, std::size_t offset) {
  return static_cast<std::int16_t>(get_le(data, offset, 2));
}

// Channels of the force module, in the order of its table (SENSOR_MODULES.md).
const char* const kForceChannels[8] = {"front_left_wheel",
                                       "front_right_wheel",
                                       "rear_left_wheel",
                                       "rear_right_wheel",
                                       "lift",
                                       "shoulder",
                                       "elbow",
                                       "gripper"};

// Its topics, declared once: describe() lists these, the constructor creates them.
const auto kJointStates = publishes<sensor_msgs::msg::JointState>(
    "joint_states", Qos::sensor_data(), "rate_hz",
    "joints with fresh data; effort = motor current [A], signed as the joint (positive drives it "
    "positive)");
const auto kBodyImu = publishes<sensor_msgs::msg::Imu>("imu/body", Qos::sensor_data(), "100 Hz",
                                                       "body IMU module (BNO055)");
const auto kHeadImu = publishes<sensor_msgs::msg::Imu>("imu/head", Qos::sensor_data(), "100 Hz",
                                                       "head IMU module (BNO055)");
// One per ultrasonic module of the bus layout (its role ultrasonic_<n>), whichever it has.
const auto kRange =
    publishes<sensor_msgs::msg::Range>("range/ultrasonic_<n>", Qos::sensor_data(), "25 Hz each",
                                       "ultrasonic module n (robot_bus.yaml: n = 0..11)")
        .when("when bus_file has ultrasonic modules, one each");
const auto kForces = publishes<mavi_msgs::msg::ForceReadings>("dcm/forces", Qos::sensor_data(),
                                                              "100 Hz", "force sensing module [N]");
const auto kTorqueEnabled = publishes<std_msgs::msg::Bool>(
    "dcm/torque_enabled", Qos::latched(1), "on command",
    "latched: torque as the bus took it; off until the bus is up, then on if torque_on_start, "
    "else off until dcm/torque asks; a change the bus refused leaves what the servos are in");
const auto kWheelsDriven = publishes<std_msgs::msg::Bool>(
    "dcm/wheels_driven", Qos::latched(1), "on change",
    "latched: every wheel there with torque on; while not, every wheel holds still");
const auto kDiagnostics = publishes<diagnostic_msgs::msg::DiagnosticArray>(
    "diagnostics", Qos::reliable(10), "1 Hz", "one status per bus device");
const auto kJointCommands = subscribes<mavi_msgs::msg::JointCommand>(
    "joint_commands", Qos::reliable(10), "any", "goals by joint name, SI units");
const auto kTorque = subscribes<std_msgs::msg::Bool>("dcm/torque", Qos::reliable(10), "on command",
                                                     "torque on (holding) / off");

// The joints' limits, from a description whose every wheel the layout drives (joint_limits.hpp).
JointLimitsByName checked_limits(const BusLayout& layout, const std::string& urdf_file) {
  const auto robot = robot::RobotDescription::load(urdf_file);
  JointLimitsByName limits = joint_limits(layout, robot);
  require_wheel_servos(layout, robot);
  return limits;
}

}  // namespace

ComponentDescription DcmComponent::describe() {
  ComponentDescription d;
  d.summary =
      "Device Communication Manager: drives MAVI's Dynamixel bus (servos and sensor modules) at "
      "100 Hz";
  d.parameters
      .declare("bus_file", "robot_bus.yaml",
               {.description = "bus layout (params/ is searched after the working directory)"})
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the joints' limits and the wheels bus_file must "
                               "drive (params/ is searched after the working directory)"})
      .declare("port", "/tmp/mavi_bus",
               {.description =
                    "serial port: the USB-TTL adapter (/dev/ttyUSB0) or the simulated bus's link"})
      .declare("rate_hz", 100.0,
               {.unit = "Hz", .description = "bus cycle rate", .min = 1, .max = 1000})
      .declare("reply_timeout_us", 1500,
               {.unit = "us",
                .description = "wait for each reply (add the adapter's latency timer)",
                .min = 100,
                .max = 100000})
      .declare("return_delay_us", 0,
               {.unit = "us",
                .description = "Return Delay Time written to every device (2 us steps)",
                .min = 0,
                .max = 508})
      .declare("ultrasonic_per_cycle", 3,
               {.description = "ultrasonic modules read per cycle, in turn", .min = 0, .max = 12})
      .declare("command_timeout_s", 0.2,
               {.unit = "s",
                .description = "wheels stop when no velocity command came for this long",
                .min = 0.01,
                .max = 10})
      .declare(
          "bus_watchdog_ms", 100,
          {.unit = "ms",
           .description =
               "servos stop by themselves when the DCM is silent this long (20 ms steps, 0: off)",
           .min = 0,
           .max = 2540})
      .declare(
          "missing_after", 10,
          {.description = "consecutive timeouts before a device is missing", .min = 1, .max = 1000})
      .declare(
          "probe_period_s", 1.0,
          {.unit = "s", .description = "ping a missing device this often", .min = 0.01, .max = 60})
      .declare(
          "reconnect_period_s", 1.0,
          {.unit = "s", .description = "retry a serial port that is gone", .min = 0.1, .max = 60})
      .declare("torque_on_start", false,
               {.description = "switch torque on after start-up (holding where each joint is); "
                               "off: until dcm/torque asks"})
      .declare(
          "ultrasonic_field_of_view", 0.52,
          {.unit = "rad", .description = "cone of the ultrasonic sensors", .min = 0.01, .max = 3.1})
      .declare("ultrasonic_min_range", 0.02,
               {.unit = "m", .description = "closest distance measured", .min = 0, .max = 1})
      .declare("ultrasonic_max_range", 5.0,
               {.unit = "m", .description = "farthest distance measured", .min = 0.1, .max = 20});
  d.topics = {kJointStates.describe(),  kBodyImu.describe(),     kHeadImu.describe(),
              kRange.describe(),        kForces.describe(),      kTorqueEnabled.describe(),
              kWheelsDriven.describe(), kDiagnostics.describe(), kJointCommands.describe(),
              kTorque.describe()};
  return d;
}

DcmComponent::DcmComponent(ComponentContext& context)
    : Component(context),
      layout_(load_bus_layout(find_params_file(params().get<std::string>("bus_file"), "bus_file"))),
      limits_(checked_limits(
          layout_, find_params_file(params().get<std::string>("urdf_file"), "urdf_file"))),
      port_path_(params().get<std::string>("port")),
      torque_on_start_(params().get<bool>("torque_on_start")),
      torque_wanted_(torque_on_start_) {
  options_.period = from_seconds(1.0 / params().get<double>("rate_hz"));
  options_.reply_timeout =
      std::chrono::microseconds(params().get<std::int64_t>("reply_timeout_us"));
  options_.return_delay_units =
      static_cast<std::uint8_t>(params().get<std::int64_t>("return_delay_us") / 2);
  options_.plan.ultrasonic_per_cycle =
      static_cast<std::size_t>(params().get<std::int64_t>("ultrasonic_per_cycle"));
  options_.command_timeout = from_seconds(params().get<double>("command_timeout_s"));
  options_.missing_after = params().get<int>("missing_after");
  options_.bus_watchdog = std::chrono::milliseconds(params().get<std::int64_t>("bus_watchdog_ms"));
  options_.probe_period = from_seconds(params().get<double>("probe_period_s"));
  last_counter_.resize(layout_.devices.size());
  // What the 100 Hz publishing needs per device, worked out once.
  for (const DeviceSpec& spec : layout_.devices) {
    conversions_.push_back(spec.is_servo() ? std::optional<JointConversion>(
                                                 JointConversion(spec, limits_of(limits_, spec)))
                                           : std::nullopt);
    range_index_.push_back(spec.role.rfind("ultrasonic_", 0) == 0 ? std::stoi(spec.role.substr(11))
                                                                  : -1);
  }
  ultrasonic_fov_ = params().get<double>("ultrasonic_field_of_view");
  ultrasonic_min_ = params().get<double>("ultrasonic_min_range");
  ultrasonic_max_ = params().get<double>("ultrasonic_max_range");

  joint_states_ = context.create_publisher(kJointStates);
  body_imu_ = context.create_publisher(kBodyImu);
  head_imu_ = context.create_publisher(kHeadImu);
  for (const DeviceSpec& spec : layout_.devices) {
    if (spec.role.rfind("ultrasonic_", 0) == 0) {
      const auto index = static_cast<std::size_t>(std::stoi(spec.role.substr(11)));
      if (ranges_.size() <= index) ranges_.resize(index + 1);
      ranges_[index] = context.create_publisher(kRange, spec.role.substr(11));
    }
  }
  forces_ = context.create_publisher(kForces);
  torque_state_ = context.create_publisher(kTorqueEnabled);
  wheels_driven_ = context.create_publisher(kWheelsDriven);
  diagnostics_ = context.create_publisher(kDiagnostics);
  commands_ = context.create_subscription(
      kJointCommands,
      [this](std::shared_ptr<const mavi_msgs::msg::JointCommand> m) { on_command(*m); });
  torque_commands_ = context.create_subscription(
      kTorque, [this](std::shared_ptr<const std_msgs::msg::Bool> m) { on_torque(m->data()); });
  timer_ = context.create_timer(options_.period, [this] { cycle(); });
}

DcmComponent::~DcmComponent() = default;

void DcmComponent::log_events(const std::vector<std::string>& events, bool as_error) {
  for (const auto& e : events) as_error ? log().error(e) : log().warn(e);
}

bool DcmComponent::connect() {
  try {
    connection_ = std::make_unique<Connection>(port_path_, layout_, limits_, options_);
  } catch (const serial::SerialError& e) {
    if (!reported_port_problem_) log().error(std::string(e.what()) + "; retrying");
    reported_port_problem_ = true;
    context().diagnostics().set_status(Diagnostics::Level::kError,
                                       std::string("serial port: ") + e.what());
    return false;
  }
  reported_port_problem_ = false;
  for (const std::string& note : connection_->port.notes()) log().warn(port_path_ + ": " + note);
  BusCycle& bus = connection_->cycle;
  const BusBudget& budget = bus.full_layout_budget();
  const std::string figures = std::to_string(budget.bytes_to_devices + budget.bytes_from_devices) +
                              " bytes, " + format(to_seconds(budget.line_time) * 1e3, 2) +
                              " ms of the " + format(to_seconds(options_.period) * 1e3, 2) +
                              " ms period (utilization " + format(budget.utilization, 2) + ")";
  if (budget.utilization > 1.0) {
    log().warn("the bus layout does not fit the period: the worst cycle needs " + figures +
               "; lower rate_hz or ultrasonic_per_cycle, or raise the baud rate");
  } else {
    log().info("bus cycle of the full layout: " + figures);
  }
  const CycleReport report = bus.start(context().now().time_since_epoch());
  log_events(report.events, true);
  std::size_t ok = 0;
  for (const auto& d : bus.devices()) ok += d.state == DeviceStatus::State::kOk;
  log().info("opened " + port_path_ + ": " + std::to_string(ok) + " of " +
             std::to_string(layout_.devices.size()) + " devices ready; torque off");
  // What was last asked, the start-up's wish until the operator says otherwise: a bus that comes
  // back never switches on a torque the operator switched off.
  if (torque_wanted_) {
    on_torque(true);
  } else if (torque_enabled_published_ != servo_torque_on()) {
    publish_torque_enabled(servo_torque_on());  // configured afresh: off, whatever was said before
  }
  return true;
}

void DcmComponent::on_start() {
  publish_torque_enabled(false);
  publish_wheels_driven(false);
  next_connect_attempt_ = context().now();
  if (connect()) return;
  next_connect_attempt_ =
      context().now() + from_seconds(params().get<double>("reconnect_period_s"));
}

void DcmComponent::on_stop() {
  update_component_diagnostics();
  if (!connection_) return;
  try {
    connection_->cycle.set_torque(false);
    const TimerStats timer = timer_->stats();
    log().info(
        str("torque off; ", cycles_, " cycles, ", timer.skipped, " missed, ", timer.overruns,
            " late, cycle p99 ", format(to_seconds(cycle_durations_.percentile(99)) * 1e6, 0),
            " us, timer jitter p99 ", format(to_seconds(timer.jitter_p99) * 1e6, 0), " us max ",
            format(to_seconds(timer.jitter_max) * 1e6, 0), " us, mean bus utilization ",
            format(cycles_ ? utilization_sum_ / static_cast<double>(cycles_) : 0, 3)));
  } catch (const serial::SerialError& e) {
    log().error(std::string("torque off at shutdown failed: ") + e.what());
  }
}

void DcmComponent::cycle() {
  const Time now = context().now();
  if (!connection_) {
    if (now < next_connect_attempt_) return;
    next_connect_attempt_ = now + from_seconds(params().get<double>("reconnect_period_s"));
    if (!connect()) return;
  }
  const auto started = std::chrono::steady_clock::now();
  try {
    const CycleReport report = connection_->cycle.run_cycle(now.time_since_epoch());
    log_events(report.events, false);
    // No device answers at all: the adapter (or the simulator's pty) was probably replaced, and
    // the descriptor held is a dead one. Open the port afresh.
    const auto& devices = connection_->cycle.devices();
    const bool silent = std::all_of(devices.begin(), devices.end(), [](const DeviceStatus& d) {
      return d.state == DeviceStatus::State::kMissing ||
             d.state == DeviceStatus::State::kWrongModel;
    });
    if (!silent) {
      silent_since_.reset();
    } else if (!silent_since_) {
      silent_since_ = now;
    } else if (now - *silent_since_ > from_seconds(params().get<double>("reconnect_period_s"))) {
      log().error("no device on " + port_path_ + " answers: reopening the port");
      connection_.reset();
      silent_since_.reset();
      next_connect_attempt_ = now;
      return;
    }
    ++cycles_;
    utilization_sum_ += report.utilization;
    utilization_max_ = std::max(utilization_max_, report.utilization);
    publish_readings(now);
    publish_wheels_driven(connection_->cycle.wheels_driven());
    if (now >= next_device_diagnostics_) {
      next_device_diagnostics_ = now + std::chrono::seconds(1);
      publish_device_diagnostics(now);
      update_component_diagnostics();
    }
    if (cycles_ % 10 == 0) update_component_diagnostics();
    if (!first_cycle_) first_cycle_ = started;
    last_cycle_ = started;
    cycle_durations_.record(std::chrono::steady_clock::now() - started);
  } catch (const serial::SerialError& e) {
    // The adapter went away (unplugged, the simulator stopped): nothing is known any more.
    log().error(std::string("bus lost: ") + e.what() + "; reconnecting");
    connection_.reset();
    publish_wheels_driven(false);
    context().diagnostics().set_status(Diagnostics::Level::kError,
                                       std::string("bus lost: ") + e.what());
    next_connect_attempt_ = now + from_seconds(params().get<double>("reconnect_period_s"));
  }
}

void DcmComponent::publish_readings(Time now) {
  const BusCycle& bus = connection_->cycle;
  auto joints = std::make_unique<sensor_msgs::msg::JointState>();
  stamp(joints->header(), now, "");
  const auto& devices = bus.devices();
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceStatus& d = devices[i];
    if (!d.fresh) continue;  // stale or missing: left out, never repeated
    const DeviceSpec& spec = *d.spec;
    if (spec.is_servo()) {
      const JointConversion& conversion = *conversions_[i];
      joints->name().push_back(spec.role);
      joints->position().push_back(conversion.position(s32(d.data, 6)));
      joints->velocity().push_back(conversion.velocity(s32(d.data, 2)));
      joints->effort().push_back(
          spec.direction * JointConversion::current_a(s16(d.data, 0)));  // signed as the joint
      continue;
    }
    // Modules: only a new sample is published (the counter tells; the module samples at its
    // own rate, which need not match the cycle).
    if (spec.model == &imu_module()) {
      const auto r = decode_imu(d.data);
      if (!r || last_counter_[i] == r->sample_counter) continue;
      last_counter_[i] = r->sample_counter;
      auto imu = std::make_unique<sensor_msgs::msg::Imu>();
      stamp(imu->header(), now, spec.role == "head_imu" ? "head_imu_link" : "body_imu_link");
      imu->orientation().w(r->orientation_wxyz[0]);
      imu->orientation().x(r->orientation_wxyz[1]);
      imu->orientation().y(r->orientation_wxyz[2]);
      imu->orientation().z(r->orientation_wxyz[3]);
      imu->angular_velocity().x(r->angular_velocity[0]);
      imu->angular_velocity().y(r->angular_velocity[1]);
      imu->angular_velocity().z(r->angular_velocity[2]);
      imu->linear_acceleration().x(r->linear_acceleration[0]);
      imu->linear_acceleration().y(r->linear_acceleration[1]);
      imu->linear_acceleration().z(r->linear_acceleration[2]);
      // BNO055 datasheet figures: gyro noise 0.014 °/s/√Hz and accelerometer 150 µg/√Hz over a
      // 100 Hz band; heading within about 3° once the fusion is calibrated, far worse before.
      const double orientation_var = r->system_calibration() >= 2 ? 0.0027 : 0.25;
      const double gyro_var = std::pow(0.014 * std::sqrt(100.0) * kPi / 180, 2);
      const double accel_var = std::pow(150e-6 * kGravity * std::sqrt(100.0), 2);
      for (int k = 0; k < 3; ++k) {
        imu->orientation_covariance()[4 * k] = orientation_var;
        imu->angular_velocity_covariance()[4 * k] = gyro_var;
        imu->linear_acceleration_covariance()[4 * k] = accel_var;
      }
      (spec.role == "head_imu" ? head_imu_ : body_imu_)->publish(std::move(imu));
    } else if (spec.model == &ultrasonic_module()) {
      const auto r = decode_range(d.data);
      if (!r || last_counter_[i] == r->sample_counter) continue;
      last_counter_[i] = r->sample_counter;
      const auto index = static_cast<std::size_t>(range_index_[i]);
      auto range = std::make_unique<sensor_msgs::msg::Range>();
      stamp(range->header(), now, spec.role);
      range->radiation_type(sensor_msgs::msg::Range_Constants::ULTRASOUND);
      range->field_of_view(static_cast<float>(ultrasonic_fov_));
      const double min_range = ultrasonic_min_, max_range = ultrasonic_max_;
      range->min_range(static_cast<float>(min_range));
      range->max_range(static_cast<float>(max_range));
      // REP 117: +Inf when nothing is within range, -Inf when something is closer than measurable.
      float value = static_cast<float>(r->range_m);
      if (!r->echo || r->range_m > max_range) value = std::numeric_limits<float>::infinity();
      if (r->echo && r->range_m < min_range) value = -std::numeric_limits<float>::infinity();
      range->range(value);
      ranges_[index]->publish(std::move(range));
    } else if (spec.model == &force_module()) {
      const auto r = decode_force(d.data);
      if (!r || last_counter_[i] == r->sample_counter) continue;
      last_counter_[i] = r->sample_counter;
      auto forces = std::make_unique<mavi_msgs::msg::ForceReadings>();
      stamp(forces->header(), now, "base_link");
      for (std::size_t c = 0; c < 8; ++c) {
        forces->channel().push_back(kForceChannels[c]);
        forces->force().push_back(r->force_n[c]);
      }
      forces_->publish(std::move(forces));
    }
  }
  if (!joints->name().empty()) joint_states_->publish(std::move(joints));
}

void DcmComponent::publish_device_diagnostics(Time now) {
  const BusCycle& bus = connection_->cycle;
  auto array = std::make_unique<diagnostic_msgs::msg::DiagnosticArray>();
  stamp(array->header(), now, "");
  for (const DeviceStatus& d : bus.devices()) {
    diagnostic_msgs::msg::DiagnosticStatus s;
    s.name(name() + "/" + d.spec->role);
    s.hardware_id("dynamixel id " + std::to_string(d.spec->id) + " " + d.spec->model->name);
    namespace DS = diagnostic_msgs::msg::DiagnosticStatus_Constants;
    const bool ok = d.state == DeviceStatus::State::kOk;
    s.level(ok ? (d.problem.empty() ? DS::OK : DS::WARN) : DS::ERROR);
    s.message(std::string(to_string(d.state)) + (d.problem.empty() ? "" : ": " + d.problem));
    auto value = [&s](const std::string& key, const std::string& v) {
      diagnostic_msgs::msg::KeyValue kv;
      kv.key(key);
      kv.value(v);
      s.values().push_back(kv);
    };
    value("state", to_string(d.state));
    value("timeouts", std::to_string(d.timeouts));
    value("crc_errors", std::to_string(d.crc_errors));
    value("error_replies", std::to_string(d.error_replies));
    value("last_error", to_string(d.last_error));
    if (d.spec->is_servo()) {
      value("torque", d.torque_on ? "on" : "off");
      value("hardware_error", std::to_string(d.hardware_error));
      if (d.voltage_v) value("voltage_v", format(*d.voltage_v, 1));
      if (d.temperature_c) value("temperature_c", format(*d.temperature_c, 0));
    }
    array->status().push_back(std::move(s));
  }
  diagnostics_->publish(std::move(array));
}

void DcmComponent::update_component_diagnostics() {
  Diagnostics& diag = context().diagnostics();
  // Missed: a period in which no cycle ran at all (the timer skipped it, it never catches up).
  // Late: a cycle that ended after the next one was due, which then started late in its period.
  const TimerStats timer = timer_->stats();
  if (connection_) {
    std::size_t missing = 0, faults = 0;
    for (const DeviceStatus& d : connection_->cycle.devices()) {
      missing += d.state == DeviceStatus::State::kMissing;
      faults += d.state == DeviceStatus::State::kFault;
    }
    if (missing + faults > 0) {
      diag.set_status(Diagnostics::Level::kError, std::to_string(missing) + " devices missing, " +
                                                      std::to_string(faults) + " in fault");
    } else {
      diag.set_status(Diagnostics::Level::kOk, "all devices answer");
    }
    const auto& stats = connection_->cycle.master_stats();
    diag.set_value("timeouts", static_cast<double>(stats.timeouts));
    diag.set_value("crc_errors", static_cast<double>(stats.crc_errors));
  }
  const double span = first_cycle_ && last_cycle_
                          ? std::chrono::duration<double>(*last_cycle_ - *first_cycle_).count()
                          : 0;
  diag.set_value("cycles", static_cast<double>(cycles_));
  diag.set_value("cycle_hz", span > 0 ? static_cast<double>(cycles_ - 1) / span : 0.0);
  diag.set_value("cycle_p50_us", to_seconds(cycle_durations_.percentile(50)) * 1e6);
  diag.set_value("cycle_p99_us", to_seconds(cycle_durations_.percentile(99)) * 1e6);
  diag.set_value("cycle_max_us", to_seconds(cycle_durations_.max()) * 1e6);
  diag.set_value("missed_cycles", static_cast<double>(timer.skipped));
  diag.set_value("late_cycles", static_cast<double>(timer.overruns));
  diag.set_value("bus_utilization_mean",
                 cycles_ ? utilization_sum_ / static_cast<double>(cycles_) : 0.0);
  diag.set_value("bus_utilization_max", utilization_max_);
  diag.set_value("rejected_command_entries", static_cast<double>(rejected_commands_));
}

void DcmComponent::on_command(const mavi_msgs::msg::JointCommand& command) {
  if (!connection_) {
    // Said once per outage, not at the commands' 100 Hz.
    if (!reported_dropped_commands_)
      log().warn("joint commands ignored while the bus is not connected");
    reported_dropped_commands_ = true;
    ++rejected_commands_;
    return;
  }
  reported_dropped_commands_ = false;
  const JointCommandView view{command.mode(), command.name(), command.position(),
                              command.velocity(), command.effort()};
  const auto outcome = connection_->cycle.goals().apply(view, context().now().time_since_epoch());
  rejected_commands_ += outcome.rejected;
  for (const auto& p : outcome.problems) log().warn(p);
}

void DcmComponent::on_torque(bool on) {
  torque_wanted_ = on;
  if (!connection_) {
    log().warn(std::string("torque ") + (on ? "on" : "off") +
               " asked while the bus is not connected: done once it is");
    return;
  }
  try {
    const auto problems = connection_->cycle.set_torque(on);
    log_events(problems, true);
    log().info(std::string("torque ") + (on ? "on" : "off"));
  } catch (const serial::SerialError& e) {
    // The write did not reach the servos: they are as the DCM last knew them, and that is what
    // is published. An operator who asked off must never read off while a servo still holds.
    const bool known = servo_torque_on();
    log().error(std::string("torque ") + (on ? "on" : "off") + " failed, the bus refused it (" +
                e.what() + "): torque stays " + (known ? "on" : "off"));
    publish_torque_enabled(known);
    return;
  }
  publish_torque_enabled(on);
}

bool DcmComponent::servo_torque_on() const {
  if (!connection_) return false;
  const auto& devices = connection_->cycle.devices();
  return std::any_of(devices.begin(), devices.end(),
                     [](const DeviceStatus& d) { return d.spec->is_servo() && d.torque_on; });
}

void DcmComponent::publish_torque_enabled(bool on) {
  torque_enabled_published_ = on;
  auto message = std::make_unique<std_msgs::msg::Bool>();
  message->data(on);
  torque_state_->publish(std::move(message));
}

void DcmComponent::publish_wheels_driven(bool driven) {
  if (wheels_driven_published_ == driven) return;
  // Why a wheel is not driven is in the events already logged (missing, fault, reset).
  if (!driven && wheels_driven_published_.value_or(false)) {
    log().warn("not every wheel is driven: every wheel holds still until all are");
    wheels_lost_ = true;
  }
  if (driven && wheels_lost_) log().info("every wheel is driven again");
  wheels_driven_published_ = driven;
  auto message = std::make_unique<std_msgs::msg::Bool>();
  message->data(driven);
  wheels_driven_->publish(std::move(message));
}

static const RegisterComponent<DcmComponent> kRegistration{"mavi::Dcm"};

}  // namespace mavi::dcm
