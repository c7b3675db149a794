// mavi::Navigator: its ports, parameters, goals and status (navigator_component.hpp).
#include "navigator_component.hpp"

namespace mavi::planner {
namespace {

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

static const RegisterComponent<NavigatorComponent> kRegistration{"mavi::Navigator"};

}  // namespace mavi::planner
