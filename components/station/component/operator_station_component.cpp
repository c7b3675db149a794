// mavi::OperatorStation: the component (what it does: operator_station_component.hpp).
#include "operator_station_component.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mavi/geometry/time_conversions.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/station/binary_frame.hpp"
#include "mavi/station/proximity.hpp"
#include "mavi/station/token.hpp"
#include "page_messages.hpp"

namespace mavi::station {

using namespace ports;

namespace {

double yaw_of(double w, double x, double y, double z) {
  return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

std::string station_token(const std::string& configured) {
  if (configured.empty()) return generate_token();
  if (configured.size() < 16)
    throw std::invalid_argument("token: at least 16 characters (or empty: one is generated)");
  for (const char c : configured)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_')
      throw std::invalid_argument("token: letters, digits, '-' and '_' only (it goes in a URL)");
  return configured;
}

std::string find_web_root(const std::string& name) {
  namespace fs = std::filesystem;
  if (fs::path(name).is_absolute() || fs::exists(name)) return name;
  const fs::path in_params = fs::path(params_dir()) / name;
  return fs::exists(in_params) ? in_params.string() : name;
}

}  // namespace

OperatorStationComponent::OperatorStationComponent(ComponentContext& context)
    : Component(context),
      limits_{.max_linear_speed = params().get<double>("max_linear_speed"),
              .max_angular_speed = params().get<double>("max_angular_speed"),
              .max_arm_linear_speed = params().get<double>("max_arm_linear_speed"),
              .max_arm_angular_speed = params().get<double>("max_arm_angular_speed"),
              .max_gripper_force = params().get<double>("max_gripper_force")},
      named_poses_(load_named_poses(
          find_params_file(params().get<std::string>("named_poses"), "named_poses"))),
      token_(station_token(params().get<std::string>("token"))),
      web_root_(find_web_root(params().get<std::string>("web_root"))),
      description_(robot::RobotDescription::load(
          find_params_file(params().get<std::string>("urdf_file"), "urdf_file"))),
      footprint_(collision_monitor::footprint_params(description_.footprint(),
                                                     params().get<std::string>("urdf_file"))),
      sensors_({}, footprint_, description_.numbered_mounts("ultrasonic_")),
      haptics_(HapticParams{.contact_force_n = params().get<double>("contact_force_n")}),
      drive_watchdog_(params().get<double>("command_timeout_s")),
      arm_watchdog_(params().get<double>("command_timeout_s")),
      frames_(params().get<int>("jpeg_quality")) {
  parse_context_.limits = limits_;
  parse_context_.streams = kStreams;
  for (const NamedPose& p : named_poses_) parse_context_.named_poses.push_back(p.name);

  drive_ = context.create_publisher(kDrive);
  arm_twist_ = context.create_publisher(kArmTwist);
  arm_pose_ = context.create_publisher(kArmPose);
  for (const std::string gripper : {"gripper", "base_gripper"})
    grippers_[gripper] = context.create_publisher(kGripperCommand, gripper);
  hmd_ = context.create_publisher(kHmd);
  goal_out_ = context.create_publisher(kGoalOut);
  cancel_ = context.create_publisher(kCancel);
  estop_out_ = context.create_publisher(kEstopOut);
  downlink_ = context.create_publisher(kDownlink);

  const auto keep = [this](auto subscription) { subscriptions_.push_back(subscription); };
  keep(context.create_subscription(
      kMap, [this](std::shared_ptr<const nav_msgs::msg::OccupancyGrid> m) { on_map(*m); }));
  keep(context.create_subscription(
      kPose, [this](std::shared_ptr<const geometry_msgs::msg::PoseWithCovarianceStamped> m) {
        const auto& p = m->pose().pose();
        const auto& q = p.orientation();
        pose_ = Pose2D{p.position().x(), p.position().y(), yaw_of(q.w(), q.x(), q.y(), q.z())};
        pose_stamp_ = seconds(m->header().stamp());
        pose_fresh_ = true;
      }));
  keep(context.create_subscription(kScan,
                                   [this](std::shared_ptr<const sensor_msgs::msg::LaserScan> m) {
                                     on_scan(*m);
                                     scan_ = std::move(m);
                                     scan_fresh_ = true;
                                   }));
  keep(context.create_subscription(
      kTfStatic, [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
        robot::add_transforms(static_frames_, *m);
        laser_mounts_.clear();  // looked up again: a mount may have changed
      }));
  keep(context.create_subscription(kPlan, [this](std::shared_ptr<const nav_msgs::msg::Path> m) {
    plan_.clear();
    for (const auto& p : m->poses())
      plan_.push_back({p.pose().position().x(), p.pose().position().y()});
    broadcast(plan_json(plan_));
  }));
  keep(context.create_subscription(
      kNavStatus,
      [this](std::shared_ptr<const std_msgs::msg::String> m) { on_nav_status(m->data()); }));
  keep(context.create_subscription(
      kGoalIn, [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) {
        const auto& p = m->pose();
        const auto& q = p.orientation();
        goal_ = Pose2D{p.position().x(), p.position().y(), yaw_of(q.w(), q.x(), q.y(), q.z())};
        broadcast(goal_json(goal_));
      }));
  keep(context.create_subscription(kArmStatus,
                                   [this](std::shared_ptr<const mavi_msgs::msg::ArmStatus> m) {
                                     std::string text = arm_json(*m);
                                     if (arm_text_ == text)
                                       return;  // on change (10 Hz while moving repeats it)
                                     arm_text_ = text;
                                     broadcast(text);
                                   }));
  keep(context.create_subscription(
      kWrench, [this](std::shared_ptr<const geometry_msgs::msg::WrenchStamped> m) {
        const auto& f = m->wrench().force();
        const auto& t = m->wrench().torque();
        wrench_text_ = wrench_json(f.x(), f.y(), f.z(), t.x(), t.y(), t.z());
        cue(haptics_.wrench(now_s(), std::sqrt(f.x() * f.x() + f.y() * f.y() + f.z() * f.z())));
      }));
  for (const std::string gripper : {"gripper", "base_gripper"}) {
    keep(context.create_subscription(
        kGripperState,
        [this, gripper](std::shared_ptr<const mavi_msgs::msg::GripperState> m) {
          cue(haptics_.gripper(gripper, m->grasped()));
          std::string text = gripper_json(gripper, *m);
          if (gripper_text_[gripper] == text) return;
          gripper_text_[gripper] = text;
          broadcast(text);
        },
        gripper));
  }
  keep(context.create_subscription(
      kPtru,
      [this](std::shared_ptr<const mavi_msgs::msg::PtruState> m) { ptru_text_ = ptru_json(*m); }));
  const auto& mounts = sensors_.ultrasonic_mounts();
  for (std::size_t n = 0; n < mounts.size(); ++n) {
    keep(context.create_subscription(
        kRange,
        [this, n](std::shared_ptr<const sensor_msgs::msg::Range> m) {
          sensors_.add_range(now_s(), n, m->range(), m->field_of_view(), m->min_range());
        },
        std::to_string(n)));
  }
  keep(context.create_subscription(kCollisionState,
                                   [this](std::shared_ptr<const std_msgs::msg::String> m) {
                                     collision_state_ = m->data();
                                     haptics_.collision_state(collision_state_);
                                   }));
  keep(context.create_subscription(
      kDiagnostics, [this](std::shared_ptr<const diagnostic_msgs::msg::DiagnosticArray> m) {
        for (const auto& s : m->status()) devices_[s.name()] = s;
      }));
  keep(context.create_subscription(kEstopIn, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
    if (m->data() == estop_) return;
    estop_ = m->data();
    broadcast(estop_json(estop_));
  }));
  keep(context.create_subscription(
      kViewCapture, [this](std::shared_ptr<const mavi_msgs::msg::ViewCapture> m) {
        frames_.view_captured(m->header().stamp(), seconds(m->capture_stamp()));
      }));

  // The dead-man at 50 Hz: a zero within 20 ms of the timeout.
  context.create_timer(std::chrono::milliseconds(20), [this] { deadman(); });
  context.create_timer(std::chrono::milliseconds(100), [this] { tick(); });

  ServerOptions options;
  options.address = params().get<std::string>("address");
  options.port = static_cast<std::uint16_t>(params().get<int>("port"));
  options.token = token_;
  options.web_root = web_root_;
  options.thread_name = name() + "_net";
  ServerHandlers handlers;
  Executor& executor = context.executor();
  handlers.opened = [this, &executor](ClientId c) {
    // The welcome is the first message, as the protocol has it: queued by the server before
    // anything sent from here or from the executor.
    executor.post([this, c] { opened(c); });
    return welcome_json({c, now_s(), parse_context_.named_poses, kStreams, limits_});
  };
  handlers.closed = [this, &executor](ClientId c) { executor.post([this, c] { closed(c); }); };
  handlers.text = [this](ClientId c, std::string text) { parse_on_io(c, text); };
  handlers.refused = [this](ClientId c, std::string reason) { refuse(c, std::nullopt, reason); };
  handlers.warn = [this](const std::string& what) { log().warn(what); };
  server_ = std::make_unique<StationServer>(std::move(options), std::move(handlers));
  context.diagnostics().set_value("rejected_messages", 0.0);
  context.diagnostics().set_value("clients", 0.0);
}

void OperatorStationComponent::on_start() {
  server_->start();
  const std::string url = "http://" + params().get<std::string>("address") + ":" +
                          std::to_string(server_->port()) + "/?token=" + token_;
  log().info("operator station: " + url);
  context().diagnostics().set_value("port", static_cast<double>(server_->port()));
  if (!server_->web_root_valid())
    log().error("web root '" + web_root_ +
                "' is no directory: the page will not load (the WebSocket still serves)");
  // Also on stdout, alone on its line, for whoever starts it (make run) to open or to read.
  std::printf("operator station: %s\n", url.c_str());
  std::fflush(stdout);
}

void OperatorStationComponent::on_stop() { server_->stop(); }

void OperatorStationComponent::parse_on_io(ClientId client, const std::string& text) {
  ParseContext c = parse_context_;  // a copy: this thread's own `now`
  c.now = now_s();
  ParseResult r = parse_control_message(text, c);
  if (!r.ok()) {
    refuse(client, r.type, r.reason);
    return;
  }
  if (const auto* t = std::get_if<TimeSync>(&*r.command)) {
    // Answered here, at once: a picture being encoded on the executor must not lengthen one leg.
    server_->send_text(client, time_json(t->t0, now_s()));
    return;
  }
  context().executor().post(
      [this, client, command = std::move(*r.command)] { handle(client, command); });
}

void OperatorStationComponent::refuse(ClientId client, const std::optional<std::string>& for_type,
                                      const std::string& reason) {
  const std::uint64_t n = ++rejected_;
  context().diagnostics().set_value("rejected_messages", static_cast<double>(n));
  server_->send_text(client, error_json(for_type, reason));
}

void OperatorStationComponent::broadcast(const std::string& text) {
  for (const auto& [client, page] : pages_) send(client, text);
}

void OperatorStationComponent::opened(ClientId client) {
  pages_[client] = Page{};
  lease_.connect(client);
  for (const auto& [id, page] : pages_)
    send(id, control_json(lease_.driver(), id, lease_.clients()));
  send(client, estop_json(estop_));
  if (map_frame_) server_->send_frame(client, "map", map_frame_);
  send(client, plan_json(plan_));
  send(client, goal_json(goal_));
  send(client,
       nav_json(nav_status_, pose_ ? distance_left(plan_, pose_->x, pose_->y) : std::nullopt));
  if (arm_text_) send(client, *arm_text_);
  for (const auto& [name, text] : gripper_text_) send(client, text);
  context().diagnostics().set_value("clients", static_cast<double>(pages_.size()));
  log().info(str("page ", client, " connected (", pages_.size(), " now)"));
}

void OperatorStationComponent::closed(ClientId client) {
  pages_.erase(client);
  const bool drove = lease_.disconnect(client).changed;
  if (drove) driver_changed();
  for (const auto& [id, page] : pages_)
    send(id, control_json(lease_.driver(), id, lease_.clients()));
  context().diagnostics().set_value("clients", static_cast<double>(pages_.size()));
  log().info(
      str("page ", client, " gone", drove ? " (it drove)" : "", " (", pages_.size(), " now)"));
}

void OperatorStationComponent::watch(ClientId client, const VideoSelect& select) {
  Page& page = pages_.at(client);
  page.streams.clear();
  for (const std::string& name : select.streams) {
    const std::size_t i = static_cast<std::size_t>(
        std::find(kStreams.begin(), kStreams.end(), name) - kStreams.begin());
    page.streams.insert(i);
    if (!video_[i])
      video_[i] = context().create_subscription(
          kVideo, [this, i](std::shared_ptr<const sensor_msgs::msg::Image> m) { on_image(i, *m); },
          name);
  }
}

void OperatorStationComponent::on_image(std::size_t stream, const sensor_msgs::msg::Image& m) {
  std::vector<ClientId> watching;
  for (const auto& [id, page] : pages_)
    if (page.streams.count(stream)) watching.push_back(id);
  if (watching.empty()) return;  // nobody watches: no encode
  const std::string& name = kStreams[stream];
  std::string why;
  const auto frame = frames_.frame(name, name.starts_with("headset/"), m, why);
  if (!frame) {
    if (warned_.insert(why).second) log().warn(why + " (said once)");
    return;
  }
  for (const ClientId id : watching) server_->send_frame(id, name, frame);
}

void OperatorStationComponent::on_map(const nav_msgs::msg::OccupancyGrid& m) {
  const auto& info = m.info();
  if (m.data().size() != std::size_t{info.width()} * info.height()) return;
  const auto& o = info.origin();
  const Pose2D origin{
      o.position().x(), o.position().y(),
      yaw_of(o.orientation().w(), o.orientation().x(), o.orientation().y(), o.orientation().z())};
  const auto* cells = reinterpret_cast<const std::uint8_t*>(m.data().data());
  map_frame_ = std::make_shared<const std::vector<std::uint8_t>>(
      encode_frame(FrameKind::kMap,
                   map_meta_json(static_cast<int>(info.width()), static_cast<int>(info.height()),
                                 info.resolution(), origin, seconds(m.header().stamp())),
                   std::span<const std::uint8_t>(cells, m.data().size())));
  for (const auto& [id, page] : pages_) server_->send_frame(id, "map", map_frame_);
}

const std::optional<collision_monitor::PlanarLaserMount>& OperatorStationComponent::laser_mount(
    const std::string& frame) {
  const auto known = laser_mounts_.find(frame);
  if (known != laser_mounts_.end()) return known->second;
  std::optional<collision_monitor::PlanarLaserMount> mount;
  if (const auto t = static_frames_.lookup("base_link", frame))
    mount = collision_monitor::planar_laser_mount(*t);
  return laser_mounts_.emplace(frame, mount).first->second;
}

void OperatorStationComponent::on_scan(const sensor_msgs::msg::LaserScan& m) {
  const auto& mount = laser_mount(m.header().frame_id());
  if (!mount) return;
  sensors_.add_scan(now_s(), m.ranges(), m.angle_min(), m.angle_increment(), m.range_min(),
                    m.range_max(), mount->x, mount->y, mount->yaw);
}

void OperatorStationComponent::on_nav_status(const std::string& status) {
  nav_status_ = status;
  // Navigation ended (reached, failed, cancelled, idle): its goal is no goal any more.
  if (status != "planning" && status != "following" && goal_) {
    goal_.reset();
    broadcast(goal_json(goal_));
  }
  broadcast(nav_json(status, pose_ ? distance_left(plan_, pose_->x, pose_->y) : std::nullopt));
}

void OperatorStationComponent::cue(const std::optional<HapticCue>& c) {
  if (c) broadcast(haptic_json(*c));
}

void OperatorStationComponent::tick() {
  ++ticks_;
  const double now = now_s();
  cue(haptics_.tick(now));
  if (pages_.empty()) return;
  // 10 Hz: pose, wrench, head, proximity.
  if (pose_ && pose_fresh_) broadcast(pose_json(*pose_, pose_stamp_));
  pose_fresh_ = false;
  if (wrench_text_) broadcast(*wrench_text_);
  wrench_text_.reset();
  if (ptru_text_) broadcast(*ptru_text_);
  ptru_text_.reset();
  broadcast(proximity_json(proximity_sectors(sensors_.points(now), footprint_), collision_state_));
  // 5 Hz: the scan in map.
  if (ticks_ % 2 == 0 && scan_ && scan_fresh_ && pose_) {
    scan_fresh_ = false;
    if (const auto& mount = laser_mount(scan_->header().frame_id())) {
      broadcast(scan_json(
          scan_points_in_map(scan_->ranges(), scan_->angle_min(), scan_->angle_increment(),
                             scan_->range_min(), scan_->range_max(),
                             {mount->x, mount->y, mount->yaw}, *pose_),
          seconds(scan_->header().stamp())));
    }
  }
  // 2 Hz while following: the distance left.
  if (ticks_ % 5 == 0 && nav_status_ == "following" && pose_)
    broadcast(nav_json(nav_status_, distance_left(plan_, pose_->x, pose_->y)));
  // 1 Hz: the state panel, the downlink latency, the station's own figures.
  if (ticks_ % 10 == 0) {
    std::vector<diagnostic_msgs::msg::DiagnosticStatus> devices;
    for (const auto& [name, s] : devices_) devices.push_back(s);
    broadcast(
        diagnostics_json(devices, battery_voltage(devices), {rejected_.load(), pages_.size()}));
    if (const auto latency = downlink_latency_.take_median(now)) {
      auto m = std::make_unique<std_msgs::msg::Float64>();
      m->data(*latency);
      downlink_->publish(std::move(m));
      context().diagnostics().set_value("downlink_latency_s", *latency);
    }
    const ServerStats s = server_->stats();
    context().diagnostics().set_value("frames_encoded", static_cast<double>(frames_.encoded()));
    context().diagnostics().set_value("frames_replaced", static_cast<double>(s.frames_replaced));
    if (const auto ms = frames_.take_mean_encode_ms())
      context().diagnostics().set_value("encode_ms", *ms);
  }
}

static const RegisterComponent<OperatorStationComponent> kRegistration{"mavi::OperatorStation"};

}  // namespace mavi::station
