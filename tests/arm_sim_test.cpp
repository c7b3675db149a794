// The arm on the simulated MAVI, in real time: mavi::Simulator (gravity on the arm, pushes on the
// tool, an object in the gripper), mavi::Dcm over the pty and mavi::Manipulator. The ground truth
// is the simulator's sim/arm_joints: the servos' true positions, not what the DCM reads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "geometry_msgs/msg/PoseStamped.hpp"
#include "geometry_msgs/msg/WrenchStamped.hpp"
#include "mavi/manipulator/arm_description.hpp"
#include "mavi/manipulator/tool_frame.hpp"
#include "mavi/robot/robot_description.hpp"
#include "mavi/runtime/registry.hpp"
#include "mavi/runtime/runtime.hpp"
#include "mavi_msgs/msg/ArmStatus.hpp"
#include "mavi_msgs/msg/GripperCommand.hpp"
#include "mavi_msgs/msg/GripperState.hpp"
#include "realtime_priorities.hpp"
#include "sensor_msgs/msg/JointState.hpp"

namespace {

using namespace std::chrono_literals;
using namespace mavi;
using namespace mavi::manipulator;

Parameters resolve(const std::string& type, const std::map<std::string, ParameterValue>& values) {
  return Parameters(ComponentRegistry::instance().get(type).description.parameters, values, "test");
}

const ArmDescription kArm = load_arm_description(
    std::string(MAVI_SOURCE_DIR) + "/params/arm.yaml",
    robot::RobotDescription::load(std::string(MAVI_SOURCE_DIR) + "/params/mavi.urdf"));

class ArmSim : public ::testing::Test {
 protected:
  void SetUp() override {
    RuntimeOptions options;
    options.enable_dds = false;
    options.diagnostics_period = Duration(0);
    runtime_ = std::make_unique<Runtime>(options);
    const std::string link = "/tmp/mavi_arm_" + std::to_string(getpid());
    runtime_->add_component(
        "mavi::Simulator", "sim",
        resolve("mavi::Simulator",
                {{"link", link},
                 {"camera_rate_hz", 0.0},
                 {"lidar_link", std::string()},
                 {"status_period_s", 0.0},
                 {"realtime_priority", std::int64_t{mavi::testing::kDevicePriority}},
                 {"gripper_objects", std::vector<double>{0.04, 0.0}},
                 {"seed", std::int64_t{5}}}));
    runtime_->executor("control",
                       ThreadSettings{.realtime_priority = mavi::testing::kControlPriority});
    // Torque is the DCM's (no controller switches it): on at start, as params/dcm.yaml has it.
    runtime_->add_component("mavi::Dcm", "dcm",
                            resolve("mavi::Dcm", {{"port", link}, {"torque_on_start", true}}),
                            "control");
    runtime_->add_component("mavi::Manipulator", "manipulator", resolve("mavi::Manipulator", {}),
                            "control");
    ComponentContext& test = runtime_->create_context("test");
    status_sub_ = test.create_subscription<mavi_msgs::msg::ArmStatus>(
        "arm/status", Qos::latched(1), [this](std::shared_ptr<const mavi_msgs::msg::ArmStatus> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          status_ = *m;
        });
    wrench_sub_ = test.create_subscription<geometry_msgs::msg::WrenchStamped>(
        "arm/wrench", Qos::reliable(10),
        [this](std::shared_ptr<const geometry_msgs::msg::WrenchStamped> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          wrench_ = *m;
          const auto& f = m->wrench().force();
          if (recording_)
            largest_wrench_ = std::max(largest_wrench_, std::hypot(f.x(), f.y(), f.z()));
        });
    truth_sub_ = test.create_subscription<sensor_msgs::msg::JointState>(
        "sim/arm_joints", Qos::reliable(10),
        [this](std::shared_ptr<const sensor_msgs::msg::JointState> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          JointVector q{};
          for (std::size_t j = 0; j < 6; ++j) q[j] = m->position()[j];
          truth_ = q;
          ++truth_count_;
          if (recording_) track_.push_back(q);
        });
    gripper_sub_ = test.create_subscription<mavi_msgs::msg::GripperState>(
        "gripper/state", Qos::latched(1),
        [this](std::shared_ptr<const mavi_msgs::msg::GripperState> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          gripper_ = *m;
        });
    base_gripper_sub_ = test.create_subscription<mavi_msgs::msg::GripperState>(
        "base_gripper/state", Qos::latched(1),
        [this](std::shared_ptr<const mavi_msgs::msg::GripperState> m) {
          std::lock_guard<std::mutex> lock(mutex_);
          base_gripper_ = *m;
        });
    pose_goal_ =
        test.create_publisher<geometry_msgs::msg::PoseStamped>("arm/pose_goal", Qos::reliable(10));
    joint_goal_ =
        test.create_publisher<sensor_msgs::msg::JointState>("arm/joint_goal", Qos::reliable(10));
    push_ = test.create_publisher<geometry_msgs::msg::WrenchStamped>("sim/tool_push",
                                                                     Qos::reliable(10));
    gripper_cmd_ =
        test.create_publisher<mavi_msgs::msg::GripperCommand>("gripper/command", Qos::reliable(10));
    base_gripper_cmd_ = test.create_publisher<mavi_msgs::msg::GripperCommand>(
        "base_gripper/command", Qos::reliable(10));
    runtime_->start();
    // Start-up: the DCM scans and configures the bus, torque comes on, joint_states flow.
    ASSERT_TRUE(wait_for(
        [this] {
          return truth_count_ > 0 &&
                 status_.header().stamp().sec() + status_.header().stamp().nanosec() > 0;
        },
        5s));
    std::this_thread::sleep_for(1500ms);
  }
  void TearDown() override { runtime_->stop(); }

  template <class Predicate>
  bool wait_for(Predicate done, std::chrono::milliseconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (done()) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  // Waits for the goal after `goal_before` to end; returns its status.
  mavi_msgs::msg::ArmStatus wait_for_result(std::uint32_t goal_before,
                                            std::chrono::milliseconds limit) {
    wait_for([&] { return status_.goal_id() > goal_before && status_.state() != "moving"; }, limit);
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }
  std::uint32_t goal_id() {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_.goal_id();
  }
  JointVector truth() {
    std::lock_guard<std::mutex> lock(mutex_);
    return truth_;
  }
  void joint_goal(const std::vector<std::string>& names, const std::vector<double>& values) {
    auto m = std::make_unique<sensor_msgs::msg::JointState>();
    m->name(names);
    m->position(values);
    joint_goal_->publish(std::move(m));
  }
  void pose_goal(const ArmPose& p) {
    Vec3 position;
    Eigen::Quaterniond q;
    base_from_arm_pose(kArm.mount, p, position, q);
    auto m = std::make_unique<geometry_msgs::msg::PoseStamped>();
    m->header().frame_id("base_link");
    m->pose().position().x(position[0]);
    m->pose().position().y(position[1]);
    m->pose().position().z(position[2]);
    m->pose().orientation().w(q.w());
    m->pose().orientation().x(q.x());
    m->pose().orientation().y(q.y());
    m->pose().orientation().z(q.z());
    pose_goal_->publish(std::move(m));
  }
  void push(const Vec3& force) {
    auto m = std::make_unique<geometry_msgs::msg::WrenchStamped>();
    m->header().frame_id("base_link");
    m->wrench().force().x(force[0]);
    m->wrench().force().y(force[1]);
    m->wrench().force().z(force[2]);
    push_->publish(std::move(m));
  }
  // From the sim's start (the arm stretched out, a singular pose) to a bent elbow.
  void bend_the_arm() {
    const auto before = goal_id();
    joint_goal({"shoulder", "elbow", "wrist_yaw"}, {0.6, 1.4, -0.8});
    const auto s = wait_for_result(before, 10s);
    ASSERT_EQ(s.result(), "reached") << s.reason();
  }

  std::unique_ptr<Runtime> runtime_;
  std::mutex mutex_;
  mavi_msgs::msg::ArmStatus status_;
  geometry_msgs::msg::WrenchStamped wrench_;
  mavi_msgs::msg::GripperState gripper_, base_gripper_;
  JointVector truth_{};
  std::uint64_t truth_count_ = 0;
  bool recording_ = false;
  double largest_wrench_ = 0;  // N, while recording
  std::vector<JointVector> track_;
  std::shared_ptr<Subscription<mavi_msgs::msg::ArmStatus>> status_sub_;
  std::shared_ptr<Subscription<geometry_msgs::msg::WrenchStamped>> wrench_sub_;
  std::shared_ptr<Subscription<sensor_msgs::msg::JointState>> truth_sub_;
  std::shared_ptr<Subscription<mavi_msgs::msg::GripperState>> gripper_sub_, base_gripper_sub_;
  std::shared_ptr<Publisher<geometry_msgs::msg::PoseStamped>> pose_goal_;
  std::shared_ptr<Publisher<sensor_msgs::msg::JointState>> joint_goal_;
  std::shared_ptr<Publisher<geometry_msgs::msg::WrenchStamped>> push_;
  std::shared_ptr<Publisher<mavi_msgs::msg::GripperCommand>> gripper_cmd_, base_gripper_cmd_;
};

TEST_F(ArmSim, ACartesianMoveKeepsTheToolWithinFiveMillimetresOfTheLine) {
  bend_the_arm();
  const ArmPose start = forward_kinematics(kArm.geometry, truth());
  // 0.25 m across the front and 2 cm up (the lift's 7 mm/s takes its share of the time), the tool
  // turning by 0.3 rad on the way.
  ArmPose goal = start;
  goal.x += 0.12;
  goal.y -= 0.22;
  goal.z += 0.02;
  goal.yaw += 0.3;
  const auto before = goal_id();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    track_.clear();
    recording_ = true;
  }
  pose_goal(goal);
  const auto s = wait_for_result(before, 20s);
  std::this_thread::sleep_for(200ms);
  std::lock_guard<std::mutex> lock(mutex_);
  recording_ = false;
  ASSERT_EQ(s.result(), "reached") << s.reason();
  ASSERT_GT(track_.size(), 100u);
  const double lx = goal.x - start.x, ly = goal.y - start.y, lz = goal.z - start.z;
  const double len = std::sqrt(lx * lx + ly * ly + lz * lz);
  double worst = 0;
  for (const JointVector& q : track_) {
    for (std::size_t j = 0; j < 6; ++j) {
      ASSERT_GE(q[j], kArm.limits.lower[j]) << kArm.joint_names[j];
      ASSERT_LE(q[j], kArm.limits.upper[j]) << kArm.joint_names[j];
    }
    const ArmPose p = forward_kinematics(kArm.geometry, q);
    const double px = p.x - start.x, py = p.y - start.y, pz = p.z - start.z;
    const double along = std::clamp((px * lx + py * ly + pz * lz) / len, 0.0, len);
    const double ox = px - along * lx / len, oy = py - along * ly / len, oz = pz - along * lz / len;
    worst = std::max(worst, std::sqrt(ox * ox + oy * oy + oz * oz));
  }
  std::printf(
      "tool's largest deviation from the line: %.2f mm over %zu samples; largest wrench estimate "
      "%.1f N\n",
      worst * 1000, track_.size(), largest_wrench_);
  EXPECT_LE(worst, 0.005);
  const ArmPose end = forward_kinematics(kArm.geometry, truth_);
  EXPECT_NEAR(end.x, goal.x, 0.002);
  EXPECT_NEAR(end.y, goal.y, 0.002);
  EXPECT_NEAR(end.z, goal.z, 0.002);
}

TEST_F(ArmSim, APushOnTheToolStopsTheArmAndTheWrenchPointsAlongThePush) {
  bend_the_arm();
  const auto before = goal_id();
  joint_goal({"shoulder"}, {-0.8});  // a long swing
  ASSERT_TRUE(
      wait_for([&] { return status_.goal_id() > before && status_.state() == "moving"; }, 2s));
  std::this_thread::sleep_for(400ms);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_LT(std::hypot(wrench_.wrench().force().x(), wrench_.wrench().force().y(),
                         wrench_.wrench().force().z()),
              5.0)
        << "moving freely is no contact";
  }
  // Something in the way: a push down and to the side, growing at 40 N/s (as the arm presses
  // into it), that stays at the level it reached once the arm stops pressing.
  const Vec3 d{0.3 / std::sqrt(1.18), 0.3 / std::sqrt(1.18), -1.0 / std::sqrt(1.18)};
  double f = 0;
  bool stopped = false;
  for (int i = 0; i < 100 && !stopped; ++i) {
    f += 0.4;
    push({f * d[0], f * d[1], f * d[2]});
    std::this_thread::sleep_for(10ms);
    std::lock_guard<std::mutex> lock(mutex_);
    stopped = status_.goal_id() > before && status_.state() == "holding";
  }
  ASSERT_TRUE(stopped) << "no stop with " << f << " N on the tool";
  mavi_msgs::msg::ArmStatus s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = status_;
  }
  EXPECT_EQ(s.result(), "aborted");
  EXPECT_NE(s.reason().find("collision"), std::string::npos) << s.reason();
  std::printf("stopped at %.1f N of push: %s\n", f, s.reason().c_str());
  EXPECT_LT(f, 22.0);
  const JointVector at_stop = truth();
  std::this_thread::sleep_for(500ms);
  const JointVector later = truth();
  EXPECT_NEAR(later[1], at_stop[1], 0.05) << "the shoulder holds";
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& w = wrench_.wrench().force();
  const double norm = std::hypot(w.x(), w.y(), w.z());
  const double cosine = (w.x() * d[0] + w.y() * d[1] + w.z() * d[2]) / norm;
  std::printf(
      "wrench estimate (%.1f, %.1f, %.1f) N for a push of %.1f N along (%.2f, %.2f, %.2f): cos "
      "%.3f\n",
      w.x(), w.y(), w.z(), f, d[0], d[1], d[2], cosine);
  EXPECT_GT(cosine, 0.9);
  EXPECT_NEAR(norm, f, 0.3 * f);
}

TEST_F(ArmSim, TheGripperClosingOnAnObjectReportsAGraspAndTheEmptyOneClosesFully) {
  auto close = std::make_unique<mavi_msgs::msg::GripperCommand>();
  close->action(mavi_msgs::msg::GripperCommand_Constants::CLOSE);
  close->max_force(15.0);
  gripper_cmd_->publish(std::make_unique<mavi_msgs::msg::GripperCommand>(*close));
  base_gripper_cmd_->publish(std::move(close));
  ASSERT_TRUE(wait_for(
      [&] {
        return gripper_.state() != "moving" && gripper_.state() != "idle" && gripper_.state() != "";
      },
      5s));
  ASSERT_TRUE(wait_for(
      [&] {
        return base_gripper_.state() != "moving" && base_gripper_.state() != "idle" &&
               base_gripper_.state() != "";
      },
      5s));
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_EQ(gripper_.state(), "grasped");
  EXPECT_TRUE(gripper_.grasped());
  EXPECT_NEAR(gripper_.object_width(), 0.04, 0.003);
  EXPECT_NEAR(gripper_.force(), 15.0, 5.0);
  std::printf("grasped an object of %.1f mm with %.1f N\n", gripper_.object_width() * 1000,
              gripper_.force());
  EXPECT_EQ(base_gripper_.state(), "reached");
  EXPECT_FALSE(base_gripper_.grasped());
  EXPECT_LT(base_gripper_.width(), 0.002);
}

}  // namespace
