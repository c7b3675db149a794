#include "launch_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include <arpa/inet.h>

#include "mavi/runtime/parameter_yaml.hpp"
#include "mavi/runtime/registry.hpp"

namespace mavi::bringup {
namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  std::string at(const YAML::Node& node) const {
    return node.Mark().line >= 0 ? path_ + ":" + std::to_string(node.Mark().line + 1) : path_;
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    throw LaunchError(at(node) + ": " + what);
  }

  // Every key of `map` must be one of `allowed`: a typo is an error, not a silent default.
  void only_keys(const YAML::Node& map, const std::string& what,
                 std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) fail(map, what + " must be a map");
    std::set<std::string> seen;
    for (const auto& entry : map) {
      const std::string key = entry.first.Scalar();
      if (!seen.insert(key).second) fail(entry.first, "key '" + key + "' given twice in " + what);
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(entry.first, "unknown key '" + key + "' in " + what + " (allowed: " + list + ")");
      }
    }
  }

  std::string scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be a scalar");
    return node.Scalar();
  }

  int integer(const YAML::Node& node, const std::string& what, int lo, int hi) const {
    int v = 0;
    try {
      v = node.as<int>();
    } catch (const YAML::Exception&) {
      fail(node, what + " = '" + (node.IsScalar() ? node.Scalar() : "?") +
                     "' is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "]");
    }
    if (v < lo || v > hi) {
      fail(node, what + " = " + std::to_string(v) + " is out of range [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
    }
    return v;
  }

  bool boolean(const YAML::Node& node, const std::string& what) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node, what + " must be true or false");
    }
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

DiscoveryConfig read_discovery(const Reader& r, const YAML::Node& node) {
  DiscoveryConfig d;
  if (!node) return d;
  r.only_keys(node, "discovery", {"mode", "peers", "server"});
  const std::string mode = node["mode"] ? r.scalar(node["mode"], "discovery.mode") : "multicast";
  if (mode == "multicast") {
    d.mode = DiscoveryConfig::Mode::kMulticast;
  } else if (mode == "static_peers") {
    d.mode = DiscoveryConfig::Mode::kStaticPeers;
    if (!node["peers"] || !node["peers"].IsSequence()) {
      r.fail(node, "discovery mode static_peers needs peers: [ip, ...]");
    }
    for (const auto& p : node["peers"]) {
      const std::string peer = r.scalar(p, "discovery.peers entry");
      in_addr address{};
      if (inet_pton(AF_INET, peer.c_str(), &address) != 1) {
        r.fail(p, "discovery peer '" + peer + "' is not an IPv4 address");
      }
      d.peers.push_back(peer);
    }
  } else if (mode == "server") {
    d.mode = DiscoveryConfig::Mode::kServer;
    if (!node["server"]) r.fail(node, "discovery mode server needs server: ip:port");
    d.server = r.scalar(node["server"], "discovery.server");
    const auto colon = d.server.rfind(':');
    in_addr address{};
    int port = -1;
    if (colon != std::string::npos) {
      try {
        std::size_t used = 0;
        port = std::stoi(d.server.substr(colon + 1), &used);
        if (used != d.server.size() - colon - 1) port = -1;
      } catch (const std::exception&) {
      }
    }
    if (colon == std::string::npos ||
        inet_pton(AF_INET, d.server.substr(0, colon).c_str(), &address) != 1 || port < 1 ||
        port > 65535) {
      r.fail(node["server"],
             "discovery.server = '" + d.server + "' is not <IPv4 address>:<port 1-65535>");
    }
  } else {
    r.fail(node["mode"],
           "discovery.mode = '" + mode + "' (allowed: multicast, static_peers, server)");
  }
  return d;
}

ThreadSpec read_thread(const Reader& r, const std::string& name, const YAML::Node& node) {
  ThreadSpec t;
  t.name = name;
  if (node.IsNull()) return t;
  r.only_keys(node, "thread '" + name + "'", {"realtime_priority", "cpu", "lock_memory"});
  if (node["realtime_priority"])
    t.settings.realtime_priority = r.integer(node["realtime_priority"], "realtime_priority", 0, 99);
  if (node["cpu"]) t.settings.cpu = r.integer(node["cpu"], "cpu", -1, 1023);
  if (node["lock_memory"]) t.settings.lock_memory = r.boolean(node["lock_memory"], "lock_memory");
  return t;
}

ComponentSpec read_component(const Reader& r, const YAML::Node& node, const ProcessSpec& process) {
  r.only_keys(node, "component", {"type", "name", "param_file", "parameters", "thread"});
  if (!node["type"]) r.fail(node, "component without type");
  if (!node["name"]) r.fail(node, "component without name");
  ComponentSpec c;
  c.type = r.scalar(node["type"], "type");
  c.name = r.scalar(node["name"], "name");
  if (c.name.empty()) r.fail(node["name"], "component name is empty");
  const ComponentType* type = ComponentRegistry::instance().find(c.type);
  if (!type) {
    try {
      ComponentRegistry::instance().get(c.type);
    } catch (const std::exception& e) {
      r.fail(node["type"], e.what());
    }
  }
  if (node["thread"]) {
    c.thread = r.scalar(node["thread"], "thread");
    const bool declared = std::any_of(process.threads.begin(), process.threads.end(),
                                      [&](const ThreadSpec& t) { return t.name == c.thread; });
    if (!declared) {
      r.fail(node["thread"], "thread '" + c.thread +
                                 "' is not declared in the threads of process '" + process.name +
                                 "'");
    }
  }
  // File values first, inline values on top: the launch file has the last word.
  std::map<std::string, ParameterValue> values;
  if (node["param_file"]) {
    namespace fs = std::filesystem;
    fs::path file = r.scalar(node["param_file"], "param_file");
    if (file.is_relative()) file = fs::path(r.path()).parent_path() / file;
    values = load_parameter_file(type->description.parameters, file.string()).values();
  }
  if (node["parameters"]) {
    const Parameters inline_values =
        load_parameters(type->description.parameters, node["parameters"], r.path());
    for (const auto& entry : node["parameters"]) {
      const std::string key = entry.first.Scalar();
      values[key] = inline_values.values().at(key);
    }
  }
  c.parameters = Parameters(type->description.parameters, values, r.at(node));
  return c;
}

}  // namespace

LaunchSpec load_launch_file(const std::string& path) {
  YAML::Node root;
  if (!std::filesystem::is_regular_file(path))
    throw LaunchError(path + ": cannot open launch file");
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw LaunchError(path + ": cannot open launch file");
  } catch (const YAML::Exception& e) {
    throw LaunchError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const std::exception& e) {
    throw LaunchError(path + ": " + e.what());
  }
  Reader r(path);
  if (!root.IsMap())
    throw LaunchError(path + ": a launch file is a map (domain, discovery, qos, hosts)");
  r.only_keys(root, "the launch file", {"domain", "clock", "discovery", "qos", "hosts"});

  LaunchSpec spec;
  spec.path = path;
  if (root["domain"]) spec.domain = r.integer(root["domain"], "domain", 0, 232);
  if (root["clock"]) {
    spec.clock = r.scalar(root["clock"], "clock");
    if (spec.clock != "steady" && spec.clock != "system") {
      r.fail(root["clock"], "clock = '" + spec.clock + "' (allowed: steady, system)");
    }
  }
  spec.discovery = read_discovery(r, root["discovery"]);
  try {
    spec.qos = QosOverrides::from_yaml(root["qos"], path);
  } catch (const std::runtime_error& e) {
    throw LaunchError(e.what());
  }

  const YAML::Node hosts = root["hosts"];
  if (!hosts || !hosts.IsMap() || hosts.size() == 0) {
    r.fail(hosts ? hosts : root, "the launch file needs hosts: {<host>: {processes: ...}}");
  }
  std::set<std::string> process_names, component_names;
  for (const auto& host_entry : hosts) {
    const std::string host = host_entry.first.Scalar();
    spec.hosts.push_back(host);
    r.only_keys(host_entry.second, "host '" + host + "'", {"processes"});
    const YAML::Node processes = host_entry.second["processes"];
    if (!processes || !processes.IsMap())
      r.fail(host_entry.second, "host '" + host + "' needs processes: {...}");
    for (const auto& process_entry : processes) {
      ProcessSpec p;
      p.host = host;
      p.name = process_entry.first.Scalar();
      if (!process_names.insert(p.name).second)
        r.fail(process_entry.first, "process '" + p.name + "' defined twice");
      const YAML::Node& body = process_entry.second;
      r.only_keys(body, "process '" + p.name + "'", {"standalone", "threads", "components"});
      if (body["standalone"]) p.standalone = r.boolean(body["standalone"], "standalone");
      if (body["threads"]) {
        if (!body["threads"].IsMap())
          r.fail(body["threads"], "threads must be a map of name: {settings}");
        for (const auto& t : body["threads"])
          p.threads.push_back(read_thread(r, t.first.Scalar(), t.second));
      }
      if (!body["components"] || !body["components"].IsSequence()) {
        r.fail(body, "process '" + p.name + "' needs components: [...]");
      }
      for (const auto& c : body["components"]) {
        ComponentSpec component = read_component(r, c, p);
        if (!component_names.insert(component.name).second) {
          r.fail(c, "component name '" + component.name + "' is used twice");
        }
        p.components.push_back(std::move(component));
      }
      spec.processes.push_back(std::move(p));
    }
  }
  return spec;
}

}  // namespace mavi::bringup
