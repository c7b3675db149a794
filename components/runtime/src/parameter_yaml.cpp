#include "mavi/runtime/parameter_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>

namespace mavi {
namespace {

std::string where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return source;
  return source + ":" + std::to_string(mark.line + 1);
}

// yaml-cpp reads "1.5" as an int64 by truncation in some versions; parse explicitly instead.
bool parse_int(const std::string& text, std::int64_t& out) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(text, &used, 10);  // YAML 1.2: "010" is ten
    if (used != text.size()) return false;
    out = v;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool parse_double(const YAML::Node& node, double& out) {
  try {
    out = node.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool parse_bool(const YAML::Node& node, bool& out) {
  try {
    out = node.as<bool>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

[[noreturn]] void fail(const std::string& at, const std::string& key, const YAML::Node& value,
                       const ParameterDeclaration& d) {
  if (value.IsNull()) {
    throw ParameterError(at + ": parameter '" + key + "' has no value (allowed: " + d.allowed() +
                         ")");
  }
  std::string shown = value.IsScalar() ? "'" + value.Scalar() + "'" : std::string("a non-scalar");
  if (value.IsSequence()) shown = "a list";
  if (value.IsMap()) shown = "a map";
  throw ParameterError(at + ": parameter '" + key + "' = " + shown + " is not a " +
                       parameter_type_name(d.default_value) + " (allowed: " + d.allowed() + ")");
}

template <class T, class Parse>
std::vector<T> read_list(const std::string& at, const std::string& key, const YAML::Node& value,
                         const ParameterDeclaration& d, Parse parse) {
  if (!value.IsSequence()) fail(at, key, value, d);
  std::vector<T> out;
  for (const auto& element : value) {
    T v{};
    if (!element.IsScalar() || !parse(element, v)) fail(where(at, element), key, element, d);
    out.push_back(v);
  }
  return out;
}

ParameterValue read_value(const std::string& at, const std::string& key, const YAML::Node& value,
                          const ParameterDeclaration& d) {
  auto int_of = [](const YAML::Node& n, std::int64_t& v) { return parse_int(n.Scalar(), v); };
  auto double_of = [](const YAML::Node& n, double& v) { return parse_double(n, v); };
  auto bool_of = [](const YAML::Node& n, bool& v) { return parse_bool(n, v); };
  auto string_of = [](const YAML::Node& n, std::string& v) {
    v = n.Scalar();
    return true;
  };
  switch (d.default_value.index()) {
    case 0: {
      bool v;
      if (!value.IsScalar() || !bool_of(value, v)) fail(at, key, value, d);
      return v;
    }
    case 1: {
      std::int64_t v;
      if (!value.IsScalar() || !int_of(value, v)) fail(at, key, value, d);
      return v;
    }
    case 2: {
      double v;
      if (!value.IsScalar() || !double_of(value, v)) fail(at, key, value, d);
      return v;
    }
    case 3: {
      if (!value.IsScalar()) fail(at, key, value, d);
      return value.Scalar();
    }
    case 4: {
      auto list = read_list<bool>(at, key, value, d, bool_of);
      return std::vector<bool>(list.begin(), list.end());
    }
    case 5:
      return read_list<std::int64_t>(at, key, value, d, int_of);
    case 6:
      return read_list<double>(at, key, value, d, double_of);
    default:
      return read_list<std::string>(at, key, value, d, string_of);
  }
}

}  // namespace

Parameters load_parameters(const ParameterSchema& schema, const YAML::Node& node,
                           const std::string& source) {
  if (!node || node.IsNull()) return Parameters(schema, {}, source);
  if (!node.IsMap()) {
    throw ParameterError(where(source, node) + ": parameters must be a map of name: value");
  }
  std::map<std::string, ParameterValue> values;
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    const std::string at = where(source, entry.first);
    const ParameterDeclaration* d = schema.find(key);
    if (!d) {
      // Let Parameters produce the "unknown parameter" message with the list of known ones.
      Parameters(schema, {{key, ParameterValue{}}}, at);
    }
    if (values.count(key)) throw ParameterError(at + ": parameter '" + key + "' given twice");
    const ParameterValue value = read_value(at, key, entry.second, *d);
    // Range and choice checks, with the line of this key.
    Parameters(schema, {{key, value}}, at);
    values[key] = value;
  }
  return Parameters(schema, values, source);
}

Parameters load_parameter_file(const ParameterSchema& schema, const std::string& path) {
  YAML::Node root;
  if (!std::filesystem::is_regular_file(path))
    throw ParameterError(path + ": cannot open parameter file");
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ParameterError(path + ": cannot open parameter file");
  } catch (const YAML::Exception& e) {
    throw ParameterError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const std::exception& e) {
    throw ParameterError(path + ": " + e.what());
  }
  return load_parameters(schema, root, path);
}

}  // namespace mavi
