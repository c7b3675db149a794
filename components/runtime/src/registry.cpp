#include "mavi/runtime/registry.hpp"

#include <sstream>
#include <stdexcept>

namespace mavi {

ComponentRegistry& ComponentRegistry::instance() {
  static ComponentRegistry registry;
  return registry;
}

void ComponentRegistry::add(ComponentType type) {
  const std::string name = type.name;
  if (!types_.emplace(name, std::move(type)).second) {
    throw std::logic_error("component type '" + name + "' registered twice");
  }
}

const ComponentType* ComponentRegistry::find(const std::string& name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> ComponentRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, type] : types_) out.push_back(name);
  return out;
}

const ComponentType& ComponentRegistry::get(const std::string& name) const {
  if (const ComponentType* type = find(name)) return *type;
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  throw std::runtime_error("unknown component type '" + name +
                           "' (known: " + (known.empty() ? "none" : known) + ")");
}

std::vector<std::string> endpoint_mismatches(const ComponentDescription& description,
                                             const std::vector<Endpoint>& endpoints,
                                             bool require_declared) {
  using Dir = TopicDescription::Direction;
  const auto verb = [](Dir d) { return d == Dir::kPublishes ? "publishes" : "subscribes"; };
  std::vector<std::string> out;
  for (const Endpoint& e : endpoints) {
    if (e.declared.empty()) {
      out.push_back(std::string(verb(e.direction)) + " '" + e.topic + "' [" + e.type +
                    "] created without a declared port");
      continue;
    }
    bool found = false;
    for (const TopicDescription& t : description.topics) {
      found |= t.direction == e.direction && t.topic == e.declared && t.type == e.type &&
               topic_matches(t.topic, e.topic);
    }
    if (!found) {
      out.push_back(std::string(verb(e.direction)) + " '" + e.topic + "' [" + e.type +
                    "] from port '" + e.declared + "', which describe() does not list");
    }
  }
  if (require_declared) {
    for (const TopicDescription& t : description.topics) {
      if (!t.condition.empty()) continue;
      bool created = false;
      for (const Endpoint& e : endpoints) {
        created |= e.direction == t.direction && e.declared == t.topic && e.type == t.type;
      }
      if (!created) {
        out.push_back(std::string("describe() says it ") + verb(t.direction) + " '" + t.topic +
                      "' [" + t.type + "], which it did not create");
      }
    }
  }
  return out;
}

std::string describe_component(const ComponentType& type) {
  std::ostringstream out;
  out << type.name << ": " << type.description.summary << "\n";
  out << "parameters:\n";
  if (type.description.parameters.declarations().empty()) out << "  (none)\n";
  for (const auto& d : type.description.parameters.declarations()) {
    out << "  " << d.name << " = " << to_string(d.default_value) << "  (" << d.allowed() << ")";
    if (!d.spec.description.empty()) out << "  " << d.spec.description;
    out << "\n";
  }
  out << "topics:\n";
  if (type.description.topics.empty()) out << "  (none)\n";
  for (const auto& t : type.description.topics) {
    out << "  "
        << (t.direction == TopicDescription::Direction::kPublishes ? "publishes " : "subscribes")
        << " " << t.topic << " [" << t.type << "]";
    if (!t.rate.empty()) out << " " << t.rate;
    if (!t.description.empty()) out << "  " << t.description;
    if (!t.condition.empty()) out << " (" << t.condition << ")";
    out << "\n";
  }
  return out.str();
}

}  // namespace mavi
