#pragma once
// Typed, declared parameters.
//
// A component declares its parameters once, in a schema (type, default, unit, range or choices,
// description). Values from YAML are checked against that schema before any component is built
// (see parameter_yaml.hpp): a parameter a component did not declare, a value of the wrong type or
// out of range is an error that names the file, line, key, value and what is allowed.
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace mavi {

using ParameterValue =
    std::variant<bool, std::int64_t, double, std::string, std::vector<bool>,
                 std::vector<std::int64_t>, std::vector<double>, std::vector<std::string>>;

// "bool", "int", "double", "string", "bool[]", ...
std::string parameter_type_name(const ParameterValue& value);
std::string to_string(const ParameterValue& value);

struct ParameterSpec {
  std::string unit;           // SI unit, "" if dimensionless
  std::string description;    // one line
  std::optional<double> min;  // for int/double (and each element of their arrays)
  std::optional<double> max;
  std::vector<std::string> choices;  // for string (and string[]); empty = any
};

struct ParameterDeclaration {
  std::string name;
  ParameterValue default_value;
  ParameterSpec spec;

  // What a value must be, for error messages and --describe: "double in [0.1, 1000] Hz".
  std::string allowed() const;
  // Empty if `value` satisfies the declaration (same type, in range, a listed choice), else why
  // not.
  std::string check(const ParameterValue& value) const;
};

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParameterSchema {
 public:
  // Declares a parameter. `int` defaults are stored as int64, `const char*` as string.
  template <class T>
  ParameterSchema& declare(std::string name, T default_value, ParameterSpec spec = {});

  const std::vector<ParameterDeclaration>& declarations() const { return declarations_; }
  const ParameterDeclaration* find(const std::string& name) const;

 private:
  void add(ParameterDeclaration declaration);
  std::vector<ParameterDeclaration> declarations_;
};

// The resolved values of one component: every declared parameter has exactly one value.
class Parameters {
 public:
  Parameters() = default;
  // Defaults of the schema, then `values` on top; every entry of `values` must be declared and
  // valid (else ParameterError naming `source`).
  Parameters(const ParameterSchema& schema, const std::map<std::string, ParameterValue>& values,
             const std::string& source);

  template <class T>
  T get(const std::string& name) const;

  const std::map<std::string, ParameterValue>& values() const { return values_; }

 private:
  const ParameterValue& at(const std::string& name) const;
  std::map<std::string, ParameterValue> values_;
};

template <class T>
ParameterSchema& ParameterSchema::declare(std::string name, T default_value, ParameterSpec spec) {
  ParameterValue value;
  if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long>) {
    value = static_cast<std::int64_t>(default_value);
  } else if constexpr (std::is_same_v<T, const char*>) {
    value = std::string(default_value);
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    value = std::vector<std::int64_t>(default_value.begin(), default_value.end());
  } else {
    value = std::move(default_value);
  }
  add(ParameterDeclaration{std::move(name), std::move(value), std::move(spec)});
  return *this;
}

template <class T>
T Parameters::get(const std::string& name) const {
  const ParameterValue& value = at(name);
  if constexpr (std::is_same_v<T, int>) {
    if (const auto* v = std::get_if<std::int64_t>(&value)) return static_cast<int>(*v);
  } else {
    if (const auto* v = std::get_if<T>(&value)) return *v;
  }
  throw ParameterError("parameter '" + name + "' is a " + parameter_type_name(value) +
                       ", read with another type");
}

}  // namespace mavi
