#pragma once
// A topic a component publishes or subscribes, declared once: its name, message type, QoS
// (the code default; params may override it per topic), rate and meaning. The same declaration
// creates the endpoint (ComponentContext::create_publisher(port) / create_subscription(port, ...))
// and describes it (describe() lists the component's ports), so `--describe` cannot drift from
// what runs: the runtime refuses a component that creates an endpoint its description does not
// declare (Runtime::add_component), as Drake's systems declare a port once and introspect it.
//
//   const auto kOdom = publishes<nav_msgs::msg::Odometry>("odom", Qos::reliable(10), "rate_hz",
//                                                         "odom -> base_link");
//   describe(): d.topics = {kOdom.describe(), ...};
//   constructor: odom_ = context.create_publisher(kOdom);
//
// A name may hold one placeholder in angle brackets, filled when the endpoint is created:
// "cmd_vel/<source>" with create_subscription(kSource, callback, "teleop"); "<topic>" with the
// value of the parameter `topic`. A port created only under some setting says so in `condition`.
#include <stdexcept>
#include <string>

#include "mavi/runtime/message_traits.hpp"
#include "mavi/runtime/qos.hpp"

namespace mavi {

struct TopicDescription {
  enum class Direction { kPublishes, kSubscribes };
  Direction direction;
  std::string topic;  // as declared, with its placeholder if any
  std::string type;   // ROS 2 name, e.g. "std_msgs/msg/String"
  std::string rate;   // e.g. "100 Hz", "on command"
  std::string description;
  std::string condition;  // empty: always created; else when, e.g. "when collision_monitor"
};

template <class T>
struct Port {
  TopicDescription::Direction direction;
  std::string topic;
  Qos qos;
  std::string rate;
  std::string description;
  std::string condition;

  TopicDescription describe() const {
    return {direction, topic, MessageTraits<T>::kName, rate, description, condition};
  }
  // The same port with QoS taken from parameters (a demo's depth, say) instead of the default.
  Port with_qos(const Qos& q) const {
    Port p = *this;
    p.qos = q;
    return p;
  }
  // The same port created only under a setting (for describe()).
  Port when(std::string setting) const {
    Port p = *this;
    p.condition = std::move(setting);
    return p;
  }
};

template <class T>
Port<T> publishes(std::string topic, Qos qos, std::string rate, std::string description) {
  return {TopicDescription::Direction::kPublishes,
          std::move(topic),
          qos,
          std::move(rate),
          std::move(description),
          {}};
}

template <class T>
Port<T> subscribes(std::string topic, Qos qos, std::string rate, std::string description) {
  return {TopicDescription::Direction::kSubscribes,
          std::move(topic),
          qos,
          std::move(rate),
          std::move(description),
          {}};
}

// The declared name with its placeholder filled; an error if `fill` is given for a name without
// a placeholder, or none for a name with one (the component would create a topic named "<n>").
std::string fill_topic(const std::string& declared, const std::string& fill);

// Whether a created topic is an instance of a declared name.
bool topic_matches(const std::string& declared, const std::string& topic);

}  // namespace mavi
