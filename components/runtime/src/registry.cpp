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
    out << "\n";
  }
  return out.str();
}

}  // namespace mavi
