#include "mavi/runtime/parameters.hpp"

#include <cmath>
#include <sstream>

namespace mavi {
namespace {

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

template <class T>
std::string join(const std::vector<T>& items) {
  std::ostringstream out;
  out << "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out << ", ";
    if constexpr (std::is_same_v<T, bool>) {
      out << (items[i] ? "true" : "false");
    } else {
      out << items[i];
    }
  }
  out << "]";
  return out.str();
}

}  // namespace

std::string parameter_type_name(const ParameterValue& value) {
  static const char* const kNames[] = {"bool",   "int",   "double",   "string",
                                       "bool[]", "int[]", "double[]", "string[]"};
  return kNames[value.index()];
}

std::string to_string(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return "'" + v + "'";
        } else if constexpr (std::is_arithmetic_v<T>) {
          return format_number(static_cast<double>(v));
        } else {
          return join(v);
        }
      },
      value);
}

std::string ParameterDeclaration::allowed() const {
  std::string text = parameter_type_name(default_value);
  if (spec.min || spec.max) {
    text += " in [" + (spec.min ? format_number(*spec.min) : std::string("-inf")) + ", " +
            (spec.max ? format_number(*spec.max) : std::string("inf")) + "]";
  }
  if (!spec.choices.empty()) text += " one of " + join(spec.choices);
  if (!spec.unit.empty()) text += " " + spec.unit;
  return text;
}

std::string ParameterDeclaration::check(const ParameterValue& value) const {
  if (value.index() != default_value.index()) {
    return "is a " + parameter_type_name(value) + ", not a " + parameter_type_name(default_value);
  }
  auto check_number = [&](double v) -> std::string {
    if (!std::isfinite(v)) return "is not a finite number";
    if ((spec.min && v < *spec.min) || (spec.max && v > *spec.max)) return "is out of range";
    return "";
  };
  auto check_choice = [&](const std::string& v) -> std::string {
    if (spec.choices.empty()) return "";
    for (const auto& c : spec.choices) {
      if (c == v) return "";
    }
    return "is not one of the choices";
  };
  return std::visit(
      [&](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, double>) {
          return check_number(static_cast<double>(v));
        } else if constexpr (std::is_same_v<T, std::string>) {
          return check_choice(v);
        } else if constexpr (std::is_same_v<T, std::vector<std::int64_t>> ||
                             std::is_same_v<T, std::vector<double>>) {
          for (const auto& e : v) {
            if (auto why = check_number(static_cast<double>(e)); !why.empty())
              return "has an element that " + why;
          }
          return "";
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          for (const auto& e : v) {
            if (auto why = check_choice(e); !why.empty()) return "has an element that " + why;
          }
          return "";
        } else {
          return "";
        }
      },
      value);
}

void ParameterSchema::add(ParameterDeclaration declaration) {
  if (find(declaration.name)) {
    throw ParameterError("parameter '" + declaration.name + "' declared twice");
  }
  if (auto why = declaration.check(declaration.default_value); !why.empty()) {
    throw ParameterError("default of parameter '" + declaration.name + "' " + why +
                         " (allowed: " + declaration.allowed() + ")");
  }
  declarations_.push_back(std::move(declaration));
}

const ParameterDeclaration* ParameterSchema::find(const std::string& name) const {
  for (const auto& d : declarations_) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

Parameters::Parameters(const ParameterSchema& schema,
                       const std::map<std::string, ParameterValue>& values,
                       const std::string& source) {
  for (const auto& d : schema.declarations()) values_[d.name] = d.default_value;
  for (const auto& [name, value] : values) {
    const ParameterDeclaration* d = schema.find(name);
    if (!d) {
      std::string known;
      for (const auto& k : schema.declarations()) known += (known.empty() ? "" : ", ") + k.name;
      throw ParameterError(source + ": unknown parameter '" + name +
                           "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    if (auto why = d->check(value); !why.empty()) {
      throw ParameterError(source + ": parameter '" + name + "' = " + to_string(value) + " " + why +
                           " (allowed: " + d->allowed() + ")");
    }
    values_[name] = value;
  }
}

const ParameterValue& Parameters::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw ParameterError("parameter '" + name + "' was not declared");
  return it->second;
}

}  // namespace mavi
