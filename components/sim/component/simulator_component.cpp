#include "simulator_component.hpp"

#include <pthread.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include <stdexcept>

#include "mavi/manipulator/tool_frame.hpp"
#include "mavi/ptru/head_mapping.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/stamp.hpp"
#include "mavi/sim/bus_from_layout.hpp"
#include "mavi/sim/top_down_view.hpp"
#include "mavi/sim/world_regions.hpp"
#include "serving_thread.hpp"

namespace mavi::sim {
namespace {

BusFaultsAtStart faults_at_start(const Parameters& p) {
  BusFaultsAtStart f;
  for (std::int64_t id : p.get<std::vector<std::int64_t>>("remove"))
    f.removed.push_back(static_cast<std::uint8_t>(id));
  const auto errors = p.get<std::vector<std::int64_t>>("hardware_errors");
  if (errors.size() % 2 != 0)
    throw std::invalid_argument("hardware_errors: pairs of [id, bits], got an odd count");
  for (std::size_t i = 0; i + 1 < errors.size(); i += 2) {
    if (errors[i + 1] < 1 || errors[i + 1] > 255)
      throw std::invalid_argument("hardware_errors: bits must be in [1, 255]");
    f.hardware_errors.emplace_back(static_cast<std::uint8_t>(errors[i]),
                                   static_cast<std::uint8_t>(errors[i + 1]));
  }
  return f;
}

// Its topics, declared once (the cameras' are the StereoPublisher's, stereo_publisher.hpp). All
// of them belong to the simulated world: the bus alone (`world` empty) has none.
const std::string kWithWorld = "when world is not empty";
const auto kGroundTruth = publishes<nav_msgs::msg::Odometry>(
                              "sim/ground_truth", Qos::reliable(10), "ground_truth_rate_hz",
                              "true pose and twist (map -> base_link), for tests and evaluation")
                              .when(kWithWorld);
const auto kArmJoints = publishes<sensor_msgs::msg::JointState>(
                            "sim/arm_joints", Qos::reliable(10), "ground_truth_rate_hz",
                            "the arm's and the grippers' true positions, for tests and evaluation")
                            .when(kWithWorld + " and arm_file is set");
const auto kToolPush =
    subscribes<geometry_msgs::msg::WrenchStamped>(
        "sim/tool_push", Qos::reliable(10), "any",
        "base_link axes: a push on the tool point (a person, an obstacle), held until the next")
        .when(kWithWorld + " and arm_file is set");
const auto kObstacle = subscribes<mavi_msgs::msg::SimObstacle>(
                           "sim/obstacle", Qos::reliable(10), "any",
                           "a box put into the world (or taken out) while it runs: lidar, "
                           "sonars, cameras and collisions see it")
                           .when(kWithWorld);
const auto kSnapshot = subscribes<std_msgs::msg::String>(
                           "sim/snapshot", Qos::reliable(5), "on request",
                           "a path: writes the top-down PNG there (empty: to snapshot_path)")
                           .when(kWithWorld);

}  // namespace

ComponentDescription SimulatorComponent::describe() {
  ComponentDescription d;
  d.summary =
      "the simulated MAVI: its Dynamixel bus on a simulated serial line (1 Mbps line timing) and "
      "the robot in its world";
  d.parameters
      .declare("bus_file", "robot_bus.yaml",
               {.description = "bus layout (params/ is searched after the working directory)"})
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the simulated body (wheels, footprint, sensor "
                               "mounts, head, cameras, arm)"})
      .declare("link", "/tmp/mavi_bus",
               {.description = "where the bus's serial line is served: the DCM's `port`"})
      .declare("line", "socket",
               {.description = "the kind of the serial lines (the bus's and the lidar's): a Unix "
                               "socket, whose timing only the serving thread sets, or a pty (for "
                               "tools that need a tty; its bytes wait for a normal-priority "
                               "kernel worker, so replies come late on a busy machine)",
                .choices = {"socket", "pty"}})
      .declare("corrupt_fraction", 0.0,
               {.description = "probability that a reply byte is corrupted", .min = 0, .max = 1})
      .declare(
          "reply_delay_us", 0,
          {.unit = "us", .description = "extra delay before every reply", .min = 0, .max = 1e6})
      .declare("remove", std::vector<std::int64_t>{},
               {.description = "IDs of devices that are not on the bus", .min = 0, .max = 252})
      .declare("hardware_errors", std::vector<std::int64_t>{},
               {.description = "[id, bits, id, bits, ...]: Hardware Error Status raised at start "
                               "(32 overload, 4 overheating)",
                .min = 0,
                .max = 255})
      .declare("seed", 1,
               {.description = "seed of the fault injection and the world's noise",
                .min = 0,
                .max = 1e15})
      .declare(
          "realtime_priority", 0,
          {.description =
               "SCHED_FIFO priority of the serving thread (0: default scheduler); real devices "
               "answer on their own processors, so on a loaded host this keeps the timing honest",
           .min = 0,
           .max = 99})
      .declare("world", "worlds/flat.yaml",
               {.description = "map_server map of the world (empty: the bus alone, nothing moves)"})
      .declare("start_pose", std::vector<double>{1.0, 7.25, 0.0},
               {.unit = "m, m, rad", .description = "x, y, yaw in map"})
      .declare("slip_linear", 0.02,
               {.description = "sigma of the forward/sideways slip factors", .min = 0, .max = 0.5})
      .declare("slip_yaw", 0.05,
               {.description = "sigma of the rotation slip factor", .min = 0, .max = 0.5})
      .declare(
          "lateral_efficiency", 0.95,
          {.description = "share of the sideways speed the rollers achieve", .min = 0.5, .max = 1})
      .declare(
          "slip_correlation_s", 0.2,
          {.unit = "s", .description = "how long a slip factor holds", .min = 0.001, .max = 10})
      .declare("lidar_link", "/tmp/mavi_lidar",
               {.description = "where the simulated RPLIDAR's serial line is served (empty: no "
                               "lidar)"})
      .declare("lidar_scan_hz", 10.0,
               {.unit = "Hz",
                .description = "rotation rate of the simulated lidar",
                .min = 5,
                .max = 15})
      .declare("camera_rate_hz", 30.0,
               {.unit = "Hz",
                .description = "stereo pairs rendered per second (0: no cameras)",
                .min = 0,
                .max = 60})
      .declare("camera_model", "pinhole",
               {.description = "lens of both cameras", .choices = {"pinhole", "fisheye"}})
      .declare("camera_fov", 1.2,
               {.unit = "rad",
                .description = "horizontal field of view of each camera",
                .min = 0.2,
                .max = 3.5})
      .declare("camera_width", 640,
               {.unit = "px", .description = "image width", .min = 16, .max = 4096})
      .declare("camera_height", 480,
               {.unit = "px", .description = "image height", .min = 16, .max = 4096})
      .declare("jpeg_quality", 0,
               {.description =
                    "also publish JPEG stereo/*/image_raw/compressed at this quality (0: none)",
                .min = 0,
                .max = 100})
      .declare("snapshot_path", "/tmp/mavi_sim.png",
               {.description = "where the top-down picture goes"})
      .declare("snapshot_period_s", 0.0,
               {.unit = "s",
                .description = "write it this often (0: only on sim/snapshot)",
                .min = 0,
                .max = 3600})
      .declare("step_with_clock", false,
               {.description = "move the world in 1 ms steps of the runtime's clock (a simulated "
                               "clock runs it faster "
                               "than real time), not of the wall clock"})
      .declare("line_timing", true,
               {.description = "reply when a 1 Mbps line would have delivered (off: at once)"})
      .declare("arm_file", "arm.yaml",
               {.description = "the arm: gravity and pushes load its servos (empty: no arm loads)"})
      .declare(
          "gripper_objects", std::vector<double>{0.0, 0.0},
          {.unit = "m",
           .description =
               "width of an object between each gripper's fingers, in arm.yaml's order (0: none)",
           .min = 0,
           .max = 0.5})
      .declare("ground_truth_rate_hz", 100.0,
               {.unit = "Hz", .description = "sim/ground_truth rate", .min = 1, .max = 1000})
      .declare("status_period_s", 5.0,
               {.unit = "s", .description = "status line period (0: none)", .min = 0, .max = 3600});
  d.topics = {kGroundTruth.describe(), kArmJoints.describe(), kToolPush.describe(),
              kObstacle.describe(), kSnapshot.describe()};
  // The cameras' prefix and frame prefix are both "stereo" here.
  for (const TopicDescription& t : camera::StereoPublisher::describe(
           "camera_rate_hz", kWithWorld + " and camera_rate_hz > 0; <prefix>, <frame>: stereo"))
    d.topics.push_back(t);
  return d;
}

SimulatorComponent::SimulatorComponent(ComponentContext& context) : Component(context) {
  const std::string layout_file =
      find_params_file(params().get<std::string>("bus_file"), "bus_file");
  std::uint32_t baud = 0;
  bus_ = make_simulated_bus(layout_file, faults_at_start(params()), &baud);
  const LineKind line_kind = *line_kind_from_name(params().get<std::string>("line"));  // choices
  if (const std::string world = params().get<std::string>("world"); !world.empty()) {
    const auto start = params().get<std::vector<double>>("start_pose");
    if (start.size() != 3)
      throw std::invalid_argument("start_pose: [x, y, yaw], got " + std::to_string(start.size()) +
                                  " values");
    SimWorldOptions options;
    options.start = {start[0], start[1], start[2]};
    options.slip = {params().get<double>("slip_linear"), params().get<double>("slip_yaw"),
                    params().get<double>("lateral_efficiency"),
                    params().get<double>("slip_correlation_s")};
    options.seed = static_cast<std::uint64_t>(params().get<std::int64_t>("seed"));
    // The body is the robot description's; the bus emulation finds its joints and sensors.
    const robot::RobotDescription robot = robot::RobotDescription::load(
        find_params_file(params().get<std::string>("urdf_file"), "urdf_file"));
    if (const std::string arm = params().get<std::string>("arm_file"); !arm.empty()) {
      options.arm = manipulator::load_arm_description(find_params_file(arm, "arm_file"), robot);
      options.gripper_objects = params().get<std::vector<double>>("gripper_objects");
      if (options.gripper_objects.size() > options.arm->grippers.size()) {
        throw std::invalid_argument(
            "gripper_objects: " + std::to_string(options.gripper_objects.size()) + " values for " +
            std::to_string(options.arm->grippers.size()) + " grippers");
      }
    }
    world_ =
        std::make_unique<SimWorld>(robot_body(robot), bus_devices(layout_file),
                                   OccupancyMap::load(find_params_file(world, "world")), options);
    ground_truth_ = context.create_publisher(kGroundTruth);
    context.create_timer(from_seconds(1.0 / params().get<double>("ground_truth_rate_hz")),
                         [this] { publish_ground_truth(); });
    if (options.arm) {
      arm_ = options.arm;
      arm_truth_ = context.create_publisher(kArmJoints);
      tool_push_ = context.create_subscription(
          kToolPush, [this](std::shared_ptr<const geometry_msgs::msg::WrenchStamped> m) {
            const auto& f = m->wrench().force();
            const auto& t = m->wrench().torque();
            if (!std::isfinite(f.x() + f.y() + f.z() + t.x() + t.y() + t.z())) {
              log().warn("sim/tool_push with NaN or Inf ignored");
              return;
            }
            manipulator::Wrench w;
            w.force = manipulator::to_arm_frame(arm_->mount, {f.x(), f.y(), f.z()});
            w.torque = manipulator::to_arm_frame(arm_->mount, {t.x(), t.y(), t.z()});
            world_->push_tool(w);
          });
    }
    if (const std::string lidar_link = params().get<std::string>("lidar_link");
        !lidar_link.empty()) {
      const robot::PlanarMount& m = world_->body().lidar;
      RplidarOptions lidar;
      lidar.scan_hz = params().get<double>("lidar_scan_hz");
      lidar.seed = options.seed + 1;
      lidar_ = std::make_unique<RplidarEmulator>(
          world_->map(), [this] { return world_->snapshot().pose; }, LidarMount{m.x, m.y, m.yaw},
          lidar, lidar_link, line_kind);
    }
    if (const double rate = params().get<double>("camera_rate_hz"); rate > 0) {
      CameraModel camera;
      camera.kind = params().get<std::string>("camera_model") == "fisheye"
                        ? CameraModel::Kind::kFisheye
                        : CameraModel::Kind::kPinhole;
      camera.horizontal_fov = params().get<double>("camera_fov");
      camera.width = params().get<int>("camera_width");
      camera.height = params().get<int>("camera_height");
      if (camera.kind == CameraModel::Kind::kPinhole && camera.horizontal_fov >= 3.0) {
        throw std::invalid_argument(
            "camera_fov: a pinhole camera sees less than 172 degrees; use camera_model: fisheye");
      }
      renderer_ = std::make_unique<StereoRenderer>(
          world_->map(), SceneOptions{}, camera, world_->body().baseline,
          load_world_regions(find_params_file(world, "world")));
      stereo_ = std::make_unique<camera::StereoPublisher>(
          context, "stereo", "stereo",
          camera::StereoIntrinsics{camera.focal_px(), camera.kind == CameraModel::Kind::kFisheye,
                                   world_->body().baseline});
      stereo_->set_jpeg_quality(params().get<int>("jpeg_quality"));
      context.create_timer(from_seconds(1.0 / rate), [this] {
        std::lock_guard<std::mutex> lock(camera_mutex_);
        if (camera_request_) ++camera_dropped_;
        camera_request_ = this->context().now();
        camera_cv_.notify_one();
      });
    }
    obstacles_ = context.create_subscription(
        kObstacle, [this](std::shared_ptr<const mavi_msgs::msg::SimObstacle> m) {
          const std::string why = m->remove() ? world_->remove_box(m->name())
                                              : world_->place_box(m->name(), m->min_x(), m->min_y(),
                                                                  m->max_x(), m->max_y());
          if (!why.empty())
            log().warn("sim/obstacle '" + m->name() + "' ignored: " + why);
          else if (m->remove())
            log().info("obstacle '" + m->name() + "' taken out");
          else
            log().info(str("obstacle '", m->name(), "' put at [", m->min_x(), ", ", m->min_y(),
                           "] .. [", m->max_x(), ", ", m->max_y(), "]"));
        });
    snapshot_requests_ = context.create_subscription(
        kSnapshot, [this](std::shared_ptr<const std_msgs::msg::String> m) { snapshot(m->data()); });
    if (const double period = params().get<double>("snapshot_period_s"); period > 0) {
      context.create_timer(from_seconds(period), [this] { snapshot(""); });
    }
    if (const double period = params().get<double>("status_period_s"); period > 0) {
      context.create_timer(from_seconds(period), [this] { log_status(); });
    }
  }
  server_ =
      std::make_unique<BusLineServer>(bus_, params().get<std::string>("link"), baud, line_kind);
  BusLineServer::Faults faults;
  faults.corrupt_fraction = params().get<double>("corrupt_fraction");
  faults.extra_delay = std::chrono::microseconds(params().get<std::int64_t>("reply_delay_us"));
  faults.seed = static_cast<std::uint64_t>(params().get<std::int64_t>("seed"));
  server_->set_faults(faults);
  if (world_)
    server_->set_step_hook([this](std::chrono::nanoseconds dt) { world_->step(bus_, dt); });
  server_->set_line_timing(params().get<bool>("line_timing"));
  if (params().get<bool>("step_with_clock")) {
    server_->set_step_externally(true);
    context.create_timer(std::chrono::milliseconds(1),
                         [this] { server_->step(std::chrono::milliseconds(1)); });
  }
  log().info("serving the bus on " + server_->link_path() + " (" + server_->device() + ")" +
             (world_ ? ", world " + params().get<std::string>("world") : ", no world") +
             (lidar_ ? ", lidar on " + lidar_->link_path() : ""));
}

void SimulatorComponent::publish_ground_truth() {
  const SimWorld::Snapshot s = world_->snapshot();
  auto m = std::make_unique<nav_msgs::msg::Odometry>();
  stamp(m->header(), context().now(), "map");
  m->child_frame_id("base_link");
  m->pose().pose().position().x(s.pose.x);
  m->pose().pose().position().y(s.pose.y);
  m->pose().pose().orientation().w(std::cos(s.pose.yaw / 2));
  m->pose().pose().orientation().z(std::sin(s.pose.yaw / 2));
  m->twist().twist().linear().x(s.twist.vx);
  m->twist().twist().linear().y(s.twist.vy);
  m->twist().twist().angular().z(s.twist.wz);
  ground_truth_->publish(std::move(m));
  if (arm_truth_) {
    auto j = std::make_unique<sensor_msgs::msg::JointState>();
    stamp(j->header(), context().now(), "");
    for (std::size_t i = 0; i < 6; ++i) {
      j->name().push_back(arm_->joint_names[i]);
      j->position().push_back(s.arm[i]);
    }
    for (std::size_t i = 0; i < arm_->grippers.size() && i < s.gripper_width.size(); ++i) {
      j->name().push_back(arm_->grippers[i].role);
      j->position().push_back(arm_->grippers[i].position(s.gripper_width[i]));
    }
    arm_truth_->publish(std::move(j));
  }
}

void SimulatorComponent::camera_loop() {
  pthread_setname_np(pthread_self(), "sim_cameras");
  std::unique_lock<std::mutex> lock(camera_mutex_);
  for (;;) {
    camera_cv_.wait(lock, [this] { return camera_stop_ || camera_request_; });
    if (camera_stop_) return;
    const Time stamp = *camera_request_;
    camera_request_.reset();
    lock.unlock();
    render_cameras(stamp);
    lock.lock();
  }
}

void SimulatorComponent::render_cameras(Time stamp) {
  const SimWorld::Snapshot s = world_->snapshot();
  const auto started = std::chrono::steady_clock::now();
  renderer_->render(
      head_pose(s.pose.x, s.pose.y, s.pose.yaw, world_->body().head_offset, s.pan, s.tilt, s.roll),
      left_, right_);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  {
    std::lock_guard<std::mutex> lock(camera_mutex_);
    render_ms_sum_ += ms;
    render_ms_max_ = std::max(render_ms_max_, ms);
    ++renders_;
  }
  auto frame = [](const RgbImage& im) { return camera::Frame{im.width, im.height, im.data}; };
  // The head's orientation in base_link when the pair was taken, as the PTRU stacks its joints
  // (the renderer's head_pose() too).
  const Eigen::Quaterniond q = ptru::orientation_of({s.pan, s.tilt, s.roll});
  stereo_->publish(frame(left_), frame(right_), stamp, {q.w(), q.x(), q.y(), q.z()});
}

void SimulatorComponent::snapshot(const std::string& requested) {
  const std::string path =
      requested.empty() ? params().get<std::string>("snapshot_path") : requested;
  if (!write_top_down_png(path, world_->map(), world_->snapshot(), world_->options(),
                          world_->body())) {
    log().error("cannot write the top-down picture to " + path);
    return;
  }
  if (!snapshot_logged_ || !requested.empty()) log().info("top-down picture: " + path);
  snapshot_logged_ = true;
}

void SimulatorComponent::log_status() {
  const SimWorld::Snapshot s = world_->snapshot();
  char line[256];
  std::snprintf(
      line, sizeof line,
      "sim t=%.1f s pose=(%.2f m, %.2f m, %.0f deg) speed=%.2f m/s turn=%.2f rad/s collisions=%llu",
      s.time_s, s.pose.x, s.pose.y, s.pose.yaw * 180 / M_PI, std::hypot(s.twist.vx, s.twist.vy),
      s.twist.wz, static_cast<unsigned long long>(s.collisions));
  std::string text = line;
  // The rates of the robot's main streams since the last line, in this process; a stream that
  // exists but went silent is a warning.
  const Time now = context().now();
  const double span = last_status_ == Time{} ? 0.0 : to_seconds(now - last_status_);
  std::string rates, warnings = s.colliding ? " against an obstacle" : "";
  for (const auto& t : context().topic_stats()) {
    static const char* const kWatched[] = {"joint_states", "imu/body", "scan",
                                           "stereo/left/image_raw", "sim/ground_truth"};
    if (std::find(std::begin(kWatched), std::end(kWatched), t.topic) == std::end(kWatched))
      continue;
    // A stream published here is counted where it is published: `received` counts deliveries,
    // one per subscriber (four subscribers of joint_states made it look like 400 Hz).
    const std::uint64_t count = t.published > 0 ? t.published : t.received;
    if (span > 0) {
      const double hz = static_cast<double>(count - last_counts_[t.topic]) / span;
      char r[64];
      std::snprintf(r, sizeof r, " %s=%.0fHz", t.topic.c_str(), hz);
      rates += r;
      if (hz == 0) warnings += " " + t.topic + " silent;";
    }
    last_counts_[t.topic] = count;
  }
  last_status_ = now;
  if (!rates.empty()) text += " rates:" + rates;
  if (!warnings.empty()) text += " WARN:" + warnings;
  std::lock_guard<std::mutex> lock(camera_mutex_);
  if (renders_ > 0) {
    char cams[128];
    std::snprintf(cams, sizeof cams, " cameras=%llu pairs (%.1f ms each, max %.1f; %llu skipped)",
                  static_cast<unsigned long long>(renders_),
                  render_ms_sum_ / static_cast<double>(renders_), render_ms_max_,
                  static_cast<unsigned long long>(camera_dropped_));
    text += cams;
  }
  log().info(text);
}

SimulatorComponent::~SimulatorComponent() { on_stop(); }

void SimulatorComponent::on_start() {
  stop_ = false;
  thread_ = start_serving(*server_, stop_, params().get<int>("realtime_priority"), log());
  if (renderer_) camera_thread_ = std::thread([this] { camera_loop(); });
  if (lidar_) {
    lidar_thread_ = std::thread([this] {
      pthread_setname_np(pthread_self(), "sim_lidar");
      lidar_->run(stop_);
    });
  }
}

void SimulatorComponent::on_stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (lidar_thread_.joinable()) lidar_thread_.join();
  {
    std::lock_guard<std::mutex> lock(camera_mutex_);
    camera_stop_ = true;
    camera_cv_.notify_one();
  }
  if (camera_thread_.joinable()) camera_thread_.join();
}

static const RegisterComponent<SimulatorComponent> kRegistration{"mavi::Simulator"};

}  // namespace mavi::sim
