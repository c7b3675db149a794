#include "mavi/locomotion/command_sources.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

namespace mavi::locomotion {
namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    const bool marked = n.IsDefined() && n.Mark().line >= 0;
    throw CommandSourcesError(source_ + (marked ? ":" + std::to_string(n.Mark().line + 1) : "") +
                              ": " + what);
  }
  void only_keys(const YAML::Node& n, const std::string& where,
                 const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, where + " must be a map");
    std::string list;
    for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
    for (const auto& entry : n) {
      const std::string key = entry.first.Scalar();
      if (!allowed.count(key))
        fail(entry.first, "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
    }
    for (const auto& k : allowed)
      if (!n[k]) fail(n, where + " has no '" + k + "'");
  }
  template <class T>
  T get(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, "'" + key + "' is not " + type_name<T>());
    }
  }

 private:
  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, std::string>) return "a string";
    if constexpr (std::is_same_v<T, double>) return "a number";
    return "an integer";
  }
  std::string source_;
};

bool is_name_segment(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

}  // namespace

const CommandSource* CommandSources::find(const std::string& name) const {
  for (const auto& s : sources)
    if (s.name == name) return &s;
  return nullptr;
}

CommandSources parse_command_sources(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw CommandSourcesError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const Reader r(source);
  r.only_keys(root, "the command sources", {"default_source", "sources"});
  CommandSources out;
  const YAML::Node list = root["sources"];
  if (!list.IsSequence() || list.size() == 0)
    r.fail(list, "'sources' must be a list of at least one {name, priority, timeout_s}");
  for (const YAML::Node& entry : list) {
    r.only_keys(entry, "a source", {"name", "priority", "timeout_s"});
    CommandSource s;
    s.name = r.get<std::string>(entry["name"], "name");
    if (!is_name_segment(s.name))
      r.fail(entry["name"], "source name '" + s.name +
                                "' is not a topic name segment ([A-Za-z0-9_], no leading digit)");
    if (out.find(s.name)) r.fail(entry["name"], "source '" + s.name + "' twice");
    const auto priority = r.get<long long>(entry["priority"], "priority");
    if (priority < 0 || priority > 1000)
      r.fail(entry["priority"], "priority of '" + s.name + "' = " + std::to_string(priority) +
                                    " (allowed: 0 to 1000)");
    s.priority = static_cast<int>(priority);
    s.timeout_s = r.get<double>(entry["timeout_s"], "timeout_s");
    if (!(s.timeout_s >= 0.01 && s.timeout_s <= 10))
      r.fail(entry["timeout_s"], "timeout_s of '" + s.name + "' = " + std::to_string(s.timeout_s) +
                                     " (allowed: 0.01 to 10 s)");
    out.sources.push_back(s);
  }
  out.default_source = r.get<std::string>(root["default_source"], "default_source");
  if (!out.find(out.default_source))
    r.fail(root["default_source"],
           "default_source '" + out.default_source + "' is not one of the sources");
  return out;
}

CommandSources load_command_sources(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CommandSourcesError(path + ": cannot open the command sources");
  std::stringstream text;
  text << in.rdbuf();
  return parse_command_sources(text.str(), path);
}

}  // namespace mavi::locomotion
