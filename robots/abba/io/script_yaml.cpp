#include "robots/abba/io/script_yaml.hpp"

#include <fstream>
#include <sstream>

#include "robots/abba/io/yaml_util.hpp"

namespace abba::io {

void Script::apply(Network& net) const {
  auto it = at.find(net.ticks());
  if (it == at.end()) return;
  for (const auto& [fd, v] : it->second) net.set_fd_value(fd, v);
}

Script load_script_string(const std::string& text, Network& net, const std::string& file) {
  YamlReader y(file);
  const YAML::Node root = y.parse(text);
  Script s;
  if (!root.IsDefined() || root.IsNull()) return s;
  y.expect_map(root, "");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string tick_text = y.string(it->first, "");
    const long long tick = y.integer(it->first, tick_text);
    if (tick < 0) y.fail(it->first, tick_text, "a tick must be >= 0");
    y.expect_map(it->second, tick_text);
    auto& list = s.at[static_cast<std::uint64_t>(tick)];
    for (auto jt = it->second.begin(); jt != it->second.end(); ++jt) {
      const std::string name = y.string(jt->first, tick_text);
      const std::string key = tick_text + "." + name;
      const FdId fd = net.fd_id(name);
      if (fd == kNone) y.fail(jt->first, key, "undefined FD '" + name + "'");
      const double v = y.number(jt->second, key);
      if (!(v >= 0.0 && v <= 1.0)) y.fail(jt->second, key, "confidence must be in [0,1]");
      if (net.fd_spec(fd).type != "scripted" && net.fd_spec(fd).type != "timer") {
        y.fail(jt->first, key, "FD '" + name + "' of type '" + net.fd_spec(fd).type + "' cannot be scripted");
      }
      list.emplace_back(fd, v);
    }
  }
  return s;
}

Script load_script_file(const std::string& path, Network& net) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, 0, 0, "", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_script_string(ss.str(), net, path);
}

}  // namespace abba::io
