#include "robots/motor/master/master_config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>

namespace motor::master {

const char* role_name(Role r) {
  switch (r) {
    case Role::LeftWheel: return "left_wheel";
    case Role::RightWheel: return "right_wheel";
    case Role::Tool: return "tool";
  }
  return "?";
}

const NodeSpec* MasterConfig::node(Role r) const {
  for (const auto& n : nodes)
    if (n.role == r) return &n;
  return nullptr;
}

MasterConfig default_master_config(const std::string& robot) {
  if (robot != "flo" && robot != "joh")
    throw std::invalid_argument(fmt::format("robot '{}' is not one of flo, joh", robot));
  MasterConfig c;
  c.nodes = {{1, Role::LeftWheel, "left wheel", 4096.0, true},
             {2, Role::RightWheel, "right wheel", 4096.0, true},
             {3, Role::Tool, robot == "flo" ? "brush" : "vacuum", 4096.0, true}};
  return c;
}

namespace {

std::string at(const YAML::Node& n, const std::string& where, const std::string& key) {
  return fmt::format("{}:{}: '{}'", where, n.Mark().line + 1, key);
}

template <class T>
T get(const YAML::Node& map, const std::string& key, const std::string& where) {
  const YAML::Node v = map[key];
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(fmt::format("{} has value '{}' of the wrong type", at(v, where, key), v.Scalar()));
  }
}

template <class T>
void read(const YAML::Node& map, const std::string& key, const std::string& where, T& out, double min, double max) {
  if (!map[key]) return;
  const T v = get<T>(map, key, where);
  if (static_cast<double>(v) < min || static_cast<double>(v) > max)
    throw std::invalid_argument(fmt::format("{} = {} is outside [{}, {}]", at(map[key], where, key), v, min, max));
  out = v;
}

void check_keys(const YAML::Node& map, const std::set<std::string>& known, const std::string& where) {
  for (const auto& kv : map) {
    const auto k = kv.first.as<std::string>();
    if (!known.count(k)) throw std::invalid_argument(fmt::format("{} is not a known key", at(kv.first, where, k)));
  }
}

Role parse_role(const YAML::Node& v, const std::string& where) {
  const auto s = v.as<std::string>();
  if (s == "left_wheel") return Role::LeftWheel;
  if (s == "right_wheel") return Role::RightWheel;
  if (s == "tool") return Role::Tool;
  throw std::invalid_argument(
      fmt::format("{} = '{}' is not one of left_wheel, right_wheel, tool", at(v, where, "role"), s));
}

}  // namespace

MasterConfig parse_master_config(const YAML::Node& n, const std::string& where, MasterConfig base) {
  if (!n.IsMap()) throw std::invalid_argument(fmt::format("{}:{}: motor_bus must be a map", where, n.Mark().line + 1));
  check_keys(n,
             {"master_id", "sync_period_us", "heartbeat_ms", "drive_heartbeat_ms", "heartbeat_timeout_factor",
              "sdo_timeout_ms", "sdo_retries", "bootup_timeout_ms", "enable_timeout_ms", "retry_delay_ms",
              "fault_reset_delay_ms", "rpdo_transmission_type", "wheel_radius", "wheel_base",
              "odometry_variance_per_metre", "acceleration", "deceleration", "quick_stop_deceleration",
              "max_wheel_velocity", "max_tool_velocity", "nodes"},
             where);
  MasterConfig c = std::move(base);
  int id = c.master_id;
  read(n, "master_id", where, id, 1, 127);
  c.master_id = static_cast<canopen::NodeId>(id);
  read(n, "sync_period_us", where, c.sync_period_us, 1000, 1e6);
  read(n, "heartbeat_ms", where, c.heartbeat_ms, 1, 65535);
  read(n, "drive_heartbeat_ms", where, c.drive_heartbeat_ms, 1, 65535);
  read(n, "heartbeat_timeout_factor", where, c.heartbeat_timeout_factor, 1.05, 10);
  read(n, "sdo_timeout_ms", where, c.sdo_timeout_ms, 1, 10000);
  read(n, "sdo_retries", where, c.sdo_retries, 0, 10);
  read(n, "bootup_timeout_ms", where, c.bootup_timeout_ms, 10, 60000);
  read(n, "enable_timeout_ms", where, c.enable_timeout_ms, 10, 60000);
  read(n, "retry_delay_ms", where, c.retry_delay_ms, 0, 60000);
  read(n, "fault_reset_delay_ms", where, c.fault_reset_delay_ms, 0, 60000);
  int tt = c.rpdo_transmission_type;
  read(n, "rpdo_transmission_type", where, tt, 0, 255);
  if (!(tt <= 240 || tt == 254 || tt == 255))
    throw std::invalid_argument(fmt::format("{} = {} is not 0..240, 254 or 255",
                                            at(n["rpdo_transmission_type"], where, "rpdo_transmission_type"), tt));
  c.rpdo_transmission_type = static_cast<uint8_t>(tt);
  read(n, "wheel_radius", where, c.wheel_radius, 1e-3, 10);
  read(n, "wheel_base", where, c.wheel_base, 1e-3, 100);
  read(n, "odometry_variance_per_metre", where, c.odometry_variance_per_metre, 0, 1);
  read(n, "acceleration", where, c.acceleration, 1e-3, 1e5);
  read(n, "deceleration", where, c.deceleration, 1e-3, 1e5);
  read(n, "quick_stop_deceleration", where, c.quick_stop_deceleration, 1e-3, 1e5);
  read(n, "max_wheel_velocity", where, c.max_wheel_velocity, 1e-3, 1e4);
  read(n, "max_tool_velocity", where, c.max_tool_velocity, 1e-3, 1e5);
  if (const YAML::Node list = n["nodes"]) {
    if (!list.IsSequence())
      throw std::invalid_argument(fmt::format("{} must be a list", at(list, where, "nodes")));
    c.nodes.clear();
    for (const YAML::Node& e : list) {
      check_keys(e, {"id", "role", "name", "counts_per_rev", "required"}, where);
      if (!e["id"] || !e["role"])
        throw std::invalid_argument(fmt::format("{}:{}: a node needs 'id' and 'role'", where, e.Mark().line + 1));
      NodeSpec s;
      int nid = 0;
      read(e, "id", where, nid, 1, 127);
      s.id = static_cast<canopen::NodeId>(nid);
      s.role = parse_role(e["role"], where);
      s.name = e["name"] ? get<std::string>(e, "name", where) : role_name(s.role);
      read(e, "counts_per_rev", where, s.counts_per_rev, 1, 1e9);
      if (e["required"]) s.required = get<bool>(e, "required", where);
      c.nodes.push_back(s);
    }
  }
  validate(c, where);
  return c;
}

MasterConfig load_master_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path, e.what()));
  }
  if (!root["motor_bus"]) throw std::invalid_argument(fmt::format("{}: no 'motor_bus' key", path));
  return parse_master_config(root["motor_bus"], path);
}

void validate(const MasterConfig& c, const std::string& where) {
  std::set<int> ids;
  int left = 0, right = 0, tools = 0;
  for (const auto& n : c.nodes) {
    if (!ids.insert(n.id).second) throw std::invalid_argument(fmt::format("{}: node id {} used twice", where, n.id));
    if (n.id == c.master_id)
      throw std::invalid_argument(fmt::format("{}: node id {} is the master's own id", where, n.id));
    left += n.role == Role::LeftWheel;
    right += n.role == Role::RightWheel;
    tools += n.role == Role::Tool;
  }
  if (left != 1 || right != 1 || tools > 1)
    throw std::invalid_argument(fmt::format(
        "{}: need exactly one left_wheel and one right_wheel node and at most one tool (have {}, {}, {})", where, left,
        right, tools));
  if (!(c.wheel_radius > 0) || !(c.wheel_base > 0))
    throw std::invalid_argument(fmt::format("{}: wheel_radius and wheel_base must be > 0", where));
}

}  // namespace motor::master
