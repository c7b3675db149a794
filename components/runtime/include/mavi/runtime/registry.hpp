#pragma once
// The registry of component types: what the bringup instantiates by name, and what
// `mavi_bringup --describe <type>` prints.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mavi/runtime/component.hpp"
#include "mavi/runtime/parameters.hpp"

namespace mavi {

struct ComponentDescription {
  std::string summary;  // one line
  ParameterSchema parameters;
  std::vector<TopicDescription> topics;
};

struct ComponentType {
  std::string name;  // "mavi::Talker"
  ComponentDescription description;
  std::function<std::unique_ptr<Component>(ComponentContext&)> factory;
};

class ComponentRegistry {
 public:
  static ComponentRegistry& instance();

  void add(ComponentType type);  // throws on a duplicate name
  const ComponentType* find(const std::string& name) const;
  std::vector<std::string> names() const;
  // find() or a std::runtime_error that lists the known types.
  const ComponentType& get(const std::string& name) const;

 private:
  std::map<std::string, ComponentType> types_;
};

// One static instance per component type, in the component's .cpp file. The component library
// must be linked whole (CMake: $<LINK_LIBRARY:WHOLE_ARCHIVE,...>) so the linker keeps it.
template <class T>
struct RegisterComponent {
  explicit RegisterComponent(const char* name) {
    ComponentRegistry::instance().add(
        ComponentType{name, T::describe(),
                      [](ComponentContext& context) { return std::make_unique<T>(context); }});
  }
};

// What a component created against what its description declares: one line per endpoint created
// without a port or not among the declared topics, and, with `require_declared`, per declared
// topic (without a condition) that it never created. Empty: they agree.
std::vector<std::string> endpoint_mismatches(const ComponentDescription& description,
                                             const std::vector<Endpoint>& endpoints,
                                             bool require_declared);

// The text of `mavi_bringup --describe`.
std::string describe_component(const ComponentType& type);

}  // namespace mavi
