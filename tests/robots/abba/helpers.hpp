#pragma once
// Small builders for hand-made networks in tests.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "robots/abba/core/builtin_nodes.hpp"
#include "robots/abba/core/network.hpp"
#include "robots/abba/io/network_yaml.hpp"

namespace abba::test {

inline FdId fd(Network& net, const std::string& name, double c) {
  FdSpec s;
  s.name = name;
  s.init = c;
  return net.add_fd(s, std::make_unique<ScriptedFd>(c));
}

inline CmId cm(Network& net, const std::string& name, std::vector<std::string> pre,
               std::vector<std::pair<std::string, double>> corr = {}) {
  CmSpec s;
  s.name = name;
  s.pre = std::move(pre);
  s.corr = std::move(corr);
  return net.add_cm(s, std::make_unique<ScriptedCm>(std::vector<std::pair<FdId, double>>{}, 1, false));
}

inline std::unique_ptr<Network> load(const std::string& yaml) {
  static const Registry registry = Registry::with_builtins();
  return io::load_network_string(yaml, registry, "test.yaml");
}

inline std::string config(const std::string& rel) { return std::string(CLEANING_SOURCE_DIR) + "/config/networks/" + rel; }

inline std::unique_ptr<Network> load_file(const std::string& rel) {
  static const Registry registry = Registry::with_builtins();
  return io::load_network_file(config(rel), registry);
}

}  // namespace abba::test
