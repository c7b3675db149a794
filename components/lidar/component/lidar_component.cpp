#include "lidar_component.hpp"

#include "mavi/runtime/stamp.hpp"

namespace mavi::lidar {
namespace {

const auto kScan = publishes<sensor_msgs::msg::LaserScan>(
    "scan", Qos::sensor_data(), "10 Hz",
    "one revolution, in frame_id, stamped at its first sample");

}  // namespace

ComponentDescription LidarComponent::describe() {
  ComponentDescription d;
  d.summary = "RPLIDAR A2 driver: serial protocol, checked samples, whole revolutions on `scan`";
  d.parameters
      .declare("port", "/tmp/mavi_lidar",
               {.description = "serial port: the lidar's USB adapter or the simulator's link"})
      .declare("baud", 115200,
               {.description = "line rate (the A2M8: 115200)", .min = 9600, .max = 4000000})
      .declare("frame_id", "laser", {.description = "frame of the scans"})
      .declare("beams", 200,
               {.description = "bins of a revolution (2000 samples/s at 10 Hz: 200)",
                .min = 8,
                .max = 8192})
      .declare("range_min", 0.15,
               {.unit = "m", .description = "closest valid range", .min = 0, .max = 1})
      .declare("range_max", 12.0,
               {.unit = "m", .description = "farthest valid range", .min = 1, .max = 100})
      .declare(
          "data_timeout_s", 1.0,
          {.unit = "s", .description = "no valid sample this long: restart", .min = 0.1, .max = 60})
      .declare("poll_hz", 200.0,
               {.unit = "Hz", .description = "how often the port is read", .min = 10, .max = 2000});
  d.topics = {kScan.describe()};
  return d;
}

LidarComponent::LidarComponent(ComponentContext& context)
    : Component(context),
      port_path_(params().get<std::string>("port")),
      baud_(static_cast<std::uint32_t>(params().get<std::int64_t>("baud"))),
      frame_id_(params().get<std::string>("frame_id")),
      data_timeout_s_(params().get<double>("data_timeout_s")),
      assembler_(ScanOptions{params().get<int>("beams"), params().get<double>("range_min"),
                             params().get<double>("range_max"), 5.0}) {
  scans_ = context.create_publisher(kScan);
  context.create_timer(from_seconds(1.0 / params().get<double>("poll_hz")), [this] { poll(); });
}

void LidarComponent::on_start() { update_diagnostics(); }

void LidarComponent::on_stop() {
  log().info(str(revolutions_, " revolutions, ", restarts_, " restarts, ",
                 samples_.rejected_bytes(), " bytes and ", assembler_.rejected_samples(),
                 " samples rejected"));
  if (port_) {
    try {
      send(Command::kStop);  // leave the device quiet, as the next driver expects it
    } catch (const serial::SerialError&) {
    }
  }
}

const char* LidarComponent::name_of(State s) {
  switch (s) {
    case State::kDisconnected:
      return "disconnected";
    case State::kAwaitHealth:
      return "checking health";
    case State::kAwaitInfo:
      return "reading device info";
    case State::kAwaitScan:
      return "starting the scan";
    case State::kScanning:
      return "scanning";
  }
  return "?";
}

void LidarComponent::send(Command command) {
  const auto bytes = encode_request(static_cast<std::uint8_t>(command));
  port_->write_all(bytes);
}

void LidarComponent::restart(const std::string& why) {
  if (!why.empty()) {
    log().warn(why + ": restarting the lidar");
    ++restarts_;
  }
  send(Command::kStop);
  port_->flush_input();
  pending_.clear();
  samples_.clear();
  assembler_.reset();
  send(Command::kGetHealth);
  state_ = State::kAwaitHealth;
  state_since_ = context().now();
  update_diagnostics();
}

std::optional<std::vector<std::uint8_t>> LidarComponent::take_response(std::uint8_t type,
                                                                       std::size_t length) {
  for (std::size_t i = 0; i + 7 <= pending_.size(); ++i) {
    const std::span<const std::uint8_t, 7> head(pending_.data() + i, 7);
    const auto d = decode_descriptor(head);
    if (!d || d->type != type || d->length != length) continue;
    if (pending_.size() < i + 7 + length) return std::nullopt;  // the data is still coming
    std::vector<std::uint8_t> data(pending_.begin() + static_cast<std::ptrdiff_t>(i + 7),
                                   pending_.begin() + static_cast<std::ptrdiff_t>(i + 7 + length));
    pending_.erase(pending_.begin(),
                   pending_.begin() + static_cast<std::ptrdiff_t>(i + 7 + length));
    return data;
  }
  return std::nullopt;
}

void LidarComponent::poll() {
  const Time now = context().now();
  if (state_ == State::kDisconnected) {
    if (now < next_open_) return;
    next_open_ = now + std::chrono::seconds(1);
    try {
      port_ = std::make_unique<serial::SerialPort>(port_path_, baud_);
    } catch (const serial::SerialError& e) {
      if (!reported_missing_) log().error(std::string(e.what()) + "; retrying every second");
      reported_missing_ = true;
      context().diagnostics().set_status(Diagnostics::Level::kError, e.what());
      return;
    }
    reported_missing_ = false;
    log().info("opened " + port_path_ + " at " + std::to_string(baud_) + " baud");
    restart("");
    last_sample_ = now;
  }
  try {
    std::uint8_t buffer[2048];
    for (;;) {
      const std::size_t n = port_->read_some(buffer, std::chrono::microseconds(0));
      if (n == 0) break;
      if (state_ == State::kScanning) {
        samples_.feed(std::span(buffer, n));
      } else {
        pending_.insert(pending_.end(), buffer, buffer + n);
        if (pending_.size() > 4096)
          pending_.erase(pending_.begin(), pending_.end() - 1024);  // a banner, garbage
      }
    }
    const double in_state = to_seconds(now - state_since_);
    switch (state_) {
      case State::kAwaitHealth:
        if (auto data = take_response(kTypeHealth, 3)) {
          const auto health = decode_health(*data);
          if (!health || health->status == 2) {
            log().error("the lidar reports an error (code " +
                        std::to_string(health ? health->error_code : 0) + "): resetting it");
            ++health_resets_;
            send(Command::kReset);
            state_since_ =
                now + std::chrono::seconds(1);  // the device reboots; ask again after that
            pending_.clear();
            break;
          }
          if (health->status == 1)
            log().warn("the lidar reports a warning, code " + std::to_string(health->error_code));
          send(Command::kGetInfo);
          state_ = State::kAwaitInfo;
          state_since_ = now;
        } else if (in_state > 0.5) {
          restart("no answer to GET_HEALTH");
        }
        break;
      case State::kAwaitInfo:
        if (auto data = take_response(kTypeInfo, 20)) {
          if (const auto info = decode_info(*data)) {
            device_ = "model " + std::to_string(info->model) + ", firmware " +
                      std::to_string(info->firmware_major) + "." +
                      std::to_string(info->firmware_minor) + ", hardware " +
                      std::to_string(info->hardware) + ", serial " + info->serial_hex();
            log().info("lidar: " + device_);
          }
          send(Command::kScan);
          state_ = State::kAwaitScan;
          state_since_ = now;
        } else if (in_state > 0.5) {
          restart("no answer to GET_INFO");
        }
        break;
      case State::kAwaitScan:
        // The descriptor of a scan announces 5-byte samples in multiple-response mode; what
        // follows it is the first samples.
        for (std::size_t i = 0; i + 7 <= pending_.size(); ++i) {
          const auto d =
              decode_descriptor(std::span<const std::uint8_t, 7>(pending_.data() + i, 7));
          if (d && d->type == kTypeScan && d->length == 5 && d->mode == 1) {
            samples_.feed(std::span(pending_).subspan(i + 7));
            pending_.clear();
            state_ = State::kScanning;
            state_since_ = now;
            last_sample_ = now;
            update_diagnostics();
            break;
          }
        }
        if (state_ == State::kAwaitScan && in_state > 0.5) restart("no answer to SCAN");
        break;
      case State::kScanning:
        while (auto sample = samples_.next()) {
          last_sample_ = now;
          if (auto scan = assembler_.add(*sample, to_seconds(now.time_since_epoch())))
            publish(*scan);
        }
        if (to_seconds(now - last_sample_) > data_timeout_s_) {
          restart("no valid sample for " + std::to_string(data_timeout_s_) + " s");
        }
        break;
      case State::kDisconnected:
        break;
    }
  } catch (const serial::SerialError& e) {
    log().error(std::string("lidar port lost: ") + e.what());
    port_.reset();
    state_ = State::kDisconnected;
    next_open_ = now + std::chrono::seconds(1);
    update_diagnostics();
  }
}

void LidarComponent::publish(const Scan& scan) {
  ++revolutions_;
  auto m = std::make_unique<sensor_msgs::msg::LaserScan>();
  // The stamp is the revolution's first sample (ROS convention), measured back from now.
  stamp(m->header(), context().now() - from_seconds(scan.scan_time), frame_id_);
  m->angle_min(static_cast<float>(scan.angle_min));
  m->angle_max(
      static_cast<float>(scan.angle_min + scan.angle_increment * (scan.ranges.size() - 1)));
  m->angle_increment(static_cast<float>(scan.angle_increment));
  m->time_increment(static_cast<float>(scan.time_increment));
  m->scan_time(static_cast<float>(scan.scan_time));
  m->range_min(static_cast<float>(assembler_.options().range_min));
  m->range_max(static_cast<float>(assembler_.options().range_max));
  m->ranges(scan.ranges);
  m->intensities(scan.intensities);
  scans_->publish(std::move(m));
  if (revolutions_ % 10 == 0) update_diagnostics();
}

void LidarComponent::update_diagnostics() {
  Diagnostics& d = context().diagnostics();
  d.set_status(state_ == State::kScanning ? Diagnostics::Level::kOk : Diagnostics::Level::kWarn,
               name_of(state_));
  d.set_value("revolutions", static_cast<double>(revolutions_));
  d.set_value("restarts", static_cast<double>(restarts_));
  d.set_value("health_resets", static_cast<double>(health_resets_));
  d.set_value("rejected_bytes", static_cast<double>(samples_.rejected_bytes()));
  d.set_value("rejected_samples", static_cast<double>(assembler_.rejected_samples()));
  if (!device_.empty()) d.set_value("device", device_);
}

static const RegisterComponent<LidarComponent> kRegistration{"mavi::Lidar"};

}  // namespace mavi::lidar
