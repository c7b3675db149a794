// mavi::Mapping — laser SLAM on the robot's scans (library: rbpf_slam.hpp, map_io.hpp).
//
// Subscribes scan (sensor_msgs/LaserScan), odom (nav_msgs/Odometry: odom -> base_link),
// tf_static (the fixed frames: base_link -> the scan's frame, composed through whatever frames lie
// between, from the robot state publisher), optionally imu/body (its yaw rate replaces the
// odometry's turn between scans) and map/save (std_msgs/String: a YAML path).
// Publishes map (nav_msgs/OccupancyGrid, latched, at most every map_period_s), tf (map -> odom)
// and pose (geometry_msgs/PoseWithCovarianceStamped, the robot in map) for every scan used.
//
// The filter runs on a thread of its own: the callbacks only queue the newest scan with the
// odometry at its stamp, so a slow update (the first seconds of a big map, a loop closure) never
// holds up the executor the component shares with others; a scan that arrives while one is being
// processed replaces the queued one (counted: `dropped_scans`). With map_file set the filter
// localizes in that map (map_server format) instead of building one.
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "geometry_msgs/msg/PoseWithCovarianceStamped.hpp"
#include "mavi/geometry/msg_conversions.hpp"
#include "mavi/geometry/time_conversions.hpp"
#include "mavi/mapping/map_io.hpp"
#include "mavi/mapping/rbpf_slam.hpp"
#include "mavi/mapping/slam_params_io.hpp"
#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "sensor_msgs/msg/Imu.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::mapping {
namespace {

SlamParams load_slam_params(const std::string& path) {
  SlamParams p;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(path + ": expected a mapping of SLAM parameters");
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    if (!kv.second.IsScalar())
      throw std::invalid_argument(path + ": '" + name + "' is not a number");
    try {
      set_slam_param(p, name, kv.second.as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(path + ": " + e.what());
    }
  }
  p.validate();
  return p;
}

// Its topics, declared once: they create the endpoints and describe() lists them.
const auto kScan =
    subscribes<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data(), "10 Hz", "the lidar");
const auto kOdom =
    subscribes<nav_msgs::msg::Odometry>("odom", Qos::reliable(50), "100 Hz", "odom -> base_link");
const auto kTfStatic = subscribes<tf2_msgs::msg::TFMessage>(
    "tf_static", Qos::latched(10), "latched", "base_link -> the scan's frame");
const auto kImu = subscribes<sensor_msgs::msg::Imu>("imu/body", Qos::sensor_data(), "100 Hz",
                                                    "its yaw rate turns the odometry between scans")
                      .when("when use_imu is true");
const auto kSave = subscribes<std_msgs::msg::String>("map/save", Qos::reliable(10), "on demand",
                                                     "writes the map to that YAML path");
const auto kMap = publishes<nav_msgs::msg::OccupancyGrid>(
    "map", Qos::latched(1), "on a filter update, at most every map_period_s",
    "latched; localizing: the map_file's");
const auto kTf = publishes<tf2_msgs::msg::TFMessage>("tf", Qos::reliable(100), "per scan processed",
                                                     "map -> odom");
const auto kPose = publishes<geometry_msgs::msg::PoseWithCovarianceStamped>(
    "pose", Qos::reliable(10), "per scan processed", "base_link in map");

// Odometry poses by stamp, for the pose at a scan's stamp.
class PoseHistory {
 public:
  void add(double t, const Pose2D& p) {
    if (!poses_.empty() && t <= poses_.back().first) {
      if (t < poses_.back().first - 1.0)
        poses_.clear();  // time went back (a restarted clock)
      else
        return;
    }
    poses_.emplace_back(t, p);
    while (poses_.size() > 2 && poses_.front().first < t - 5.0) poses_.pop_front();
  }
  // Interpolated at t; extrapolation of up to `slack` s past the newest is the newest pose.
  std::optional<Pose2D> at(double t, double slack) const {
    if (poses_.empty() || t < poses_.front().first || t > poses_.back().first + slack)
      return std::nullopt;
    if (t >= poses_.back().first) return poses_.back().second;
    auto hi = std::lower_bound(poses_.begin(), poses_.end(), t,
                               [](const auto& e, double v) { return e.first < v; });
    if (hi == poses_.begin()) return hi->second;
    auto lo = std::prev(hi);
    const double f = (t - lo->first) / (hi->first - lo->first);
    const Pose2D d = between(lo->second, hi->second);
    return compose(lo->second, Pose2D{f * d.x, f * d.y, f * d.yaw});
  }
  bool empty() const { return poses_.empty(); }

 private:
  std::deque<std::pair<double, Pose2D>> poses_;
};

}  // namespace

class MappingComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit MappingComponent(ComponentContext& context);
  ~MappingComponent() override;
  void on_start() override;
  void on_stop() override;

 private:
  struct Job {
    ScanInput scan;
    Pose2D odom;  // the locomotion's odometry at the scan (before the IMU's turn replaced its own)
    builtin_interfaces::msg::Time stamp;
  };
  void on_scan(const sensor_msgs::msg::LaserScan& m);
  void work();
  void process(Job& job);
  void publish_map(const builtin_interfaces::msg::Time& stamp);
  void save_map(const std::string& path);

  SlamParams slam_params_;
  std::unique_ptr<RbpfSlam> slam_;
  std::string map_file_, save_on_exit_;
  double map_period_s_, odom_slack_s_;
  bool use_imu_;

  // Executor side.
  PoseHistory odom_history_, imu_yaw_history_;
  std::optional<double> last_imu_t_;
  double imu_yaw_ = 0;
  robot::TransformTree static_frames_;  // tf_static as received
  std::optional<Pose2D> laser_mount_;   // base_link -> laser_frame_ in the plane, when known
  std::string laser_frame_;
  std::optional<Pose2D> last_odom_;
  Pose2D fused_odom_;
  std::optional<double> last_imu_yaw_;
  std::uint64_t skipped_no_odom_ = 0, skipped_no_mount_ = 0;

  // Worker side.
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> pending_;
  std::vector<std::string> save_requests_;
  bool stopping_ = false;
  std::atomic<std::uint64_t> dropped_scans_{0}, processed_scans_{0}, refused_by_filter_{0};
  double last_map_s_ = -1e9;
  double worst_update_ms_ = 0;

  std::shared_ptr<Publisher<nav_msgs::msg::OccupancyGrid>> map_pub_;
  std::optional<OccupancyGrid> fixed_map_;  // localizing: the map as loaded
  std::shared_ptr<Publisher<tf2_msgs::msg::TFMessage>> tf_pub_;
  std::shared_ptr<Publisher<geometry_msgs::msg::PoseWithCovarianceStamped>> pose_pub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::LaserScan>> scan_sub_;
  std::shared_ptr<Subscription<nav_msgs::msg::Odometry>> odom_sub_;
  std::shared_ptr<Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::Imu>> imu_sub_;
  std::shared_ptr<Subscription<std_msgs::msg::String>> save_sub_;
};

ComponentDescription MappingComponent::describe() {
  ComponentDescription d;
  d.summary =
      "laser SLAM (Rao-Blackwellized particle filter, improved proposal) or localization in a "
      "saved map";
  d.parameters
      .declare("slam_file", "slam.yaml",
               {.description = "the filter's parameters (names as mavi_slam_offline --set)"})
      .declare("seed", 1, {.description = "the filter's random seed", .min = 0, .max = 1000000000})
      .declare("threads", 2, {.description = "threads over the particles", .min = 1, .max = 16})
      .declare("map_file", "",
               {.description = "a map_server YAML: localize in it instead of mapping"})
      .declare("initial_pose", std::vector<double>{0.0, 0.0, 0.0},
               {.unit = "m, m, rad", .description = "the robot's pose in map at the first scan"})
      .declare("initial_spread", std::vector<double>{0.1, 0.1, 0.05},
               {.unit = "m, m, rad",
                .description = "localization: standard deviations around initial_pose"})
      .declare("map_period_s", 2.0,
               {.unit = "s",
                .description = "the map is published at most this often",
                .min = 1.0,
                .max = 600})
      .declare(
          "odom_slack_s", 0.15,
          {.unit = "s",
           .description = "a scan this much newer than the odometry still uses its newest pose",
           .min = 0,
           .max = 2})
      .declare("use_imu", false,
               {.description = "turn between scans from imu/body's yaw rate, not the odometry's"})
      .declare("save_map_on_exit", "",
               {.description = "a map_server YAML path written when the component stops"});
  d.topics = {kScan.describe(), kOdom.describe(), kTfStatic.describe(), kImu.describe(),
              kSave.describe(), kMap.describe(),  kTf.describe(),       kPose.describe()};
  return d;
}

MappingComponent::MappingComponent(ComponentContext& context)
    : Component(context),
      slam_params_(
          load_slam_params(find_params_file(params().get<std::string>("slam_file"), "slam_file"))),
      map_file_(params().get<std::string>("map_file")),
      save_on_exit_(params().get<std::string>("save_map_on_exit")),
      map_period_s_(params().get<double>("map_period_s")),
      odom_slack_s_(params().get<double>("odom_slack_s")),
      use_imu_(params().get<bool>("use_imu")) {
  const auto initial = params().get<std::vector<double>>("initial_pose");
  const auto spread = params().get<std::vector<double>>("initial_spread");
  if (initial.size() != 3) throw std::invalid_argument("initial_pose: [x, y, yaw]");
  if (spread.size() != 3) throw std::invalid_argument("initial_spread: [x, y, yaw]");
  slam_ = std::make_unique<RbpfSlam>(slam_params_,
                                     static_cast<std::uint64_t>(params().get<std::int64_t>("seed")),
                                     params().get<int>("threads"));
  const Pose2D start{initial[0], initial[1], initial[2]};
  if (!map_file_.empty()) {
    fixed_map_ = load_map(find_params_file(map_file_, "map_file"));
    slam_->localize_in(*fixed_map_, start, Eigen::Vector3d(spread[0], spread[1], spread[2]));
  } else {
    slam_->set_initial_pose(start);
  }

  map_pub_ = context.create_publisher(kMap);
  tf_pub_ = context.create_publisher(kTf);
  pose_pub_ = context.create_publisher(kPose);
  scan_sub_ = context.create_subscription(
      kScan, [this](std::shared_ptr<const sensor_msgs::msg::LaserScan> m) { on_scan(*m); });
  odom_sub_ =
      context.create_subscription(kOdom, [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        const Pose2D pose = pose2d_from_msg(m->pose().pose());
        if (is_finite(pose)) odom_history_.add(seconds(m->header().stamp()), pose);
      });
  tf_static_sub_ = context.create_subscription(
      kTfStatic, [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
        robot::add_transforms(static_frames_, *m);
        laser_mount_.reset();  // looked up again at the next scan: a mount may have changed
      });
  if (use_imu_) {
    imu_sub_ =
        context.create_subscription(kImu, [this](std::shared_ptr<const sensor_msgs::msg::Imu> m) {
          const double t = seconds(m->header().stamp()), w = m->angular_velocity().z();
          if (!std::isfinite(w)) return;
          if (last_imu_t_ && t > *last_imu_t_ && t - *last_imu_t_ < 0.5)
            imu_yaw_ += w * (t - *last_imu_t_);
          last_imu_t_ = t;
          imu_yaw_history_.add(t, Pose2D{0, 0, imu_yaw_});
        });
  }
  save_sub_ =
      context.create_subscription(kSave, [this](std::shared_ptr<const std_msgs::msg::String> m) {
        std::lock_guard lock(mutex_);
        save_requests_.push_back(m->data());
        wake_.notify_one();
      });
  log().info(std::string(map_file_.empty() ? "mapping" : "localizing in " + map_file_) + " with " +
             std::to_string(slam_params_.particles) + " particles at " +
             std::to_string(slam_params_.resolution) + " m");
}

MappingComponent::~MappingComponent() { on_stop(); }

void MappingComponent::on_start() {
  stopping_ = false;
  worker_ = std::thread([this] { work(); });
}

void MappingComponent::on_stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    wake_.notify_one();
  }
  if (worker_.joinable()) {
    worker_.join();
    if (!save_on_exit_.empty()) save_map(save_on_exit_);
    log().info(str(processed_scans_.load(), " scans, ", slam_->stats().updates, " updates, ",
                   slam_->stats().resamples, " resamples, ", dropped_scans_.load(),
                   " dropped while busy, worst update ", worst_update_ms_, " ms"));
  }
}

void MappingComponent::on_scan(const sensor_msgs::msg::LaserScan& m) {
  // The mount is the transform to the frame this scan names, not any child of base_link:
  // tf_static holds every fixed frame of the robot.
  if (!laser_mount_ || m.header().frame_id() != laser_frame_) {
    laser_frame_ = m.header().frame_id();
    laser_mount_.reset();
    if (const auto t = static_frames_.lookup("base_link", laser_frame_)) {
      const Pose2D mount{t->translation().x(), t->translation().y(),
                         std::atan2(t->linear()(1, 0), t->linear()(0, 0))};
      if (is_finite(mount)) {
        laser_mount_ = mount;
        log().info("laser '" + laser_frame_ + "' at " + std::to_string(mount.x) + ", " +
                   std::to_string(mount.y) + " in base_link");
      }
    }
  }
  if (!laser_mount_) {
    if (skipped_no_mount_++ % 50 == 0)
      log().warn("scan skipped: no base_link -> " + m.header().frame_id() + " on tf_static yet");
    return;
  }
  // The scan's time: the middle of its revolution, not its stamp (the first beam, as ROS has it).
  // The beams span scan_time; matched as a whole, the scan tells where the base was halfway
  // through, and the odometry taken at the stamp lagged by half a revolution: 2.5 cm at 0.5 m/s,
  // 0.05 rad at 1 rad/s, in every correction of map -> odom.
  const double half = std::isfinite(m.scan_time()) && m.scan_time() > 0 && m.scan_time() < 1
                          ? 0.5 * m.scan_time()
                          : 0.0;
  const double t = seconds(m.header().stamp()) + half;
  const std::optional<Pose2D> odom = odom_history_.at(t, odom_slack_s_);
  if (!odom) {
    if (skipped_no_odom_++ % 50 == 0) log().warn("scan skipped: no odometry at its stamp");
    context().diagnostics().set_value("scans_without_odometry",
                                      static_cast<double>(skipped_no_odom_));
    return;
  }
  // The odometry the filter sees: the locomotion's, with its turn between scans replaced by the
  // body IMU's when asked to and the IMU covers the interval.
  Pose2D step = last_odom_ ? between(*last_odom_, *odom) : Pose2D{};
  if (use_imu_) {
    const std::optional<Pose2D> yaw = imu_yaw_history_.at(t, odom_slack_s_);
    if (yaw && last_imu_yaw_) step.yaw = wrap_angle(yaw->yaw - *last_imu_yaw_);
    last_imu_yaw_ = yaw ? std::optional<double>(yaw->yaw) : std::nullopt;
  }
  fused_odom_ = last_odom_ ? compose(fused_odom_, step) : *odom;
  last_odom_ = *odom;

  Job job;
  const auto& first = m.header().stamp();
  job.stamp = to_time_msg(time_point_from_msg<Time>(first) + from_seconds(half));
  job.scan.stamp = t;
  job.scan.odom = fused_odom_;
  job.odom = *odom;
  job.scan.laser_offset = *laser_mount_;
  job.scan.angle_min = m.angle_min();
  job.scan.angle_increment = m.angle_increment();
  job.scan.max_range = m.range_max();
  job.scan.ranges = m.ranges();
  std::lock_guard lock(mutex_);
  if (pending_) ++dropped_scans_;
  pending_ = std::move(job);
  wake_.notify_one();
}

void MappingComponent::work() {
  pthread_setname_np(pthread_self(), "mapping");
  for (;;) {
    std::optional<Job> job;
    std::vector<std::string> saves;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || pending_ || !save_requests_.empty(); });
      if (stopping_) return;
      job.swap(pending_);
      saves.swap(save_requests_);
    }
    for (const std::string& path : saves) save_map(path);
    if (job) process(*job);
  }
}

void MappingComponent::process(Job& job) {
  const auto start = std::chrono::steady_clock::now();
  PoseEstimate estimate;
  try {
    estimate = slam_->add_scan(job.scan);
  } catch (const std::invalid_argument& e) {
    if (refused_by_filter_++ % 50 == 0) log().warn(e.what());
    return;
  }
  ++processed_scans_;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  worst_update_ms_ = std::max(worst_update_ms_, ms);

  // map -> odom = (map -> base_link) ⊕ (odom -> base_link)⁻¹, with the locomotion's own odometry
  // so that the chain map -> odom -> base_link holds with the odom tf it publishes.
  const Pose2D map_to_odom = compose(estimate.pose, inverse(job.odom));
  auto tf = std::make_unique<tf2_msgs::msg::TFMessage>();
  geometry_msgs::msg::TransformStamped t;
  t.header().stamp(job.stamp);
  t.header().frame_id("map");
  t.child_frame_id("odom");
  t.transform().translation().x(map_to_odom.x);
  t.transform().translation().y(map_to_odom.y);
  t.transform().rotation().w(std::cos(map_to_odom.yaw / 2));
  t.transform().rotation().z(std::sin(map_to_odom.yaw / 2));
  tf->transforms().push_back(t);
  tf_pub_->publish(std::move(tf));

  auto pose = std::make_unique<geometry_msgs::msg::PoseWithCovarianceStamped>();
  pose->header().stamp(job.stamp);
  pose->header().frame_id("map");
  auto& p = pose->pose().pose();
  p.position().x(estimate.pose.x);
  p.position().y(estimate.pose.y);
  p.orientation().w(std::cos(estimate.pose.yaw / 2));
  p.orientation().z(std::sin(estimate.pose.yaw / 2));
  auto& c = pose->pose().covariance();  // 6 × 6 row-major over x, y, z, roll, pitch, yaw
  const int index[3] = {0, 1, 5};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      c[static_cast<std::size_t>(6 * index[r] + index[k])] = estimate.covariance(r, k);
  c[14] = c[21] = c[28] = 1e6;  // z, roll, pitch: not estimated
  pose_pub_->publish(std::move(pose));

  const double now = seconds(job.stamp);
  if ((estimate.updated || last_map_s_ < -1e8) && std::abs(now - last_map_s_) >= map_period_s_) {
    last_map_s_ = now;
    publish_map(job.stamp);
  }
  if (processed_scans_ % 20 == 0) {
    Diagnostics& d = context().diagnostics();
    const SlamStats& st = slam_->stats();
    d.set_value("scans", static_cast<double>(processed_scans_.load()));
    d.set_value("updates", static_cast<double>(st.updates));
    d.set_value("resamples", static_cast<double>(st.resamples));
    d.set_value("neff", st.neff);
    d.set_value("dropped_scans", static_cast<double>(dropped_scans_.load()));
    d.set_value("worst_update_ms", worst_update_ms_);
    d.set_value("x", estimate.pose.x);
    d.set_value("y", estimate.pose.y);
    d.set_value("yaw", estimate.pose.yaw);
  }
}

void MappingComponent::publish_map(const builtin_interfaces::msg::Time& stamp) {
  // Localizing: the map as loaded (map_server's), not the filter's copy on its tiles.
  const OccupancyGrid grid = fixed_map_ ? *fixed_map_ : slam_->map();
  if (grid.width == 0) return;
  auto m = std::make_unique<nav_msgs::msg::OccupancyGrid>();
  m->header().stamp(stamp);
  m->header().frame_id("map");
  m->info().map_load_time(stamp);
  m->info().resolution(static_cast<float>(grid.resolution));
  m->info().width(static_cast<std::uint32_t>(grid.width));
  m->info().height(static_cast<std::uint32_t>(grid.height));
  m->info().origin().position().x(grid.origin_x);
  m->info().origin().position().y(grid.origin_y);
  m->info().origin().orientation().w(1.0);
  m->data(grid.data);
  map_pub_->publish(std::move(m));
}

void MappingComponent::save_map(const std::string& path) {
  try {
    mavi::mapping::save_map(slam_->map(), path);
    log().info("map saved to " + path);
  } catch (const std::exception& e) {
    log().error("map not saved: " + std::string(e.what()));
  }
}

static const RegisterComponent<MappingComponent> kRegistration{"mavi::Mapping"};

}  // namespace mavi::mapping
