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
// A name may hold placeholders in angle brackets, filled in order when the endpoint is created:
// "cmd_vel/<source>" with create_subscription(kSource, callback, "teleop"); "<topic>" with the
// value of the parameter `topic`; "<command_topic>/<source>" with {"cmd_vel_checked", "teleop"}.
// A port created only under some setting says so in `condition`.
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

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

// The values for a declared name's placeholders, in order: none, one (a string; an empty one is
// none), or several ({"a", "b"}).
class TopicFill {
 public:
  TopicFill() = default;
  TopicFill(const char* value) : TopicFill(std::string(value)) {}  // NOLINT: implicit on purpose
  TopicFill(const std::string& value) {                            // NOLINT: implicit on purpose
    if (!value.empty()) values_.push_back(value);
  }
  TopicFill(std::initializer_list<std::string> values) : values_(values) {}
  const std::vector<std::string>& values() const { return values_; }

 private:
  std::vector<std::string> values_;
};

// The declared name with its placeholders filled; an error if the values are not one per
// placeholder (a name without one given a value, or a name with one left as "<n>"), or if one is
// empty.
std::string fill_topic(const std::string& declared, const TopicFill& fill);

// Whether a created topic is an instance of a declared name (each placeholder stands for one or
// more characters).
bool topic_matches(const std::string& declared, const std::string& topic);

}  // namespace mavi
