#include "mavi/runtime/qos.hpp"
#include "mavi/runtime/topic_name.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mavi {

Qos Qos::reliable(int d) {
  Qos q;
  q.depth = d;
  return q;
}

Qos Qos::sensor_data() {
  Qos q;
  q.reliability = Reliability::kBestEffort;
  q.depth = 5;
  return q;
}

Qos Qos::latched(int d) {
  Qos q;
  q.durability = Durability::kTransientLocal;
  q.depth = d;
  return q;
}

std::string Qos::to_string() const {
  std::ostringstream out;
  out << (reliability == Reliability::kReliable ? "reliable" : "best_effort") << ", "
      << (durability == Durability::kVolatile ? "volatile" : "transient_local") << ", depth "
      << depth;
  if (deadline.count() > 0) out << ", deadline " << to_seconds(deadline) << " s";
  if (liveliness == Liveliness::kManualByTopic) out << ", manual liveliness";
  if (liveliness_lease.count() > 0) out << ", lease " << to_seconds(liveliness_lease) << " s";
  return out.str();
}

namespace {

std::string at(const std::string& source, const YAML::Node& node) {
  return node.Mark().line >= 0 ? source + ":" + std::to_string(node.Mark().line + 1) : source;
}

[[noreturn]] void bad(const std::string& where, const std::string& topic, const std::string& key,
                      const std::string& value, const std::string& allowed) {
  throw std::runtime_error(where + ": qos of topic '" + topic + "': " + key + " = '" + value +
                           "' is not allowed (allowed: " + allowed + ")");
}

Duration seconds_of(const std::string& where, const std::string& topic, const std::string& key,
                    const YAML::Node& v) {
  double s = -1;
  try {
    s = v.as<double>();
  } catch (const YAML::Exception&) {
  }
  if (!std::isfinite(s) || s < 0) bad(where, topic, key, v.Scalar(), "seconds >= 0");
  return from_seconds(s);
}

}  // namespace

QosOverrides QosOverrides::from_yaml(const YAML::Node& node, const std::string& source) {
  QosOverrides result;
  if (!node || node.IsNull()) return result;
  if (!node.IsMap())
    throw std::runtime_error(at(source, node) + ": qos must be a map of topic: {...}");
  for (const auto& entry : node) {
    std::string topic;
    try {
      topic = normalize_topic_name(entry.first.Scalar());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(at(source, entry.first) + ": qos: " + e.what());
    }
    if (result.overrides_.count(topic)) {
      throw std::runtime_error(at(source, entry.first) + ": qos of topic '" + topic +
                               "' given twice");
    }
    if (!entry.second.IsMap()) {
      throw std::runtime_error(at(source, entry.first) + ": qos of topic '" + topic +
                               "' must be a map");
    }
    QosOverride o;
    for (const auto& field : entry.second) {
      const std::string key = field.first.Scalar();
      const std::string where = at(source, field.first);
      const YAML::Node& v = field.second;
      const std::string text = v.IsScalar() ? v.Scalar() : "<non-scalar>";
      if (key == "reliability") {
        if (text == "reliable")
          o.reliability = Qos::Reliability::kReliable;
        else if (text == "best_effort")
          o.reliability = Qos::Reliability::kBestEffort;
        else
          bad(where, topic, key, text, "reliable, best_effort");
      } else if (key == "durability") {
        if (text == "volatile")
          o.durability = Qos::Durability::kVolatile;
        else if (text == "transient_local")
          o.durability = Qos::Durability::kTransientLocal;
        else
          bad(where, topic, key, text, "volatile, transient_local");
      } else if (key == "depth") {
        int d = 0;
        try {
          d = v.as<int>();
        } catch (const YAML::Exception&) {
        }
        if (d < 1 || d > 100000) bad(where, topic, key, text, "integer in [1, 100000]");
        o.depth = d;
      } else if (key == "deadline_s") {
        o.deadline = seconds_of(where, topic, key, v);
      } else if (key == "liveliness") {
        if (text == "automatic")
          o.liveliness = Qos::Liveliness::kAutomatic;
        else if (text == "manual_by_topic")
          o.liveliness = Qos::Liveliness::kManualByTopic;
        else
          bad(where, topic, key, text, "automatic, manual_by_topic");
      } else if (key == "liveliness_lease_s") {
        o.liveliness_lease = seconds_of(where, topic, key, v);
      } else {
        throw std::runtime_error(where + ": qos of topic '" + topic + "': unknown key '" + key +
                                 "' (known: reliability, durability, depth, deadline_s, "
                                 "liveliness, liveliness_lease_s)");
      }
    }
    result.set(topic, o);
  }
  return result;
}

Qos QosOverrides::apply(const std::string& topic, Qos base) const {
  auto it = overrides_.find(normalize_topic_name(topic));
  if (it == overrides_.end()) return base;
  const QosOverride& o = it->second;
  if (o.reliability) base.reliability = *o.reliability;
  if (o.durability) base.durability = *o.durability;
  if (o.depth) base.depth = *o.depth;
  if (o.deadline) base.deadline = *o.deadline;
  if (o.liveliness) base.liveliness = *o.liveliness;
  if (o.liveliness_lease) base.liveliness_lease = *o.liveliness_lease;
  return base;
}

}  // namespace mavi
