#pragma once
// Quality of service of a topic endpoint, as DDS (and ROS 2) define it. Code gives each endpoint
// its default; the launch file may override any field per topic (QosOverrides), and that is the
// only other place QoS is set.
#include <map>
#include <optional>
#include <string>

#include "mavi/runtime/time.hpp"

namespace YAML {
class Node;
}

namespace mavi {

struct Qos {
  enum class Reliability { kReliable, kBestEffort };
  enum class Durability { kVolatile, kTransientLocal };
  enum class Liveliness { kAutomatic, kManualByTopic };

  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int depth = 10;        // KEEP_LAST history depth, >= 1
  Duration deadline{0};  // 0 = none; else the maximum expected gap between samples
  Liveliness liveliness = Liveliness::kAutomatic;
  Duration liveliness_lease{0};  // 0 = infinite

  // Presets, as rclcpp names them.
  static Qos reliable(int depth = 10);
  static Qos sensor_data();           // best effort, depth 5: fresh data beats complete data
  static Qos latched(int depth = 1);  // reliable + transient local: late joiners get the last value

  Qos& keep_last(int d) {
    depth = d;
    return *this;
  }
  Qos& best_effort() {
    reliability = Reliability::kBestEffort;
    return *this;
  }
  Qos& transient_local() {
    durability = Durability::kTransientLocal;
    return *this;
  }
  Qos& with_deadline(Duration d) {
    deadline = d;
    return *this;
  }

  std::string to_string() const;
  bool operator==(const Qos&) const = default;
};

// Partial QoS from the launch file: only the fields given replace the code default.
struct QosOverride {
  std::optional<Qos::Reliability> reliability;
  std::optional<Qos::Durability> durability;
  std::optional<int> depth;
  std::optional<Duration> deadline;
  std::optional<Qos::Liveliness> liveliness;
  std::optional<Duration> liveliness_lease;
};

class QosOverrides {
 public:
  // `node`: map of topic -> {reliability: reliable|best_effort, durability: volatile|
  // transient_local, depth: N, deadline_s: x, liveliness: automatic|manual_by_topic,
  // liveliness_lease_s: x}. Unknown keys or values throw std::runtime_error naming `source`+line.
  static QosOverrides from_yaml(const YAML::Node& node, const std::string& source);

  void set(const std::string& topic, QosOverride o) { overrides_[topic] = o; }
  Qos apply(const std::string& topic, Qos base) const;
  const std::map<std::string, QosOverride>& entries() const { return overrides_; }

 private:
  std::map<std::string, QosOverride> overrides_;
};

}  // namespace mavi
