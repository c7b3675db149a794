// mavi::OperatorStation: what the pages' commands do (the rest: operator_station_component.cpp).
#include <cmath>

#include "mavi/geometry/time_conversions.hpp"
#include "mavi/runtime/stamp.hpp"
#include "operator_station_component.hpp"
#include "page_messages.hpp"

namespace mavi::station {

void OperatorStationComponent::driver_changed() {
  // Whoever drove has no say any more: what its streams were doing stops now.
  if (drive_watchdog_.cut()) publish_drive(0, 0, 0);
  if (arm_watchdog_.cut()) publish_arm_twist({0, 0, 0, 0, 0, 0});
}

void OperatorStationComponent::handle(ClientId client, const ControlCommand& command) {
  if (!pages_.count(client)) return;  // gone meanwhile
  if (needs_driver(command) && !lease_.drives(client)) {
    refuse(client, std::string(type_name(command)), lease_.who_drives(client));
    return;
  }
  const double now = now_s();
  std::visit(
      [&](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, TimeSync>) {
          send(client, time_json(c.t0, now));
        } else if constexpr (std::is_same_v<T, VideoSelect>) {
          watch(client, c);
        } else if constexpr (std::is_same_v<T, Painted>) {
          if (lease_.drives(client)) downlink_latency_.add(now, c.paint - c.stamp);
        } else if constexpr (std::is_same_v<T, Drive>) {
          drive_watchdog_.command(now, c.vx != 0 || c.vy != 0 || c.wz != 0);
          publish_drive(c.vx, c.vy, c.wz);
        } else if constexpr (std::is_same_v<T, ArmTwist>) {
          arm_watchdog_.command(
              now, c.vx != 0 || c.vy != 0 || c.vz != 0 || c.wx != 0 || c.wy != 0 || c.wz != 0);
          publish_arm_twist(c);
        } else if constexpr (std::is_same_v<T, ArmPoseGoal>) {
          publish_arm_pose(c.x, c.y, c.z, c.roll, c.pitch, c.yaw);
        } else if constexpr (std::is_same_v<T, ArmNamed>) {
          for (const NamedPose& p : named_poses_)
            if (p.name == c.name) publish_arm_pose(p.x, p.y, p.z, p.roll, p.pitch, p.yaw);
        } else if constexpr (std::is_same_v<T, GripperAction>) {
          auto m = std::make_unique<mavi_msgs::msg::GripperCommand>();
          stamp(m->header(), context().now(), "");
          m->action(c.close ? mavi_msgs::msg::GripperCommand_Constants::CLOSE
                            : mavi_msgs::msg::GripperCommand_Constants::OPEN);
          m->max_force(c.force);
          grippers_.at(c.gripper)->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, HeadOrientation>) {
          auto m = std::make_unique<geometry_msgs::msg::QuaternionStamped>();
          m->header().stamp(time_msg_from_seconds(c.stamp));
          m->header().frame_id("base_link");
          m->quaternion().w(c.qw);
          m->quaternion().x(c.qx);
          m->quaternion().y(c.qy);
          m->quaternion().z(c.qz);
          hmd_->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, NavGoal>) {
          auto m = std::make_unique<geometry_msgs::msg::PoseStamped>();
          stamp(m->header(), context().now(), "map");
          m->pose().position().x(c.x);
          m->pose().position().y(c.y);
          m->pose().orientation().w(std::cos(c.yaw / 2));
          m->pose().orientation().z(std::sin(c.yaw / 2));
          goal_out_->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, NavCancel>) {
          auto m = std::make_unique<std_msgs::msg::Bool>();
          m->data(true);
          cancel_->publish(std::move(m));
        } else if constexpr (std::is_same_v<T, Estop>) {
          auto m = std::make_unique<std_msgs::msg::Bool>();
          m->data(c.engaged);
          estop_out_->publish(std::move(m));
          if (c.engaged) log().warn(str("emergency stop engaged by page ", client));
        } else if constexpr (std::is_same_v<T, ControlRequest>) {
          control(client, c);
        }
      },
      command);
}

void OperatorStationComponent::control(ClientId client, const ControlRequest& request) {
  DriverLease::Outcome o;
  switch (request.action) {
    case ControlRequest::Action::kTake:
      o = lease_.take(client);
      break;
    case ControlRequest::Action::kRelease:
      o = lease_.release(client);
      break;
    case ControlRequest::Action::kHandOver:
      o = lease_.hand_over(client, request.to);
      break;
  }
  if (!o.ok) {
    refuse(client, std::string("control"), o.reason);
    return;
  }
  if (!o.changed) return;
  driver_changed();
  for (const auto& [id, page] : pages_)
    send(id, control_json(lease_.driver(), id, lease_.clients()));
  log().info(lease_.driver() ? str("page ", *lease_.driver(), " drives") : str("nobody drives"));
}

void OperatorStationComponent::publish_drive(double vx, double vy, double wz) {
  auto m = std::make_unique<geometry_msgs::msg::Twist>();
  m->linear().x(vx);
  m->linear().y(vy);
  m->angular().z(wz);
  drive_->publish(std::move(m));
}

void OperatorStationComponent::publish_arm_twist(const ArmTwist& t) {
  auto m = std::make_unique<geometry_msgs::msg::TwistStamped>();
  stamp(m->header(), context().now(), "base_link");
  m->twist().linear().x(t.vx);
  m->twist().linear().y(t.vy);
  m->twist().linear().z(t.vz);
  m->twist().angular().x(t.wx);
  m->twist().angular().y(t.wy);
  m->twist().angular().z(t.wz);
  arm_twist_->publish(std::move(m));
}

void OperatorStationComponent::publish_arm_pose(double x, double y, double z, double roll,
                                                double pitch, double yaw) {
  auto m = std::make_unique<geometry_msgs::msg::PoseStamped>();
  stamp(m->header(), context().now(), "base_link");
  m->pose().position().x(x);
  m->pose().position().y(y);
  m->pose().position().z(z);
  const Quaternion q = tool_orientation(roll, pitch, yaw);
  m->pose().orientation().w(q.w);
  m->pose().orientation().x(q.x);
  m->pose().orientation().y(q.y);
  m->pose().orientation().z(q.z);
  arm_pose_->publish(std::move(m));
}

void OperatorStationComponent::deadman() {
  const double now = now_s();
  if (drive_watchdog_.expired(now)) publish_drive(0, 0, 0);
  if (arm_watchdog_.expired(now)) publish_arm_twist({0, 0, 0, 0, 0, 0});
}

}  // namespace mavi::station
