// mavi::Navigator — goes where the user clicks: plans on the map with OMPL (planner.hpp), follows
// the plan (path_follower.hpp), replans when something new blocks it.
//
// Subscribes goal_pose (geometry_msgs/PoseStamped in map), navigation/cancel (std_msgs/Bool),
// map (nav_msgs/OccupancyGrid, latched), tf (map -> odom from the mapping, odom -> base_link
// from the locomotion), tf_static (the fixed frames: the laser's mount is base_link -> the scan's
// frame, composed through them), scan and estop (the emergency stop,
// mavi/runtime/emergency_stop.hpp). Publishes plan (nav_msgs/Path,
// latched), navigation/status (std_msgs/String, latched: idle, planning, following, reached,
// cancelled, failed: <reason>) and cmd_vel/navigation (geometry_msgs/Twist) at rate_hz while it
// follows. The collision monitor (mavi::CollisionMonitor) checks every command on its way to the
// wheels.
//
// The plan's headings are replaced by ones that turn the base little and keep it clear of door
// frames (steady_headings.hpp); where the plan passes close to something the base slows, to
// tight_speed at the margin. Planning runs on a thread of its own (a plan takes up to
// time_budget_s); the control loop only reads its result. A path is blocked when three scan
// returns that the map does not explain lie in the footprint (grown by the margin) at poses of
// the path within blocked_lookahead_m ahead: the base stops, the returns are
// added to the map as obstacles for this goal, and it plans again from where it is. It also plans
// again after stuck_timeout_s without progress. After goal_timeout_s, or max_replans plans in a
// row that found nothing or got nowhere, it gives up with the reason. The footprint is the robot
// description's (urdf_file: base_link's collision box).
//
// The emergency stop (estop true) cancels the goal ("cancelled: emergency stop", and one zero on
// cmd_vel/navigation, as a cancel does) and every goal that comes while it is engaged fails
// ("failed: emergency stop engaged"). A goal is never resumed after the release: the user, who
// pressed the stop for a reason, sends a new one.
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/Twist.hpp"
#include "mavi/geometry/msg_conversions.hpp"
#include "mavi/planner/path_blocking.hpp"
#include "mavi/planner/path_follower.hpp"
#include "mavi/planner/planner.hpp"
#include "mavi/planner/steady_headings.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/robot/transform_tree.hpp"
#include "mavi/runtime/component.hpp"
#include "mavi/runtime/emergency_stop.hpp"
#include "mavi/runtime/params_path.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/stamp.hpp"
#include "nav_msgs/msg/OccupancyGrid.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/Bool.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi::planner {
namespace {

// The margin of a plan out of a tight spot: the collision monitor's stop margin.
constexpr double kTightMargin = 0.05;
// Scan returns on the path ahead that make it blocked.
constexpr std::size_t kBlockingReturns = 3;

// Its topics, declared once: they create the endpoints and describe() lists them.
const auto kGoal = subscribes<geometry_msgs::msg::PoseStamped>("goal_pose", Qos::reliable(10),
                                                               "on demand", "in map");
const auto kCancel = subscribes<std_msgs::msg::Bool>("navigation/cancel", Qos::reliable(10),
                                                     "on demand", "true cancels");
const auto kMap =
    subscribes<nav_msgs::msg::OccupancyGrid>("map", Qos::latched(1), "latched", "the map");
const auto kTf = subscribes<tf2_msgs::msg::TFMessage>("tf", Qos::reliable(100), "100 Hz",
                                                      "map -> odom, odom -> base_link");
const auto kTfStatic = subscribes<tf2_msgs::msg::TFMessage>(
    "tf_static", Qos::latched(10), "latched", "base_link -> the scan's frame");
const auto kScan =
    subscribes<sensor_msgs::msg::LaserScan>("scan", Qos::sensor_data(), "10 Hz", "blocked paths");
const auto kEstop = obeys_emergency_stop("true: the goal is cancelled, and goals fail until false");
const auto kPlan = publishes<nav_msgs::msg::Path>("plan", Qos::latched(1), "per plan", "latched");
const auto kStatus = publishes<std_msgs::msg::String>(
    "navigation/status", Qos::latched(1), "on change, and in answer to each goal",
    "latched: idle, planning, following, reached, cancelled[: emergency stop], failed: <reason>");
const auto kCommand = publishes<geometry_msgs::msg::Twist>(
    "cmd_vel/navigation", Qos::reliable(10), "rate_hz while following",
    "to the collision monitor; a zero when it stops, plans or loses its pose");

}  // namespace

class NavigatorComponent : public Component {
 public:
  static ComponentDescription describe();
  explicit NavigatorComponent(ComponentContext& context);
  ~NavigatorComponent() override;
  void on_start() override;
  void on_stop() override;

 private:
  enum class State { kIdle, kPlanning, kFollowing };
  void on_goal(const geometry_msgs::msg::PoseStamped& m);
  void cycle();
  void request_plan(const Pose2D& start);
  void plan_worker();
  void finish(const std::string& status);
  // Publishes the status when it changes; `always`: also when it is the same (the answer to a new
  // goal, which a client waits for).
  void set_status(const std::string& status, bool always = false);
  std::optional<Pose2D> robot_pose() const;
  bool path_blocked(const Pose2D& robot, std::vector<std::pair<double, double>>& hits) const;
  void publish_cmd(const Twist2D& t);
  double now_s() const { return to_seconds(context().now().time_since_epoch()); }

  PlanningMapParams map_params_;
  PlannerParams planner_params_;
  HeadingParams heading_params_;
  std::string planner_name_;
  double time_budget_s_, goal_timeout_s_, blocked_lookahead_m_, rate_hz_, stuck_timeout_s_,
      max_speed_, tight_speed_;
  double best_distance_ = 1e18, progress_s_ = 0;  // the least distance to the goal so far, and when
  int max_replans_;
  std::uint64_t seed_;
  PathFollower follower_;

  // Executor side.
  std::optional<mapping::OccupancyGrid> map_;  // as received
  mapping::OccupancyGrid goal_map_;            // the map plus what blocked this goal's paths
  std::optional<Pose2D> map_to_odom_, odom_to_base_;
  robot::TransformTree static_frames_;  // tf_static as received
  std::optional<Pose2D> laser_mount_;   // base_link -> laser_frame_ in the plane, when known
  std::string laser_frame_;
  std::vector<std::pair<double, double>> scan_points_;  // base_link
  double scan_time_ = -1e9;
  State state_ = State::kIdle;
  std::optional<Pose2D> goal_;
  double goal_since_s_ = 0;
  int failed_plans_ = 0, replans_ = 0, stuck_replans_ = 0;
  std::uint64_t plans_requested_ = 0;
  double last_cycle_s_ = 0;
  std::string status_;
  bool estop_ = false;  // estop: true engages, false releases; none received: released

  // Planning thread.
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable wake_;
  struct Job {
    std::shared_ptr<const PlanningMap> map;
    std::shared_ptr<const mapping::OccupancyGrid> grid;  // for a plan out of a tight spot
    PlanRequest request;
  };
  std::optional<Job> job_;
  std::optional<PlanResult> result_;
  std::vector<double> result_limits_;  // per pose of result_'s path, m/s
  std::uint64_t job_id_ = 0, result_id_ = 0;
  bool stopping_ = false;

  std::shared_ptr<Publisher<nav_msgs::msg::Path>> plan_pub_;
  std::shared_ptr<Publisher<std_msgs::msg::String>> status_pub_;
  std::shared_ptr<Publisher<geometry_msgs::msg::Twist>> cmd_pub_;
  std::vector<std::shared_ptr<void>> subscriptions_;
};

ComponentDescription NavigatorComponent::describe() {
  ComponentDescription d;
  d.summary =
      "goal_pose to wheels: OMPL planning on the map, path following, replanning around new "
      "obstacles";
  d.parameters
      .declare("planner", "rrtstar",
               {.description = "OMPL planner",
                .choices = {"rrtstar", "informed_rrtstar", "bitstar", "prmstar"}})
      .declare("time_budget_s", 2.0,
               {.unit = "s", .description = "hard limit of one plan", .min = 0.05, .max = 30})
      .declare("seed", 1, {.description = "planning seed", .min = 0, .max = 1000000000})
      .declare("urdf_file", "mavi.urdf",
               {.description = "robot description: the footprint (base_link's collision box)"})
      .declare("safety_margin", 0.09,
               {.unit = "m",
                .description = "kept between the footprint and obstacles (more than the collision "
                               "monitor's stop margin, 0.05)",
                .min = 0,
                .max = 1})
      .declare("preferred_gap", 0.3,
               {.unit = "m",
                .description = "no cost beyond this gap to obstacles",
                .min = 0.01,
                .max = 3})
      .declare(
          "turn_weight", 1.0,
          {.unit = "m/rad",
           .description = "what a radian of turning costs the planner: a base that turns little",
           .min = 0.01,
           .max = 10})
      .declare("clearance_weight", 10.0,
               {.description = "the planner's objective: path length + this x the cost of passing "
                               "near obstacles (planning_map.hpp)",
                .min = 0,
                .max = 1000})
      .declare("heading_clearance_weight", 1.0,
               {.description = "how much the headings of a plan favour clearance over turning "
                               "(steady_headings.hpp)",
                .min = 0,
                .max = 1000})
      .declare("unknown_is_obstacle", true, {.description = "plan only through known free space"})
      .declare("rate_hz", 20.0, {.unit = "Hz", .description = "control rate", .min = 1, .max = 100})
      .declare("max_speed", 0.4,
               {.unit = "m/s", .description = "path following", .min = 0.01, .max = 2})
      .declare("max_yaw_rate", 1.0,
               {.unit = "rad/s", .description = "path following", .min = 0.01, .max = 5})
      .declare("max_acceleration", 0.5,
               {.unit = "m/s^2", .description = "path following", .min = 0.01, .max = 5})
      .declare("tight_speed", 0.15,
               {.unit = "m/s",
                .description = "speed where the plan passes at the safety margin (a door), rising "
                               "to max_speed 0.2 m further out",
                .min = 0.01,
                .max = 2})
      .declare("lookahead", 0.5,
               {.unit = "m", .description = "pure pursuit look-ahead", .min = 0.05, .max = 5})
      .declare("goal_tolerance", std::vector<double>{0.08, 0.08},
               {.unit = "m, rad", .description = "position, heading", .min = 0.001, .max = 3})
      .declare(
          "goal_timeout_s", 180.0,
          {.unit = "s", .description = "give up on a goal after this long", .min = 1, .max = 3600})
      .declare("max_replans", 5,
               {.description = "plans in a row that find nothing before giving up",
                .min = 1,
                .max = 100})
      .declare("stuck_timeout_s", 10.0,
               {.unit = "s",
                .description =
                    "no progress this long (the collision monitor holding the base): plan again",
                .min = 1,
                .max = 600})
      .declare("blocked_lookahead_m", 2.0,
               {.unit = "m",
                .description = "how far ahead a blocked path counts",
                .min = 0.1,
                .max = 20});
  d.topics = {kGoal.describe(),     kCancel.describe(), kMap.describe(),   kTf.describe(),
              kTfStatic.describe(), kScan.describe(),   kEstop.describe(), kPlan.describe(),
              kStatus.describe(),   kCommand.describe()};
  return d;
}

namespace {
FollowerParams follower_params(const Parameters& p) {
  FollowerParams f;
  f.max_speed = p.get<double>("max_speed");
  f.max_yaw_rate = p.get<double>("max_yaw_rate");
  f.max_acceleration = p.get<double>("max_acceleration");
  f.lookahead = p.get<double>("lookahead");
  const auto tol = p.get<std::vector<double>>("goal_tolerance");
  if (tol.size() != 2) throw std::invalid_argument("goal_tolerance: [position m, heading rad]");
  f.goal_tolerance_xy = tol[0];
  f.goal_tolerance_yaw = tol[1];
  return f;
}
}  // namespace

NavigatorComponent::NavigatorComponent(ComponentContext& context)
    : Component(context),
      planner_name_(params().get<std::string>("planner")),
      time_budget_s_(params().get<double>("time_budget_s")),
      goal_timeout_s_(params().get<double>("goal_timeout_s")),
      blocked_lookahead_m_(params().get<double>("blocked_lookahead_m")),
      rate_hz_(params().get<double>("rate_hz")),
      stuck_timeout_s_(params().get<double>("stuck_timeout_s")),
      max_speed_(params().get<double>("max_speed")),
      tight_speed_(std::min(params().get<double>("tight_speed"), max_speed_)),
      max_replans_(params().get<int>("max_replans")),
      seed_(static_cast<std::uint64_t>(params().get<std::int64_t>("seed"))),
      follower_(follower_params(params())) {
  const robot::Footprint f =
      robot::RobotDescription::load(
          find_params_file(params().get<std::string>("urdf_file"), "urdf_file"))
          .footprint();
  if (!(f.half_length > 0 && f.half_width > 0))
    throw std::invalid_argument(
        "urdf_file: the robot description has no footprint (a collision "
        "box on base_link)");
  map_params_.footprint = {2 * f.half_length, 2 * f.half_width,
                           params().get<double>("safety_margin")};
  map_params_.preferred_gap_m = params().get<double>("preferred_gap");
  map_params_.unknown_is_obstacle = params().get<bool>("unknown_is_obstacle");
  planner_params_.turn_weight = params().get<double>("turn_weight");
  planner_params_.clearance_weight = params().get<double>("clearance_weight");
  heading_params_.turn_weight = planner_params_.turn_weight;
  heading_params_.clearance_weight = params().get<double>("heading_clearance_weight");

  plan_pub_ = context.create_publisher(kPlan);
  status_pub_ = context.create_publisher(kStatus);
  cmd_pub_ = context.create_publisher(kCommand);
  subscriptions_.push_back(context.create_subscription(
      kGoal, [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) { on_goal(*m); }));
  subscriptions_.push_back(
      context.create_subscription(kCancel, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
        if (m->data() && state_ != State::kIdle) finish("cancelled");
      }));
  subscriptions_.push_back(
      context.create_subscription(kEstop, [this](std::shared_ptr<const std_msgs::msg::Bool> m) {
        if (m->data() == estop_) return;
        estop_ = m->data();
        if (estop_ && state_ != State::kIdle) finish("cancelled: emergency stop");
      }));
  subscriptions_.push_back(context.create_subscription(
      kMap, [this](std::shared_ptr<const nav_msgs::msg::OccupancyGrid> m) {
        mapping::OccupancyGrid g;
        g.resolution = m->info().resolution();
        g.origin_x = m->info().origin().position().x();
        g.origin_y = m->info().origin().position().y();
        g.origin_yaw = pose2d_from_msg(m->info().origin()).yaw;
        g.width = static_cast<int>(m->info().width());
        g.height = static_cast<int>(m->info().height());
        g.data = m->data();
        if (g.width <= 0 || g.height <= 0 ||
            g.data.size() != static_cast<std::size_t>(g.width) * g.height || !(g.resolution > 0)) {
          log().warn("map rejected: its size does not match its cells");
          return;
        }
        map_ = std::move(g);
      }));
  subscriptions_.push_back(
      context.create_subscription(kTf, [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
        for (const auto& t : m->transforms()) {
          const Pose2D p = pose2d_from_msg(t.transform());
          if (!is_finite(p)) continue;
          if (t.header().frame_id() == "map" && t.child_frame_id() == "odom") map_to_odom_ = p;
          if (t.header().frame_id() == "odom" && t.child_frame_id() == "base_link")
            odom_to_base_ = p;
        }
      }));
  subscriptions_.push_back(context.create_subscription(
      kTfStatic, [this](std::shared_ptr<const tf2_msgs::msg::TFMessage> m) {
        robot::add_transforms(static_frames_, *m);
        laser_mount_.reset();  // looked up again at the next scan: a mount may have changed
      }));
  subscriptions_.push_back(context.create_subscription(
      kScan, [this](std::shared_ptr<const sensor_msgs::msg::LaserScan> m) {
        // The mount of the frame this scan names (tf_static holds every fixed frame of the robot,
        // not only the laser's).
        if (!laser_mount_ || m->header().frame_id() != laser_frame_) {
          laser_frame_ = m->header().frame_id();
          laser_mount_.reset();
          if (const auto t = static_frames_.lookup("base_link", laser_frame_)) {
            const Pose2D mount{t->translation().x(), t->translation().y(),
                               std::atan2(t->linear()(1, 0), t->linear()(0, 0))};
            if (is_finite(mount)) laser_mount_ = mount;
          }
        }
        if (!laser_mount_) return;  // where it looks from is unknown
        scan_points_.clear();
        for (std::size_t i = 0; i < m->ranges().size(); ++i) {
          const double r = m->ranges()[i];
          if (!std::isfinite(r) || r < m->range_min() || r > m->range_max()) continue;
          const Pose2D p = compose(
              *laser_mount_, Pose2D{r * std::cos(m->angle_min() + i * m->angle_increment()),
                                    r * std::sin(m->angle_min() + i * m->angle_increment()), 0});
          scan_points_.emplace_back(p.x, p.y);
        }
        scan_time_ = now_s();
      }));
  context.create_timer(from_seconds(1.0 / rate_hz_), [this] { cycle(); });
}

NavigatorComponent::~NavigatorComponent() { on_stop(); }

void NavigatorComponent::on_start() {
  stopping_ = false;
  worker_ = std::thread([this] { plan_worker(); });
  set_status("idle");
  last_cycle_s_ = now_s();
}

void NavigatorComponent::on_stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    wake_.notify_one();
  }
  if (worker_.joinable()) worker_.join();
}

void NavigatorComponent::set_status(const std::string& status, bool always) {
  if (status == status_ && !always) return;
  status_ = status;
  if (status.rfind("failed", 0) == 0)
    log().warn("navigation " + status);
  else
    log().info("navigation: " + status);
  auto m = std::make_unique<std_msgs::msg::String>();
  m->data(status);
  status_pub_->publish(std::move(m));
}

std::optional<Pose2D> NavigatorComponent::robot_pose() const {
  if (!map_to_odom_ || !odom_to_base_) return std::nullopt;
  return compose(*map_to_odom_, *odom_to_base_);
}

void NavigatorComponent::on_goal(const geometry_msgs::msg::PoseStamped& m) {
  if (estop_) {
    set_status("failed: emergency stop engaged", true);
    return;
  }
  const Pose2D goal = pose2d_from_msg(m.pose());
  if (m.header().frame_id() != "map") {
    set_status("failed: goal in frame '" + m.header().frame_id() + "', not map", true);
    return;
  }
  if (!is_finite(goal)) {
    set_status("failed: invalid_input: the goal is not finite", true);
    return;
  }
  const auto pose = robot_pose();
  if (!map_ || !pose) {
    set_status(
        std::string("failed: ") + (!map_ ? "no map yet" : "no pose yet (map -> odom -> base_link)"),
        true);
    return;
  }
  goal_ = goal;
  goal_since_s_ = now_s();
  goal_map_ = *map_;
  failed_plans_ = replans_ = stuck_replans_ = 0;
  follower_.clear();
  request_plan(*pose);
}

void NavigatorComponent::request_plan(const Pose2D& start) {
  // Where the base stands is free, whatever the map says: a SLAM map has not seen the floor
  // under the base (its lidar is on top, and starts there), and unknown counts as an obstacle,
  // so every plan from the start pose was start_in_collision. Only unknown cells are cleared, in
  // the footprint grown by the margin and a cell (the base may stand there, so may its margin).
  if (std::abs(goal_map_.origin_yaw) < 1e-9) {
    const double c = std::cos(start.yaw), s = std::sin(start.yaw), r = goal_map_.resolution;
    const double grow = map_params_.footprint.margin_m + r;
    const double hl = map_params_.footprint.length_m / 2 + grow,
                 hw = map_params_.footprint.width_m / 2 + grow;
    for (double bx = -hl; bx <= hl; bx += r / 2)
      for (double by = -hw; by <= hw; by += r / 2) {
        const int ix =
            static_cast<int>(std::floor((start.x + c * bx - s * by - goal_map_.origin_x) / r));
        const int iy =
            static_cast<int>(std::floor((start.y + s * bx + c * by - goal_map_.origin_y) / r));
        if (ix < 0 || iy < 0 || ix >= goal_map_.width || iy >= goal_map_.height) continue;
        std::int8_t& cell = goal_map_.data[static_cast<std::size_t>(iy) * goal_map_.width + ix];
        if (cell < 0) cell = 0;
      }
  }
  std::shared_ptr<const PlanningMap> map;
  try {
    map = std::make_shared<const PlanningMap>(goal_map_, map_params_);
  } catch (const std::exception& e) {
    finish(std::string("failed: invalid_input: ") + e.what());
    return;
  }
  PlanRequest request;
  request.start = start;
  request.goal = *goal_;
  request.planner = planner_name_;
  request.time_budget_s = time_budget_s_;
  request.seed = seed_ + plans_requested_++;  // a retry samples anew
  {
    std::lock_guard lock(mutex_);
    job_ = Job{std::move(map), std::make_shared<const mapping::OccupancyGrid>(goal_map_), request};
    ++job_id_;
    wake_.notify_one();
  }
  state_ = State::kPlanning;
  publish_cmd({});
  set_status("planning");
}

void NavigatorComponent::plan_worker() {
  pthread_setname_np(pthread_self(), "navigator_plan");
  for (;;) {
    Job job;
    std::uint64_t id;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || job_; });
      if (stopping_) return;
      job = std::move(*job_);
      job_.reset();
      id = job_id_;
    }
    PlanResult r = plan(*job.map, job.request, planner_params_);
    std::shared_ptr<const PlanningMap> used = job.map;
    if (r.status == PlanStatus::kStartInCollision &&
        map_params_.footprint.margin_m > kTightMargin) {
      // The base stands closer to something than the planning margin (it was held in a door,
      // a person came close): out of there with the collision monitor's margin only.
      PlanningMapParams tight = map_params_;
      tight.footprint.margin_m = kTightMargin;
      used = std::make_shared<const PlanningMap>(*job.grid, tight);
      r = plan(*used, job.request, planner_params_);
      if (r.status == PlanStatus::kOk) r.message += " (from a tight spot, with a margin of 0.05 m)";
    }
    std::vector<double> limits;
    if (r.status == PlanStatus::kOk) {
      r.path = steady_headings(*used, r.path, heading_params_);
      // Slow where the footprint passes close to something: a door at tight_speed.
      const double margin = used->params().footprint.margin_m;
      for (const Pose2D& p : r.path) {
        const double g = footprint_clearance(*used, used->to_grid(p));
        limits.push_back(tight_speed_ +
                         (max_speed_ - tight_speed_) * std::clamp((g - margin) / 0.2, 0.0, 1.0));
      }
    }
    std::lock_guard lock(mutex_);
    result_limits_ = std::move(limits);
    result_ = std::move(r);
    result_id_ = id;
  }
}

void NavigatorComponent::finish(const std::string& status) {
  state_ = State::kIdle;
  goal_.reset();
  follower_.clear();
  {
    std::lock_guard lock(mutex_);
    job_.reset();
    result_.reset();
    ++job_id_;  // a plan still running is for nothing now
  }
  publish_cmd({});
  set_status(status);
}

void NavigatorComponent::publish_cmd(const Twist2D& t) {
  auto m = std::make_unique<geometry_msgs::msg::Twist>();
  m->linear().x(t.vx);
  m->linear().y(t.vy);
  m->angular().z(t.wz);
  cmd_pub_->publish(std::move(m));
}

bool NavigatorComponent::path_blocked(const Pose2D& robot,
                                      std::vector<std::pair<double, double>>& hits) const {
  if (now_s() - scan_time_ > 0.5 || !follower_.active()) return false;
  PathBlockingParams p;
  p.lookahead_m = blocked_lookahead_m_;
  p.half_length = map_params_.footprint.length_m / 2 + map_params_.footprint.margin_m;
  p.half_width = map_params_.footprint.width_m / 2 + map_params_.footprint.margin_m;
  hits = returns_blocking_path(p, follower_.path(), robot, scan_points_, goal_map_);
  // One return alone is noise more often than an obstacle (a grazing beam at a door frame, a
  // mixed pixel): it takes three. The lidar's 1.8° steps put three on something 0.1 m wide from
  // 1.5 m, on a 5 cm chair leg from 0.8 m (nearer, the collision monitor has it anyway).
  return hits.size() >= kBlockingReturns;
}

void NavigatorComponent::cycle() {
  const double now = now_s(), dt = std::clamp(now - last_cycle_s_, 1e-3, 0.2);
  last_cycle_s_ = now;
  if (state_ == State::kIdle) return;
  if (now - goal_since_s_ > goal_timeout_s_) {
    finish("failed: timeout after " + std::to_string(static_cast<int>(goal_timeout_s_)) + " s");
    return;
  }
  const auto pose = robot_pose();
  if (state_ == State::kPlanning) {
    std::optional<PlanResult> r;
    std::vector<double> limits;
    {
      std::lock_guard lock(mutex_);
      if (result_ && result_id_ == job_id_)
        r = std::move(result_), result_.reset(), limits = std::move(result_limits_);
    }
    if (!r) return;
    if (r->status != PlanStatus::kOk) {
      // The start or the path may clear (a person walking away): try again, up to max_replans.
      if (++failed_plans_ >= max_replans_ || r->status == PlanStatus::kInvalidInput ||
          r->status == PlanStatus::kGoalInCollision) {
        finish(std::string("failed: ") + to_string(r->status) + ": " + r->message);
      } else if (pose) {
        request_plan(*pose);
      }
      return;
    }
    failed_plans_ = 0;
    auto path = std::make_unique<nav_msgs::msg::Path>();
    stamp(path->header(), context().now(), "map");
    for (const Pose2D& p : r->path) {
      geometry_msgs::msg::PoseStamped ps;
      ps.header(path->header());
      ps.pose().position().x(p.x);
      ps.pose().position().y(p.y);
      ps.pose().orientation().w(std::cos(p.yaw / 2));
      ps.pose().orientation().z(std::sin(p.yaw / 2));
      path->poses().push_back(ps);
    }
    plan_pub_->publish(std::move(path));
    log().info("plan: " + std::to_string(r->length_m) + " m in " + std::to_string(r->planning_ms) +
               " ms");
    follower_.set_path(r->path, std::move(limits));
    best_distance_ = 1e18;
    progress_s_ = now;
    state_ = State::kFollowing;
    set_status("following");
    return;
  }
  // Following.
  if (!pose) {
    publish_cmd({});
    return;
  }
  std::vector<std::pair<double, double>> hits;
  if (path_blocked(*pose, hits)) {
    // Something new is on the path: stop, put it in this goal's map (a cell per return), plan
    // again.
    for (const auto& [x, y] : hits) {
      const double gx = x - goal_map_.origin_x,
                   gy = y - goal_map_.origin_y;  // origin_yaw 0 (map_server)
      const int ix = static_cast<int>(std::floor(gx / goal_map_.resolution)),
                iy = static_cast<int>(std::floor(gy / goal_map_.resolution));
      if (ix >= 0 && iy >= 0 && ix < goal_map_.width && iy < goal_map_.height)
        goal_map_.data[static_cast<std::size_t>(iy) * goal_map_.width + ix] = 100;
    }
    ++replans_;
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const auto& [x, y] : hits)
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    log().info(str("path blocked by ", hits.size(), " scan returns in [", x0, ", ", y0, "] .. [",
                   x1, ", ", y1, "]: replanning"));
    request_plan(*pose);
    return;
  }
  const FollowerOutput out = follower_.step(*pose, dt);
  if (out.reached) {
    finish("reached");
    return;
  }
  if (out.distance_to_goal < best_distance_ - 0.05)
    best_distance_ = out.distance_to_goal, progress_s_ = now;
  if (now - progress_s_ > stuck_timeout_s_) {
    // Held (by the collision monitor, by something the scan shows but the path check does not
    // count): another plan from here, which counts against max_replans.
    if (++stuck_replans_ >= max_replans_) {
      finish("failed: no progress for " + std::to_string(static_cast<int>(stuck_timeout_s_)) +
             " s, " + std::to_string(stuck_replans_) + " times");
      return;
    }
    ++replans_;
    log().info("no progress for " + std::to_string(stuck_timeout_s_) + " s: replanning");
    request_plan(*pose);
    return;
  }
  publish_cmd(out.command);
}

static const RegisterComponent<NavigatorComponent> kRegistration{"mavi::Navigator"};

}  // namespace mavi::planner
