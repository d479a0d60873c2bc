#include "robots/abba/io/network_yaml.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include "robots/abba/core/errors.hpp"
#include "robots/abba/io/yaml_util.hpp"

namespace abba::io {
namespace {

const std::vector<std::string> kTopKeys = {"params", "fds", "cms", "goals", "markers"};
const std::vector<std::string> kFdKeys = {"name", "type", "init"};
const std::vector<std::string> kCmKeys = {"name", "type", "pre", "corr", "fixed", "effects", "duration", "finish"};

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

// Marks of a node spec's keys, so that a ConfigError naming "pre[1]" points at it.
using Marks = std::map<std::string, YAML::Mark>;

class Loader {
 public:
  Loader(const std::string& file, const Registry& registry) : y_(file), registry_(registry) {}

  std::unique_ptr<Network> load(const std::string& text) {
    const YAML::Node root = y_.parse(text);
    if (!root.IsDefined() || root.IsNull()) y_.fail(root, "", "empty network file");
    y_.expect_map(root, "");
    y_.only_keys(root, "", kTopKeys);
    auto net = std::make_unique<Network>(read_params(root["params"]));
    if (root["fds"]) read_fds(*net, root["fds"]);
    if (root["markers"]) read_markers(*net, root["markers"]);
    if (root["cms"]) read_cms(*net, root["cms"]);
    if (root["goals"]) read_goals(*net, root["goals"]);
    net->mark_declared();
    return net;
  }

 private:
  Params read_params(const YAML::Node& n) {
    Params p;
    if (!n || n.IsNull()) return p;
    y_.expect_map(n, "params");
    const std::vector<std::string> keys = {"pi",    "theta", "phi",           "gamma",  "delta",
                                           "T",     "R",     "prior_strength", "tick_s", "steps_per_tick"};
    y_.only_keys(n, "params", keys);
    auto num = [&](const char* k, double& out, auto valid, const char* what) {
      if (const YAML::Node v = n[k]) {
        out = y_.number(v, std::string("params.") + k);
        if (!valid(out)) y_.fail(v, std::string("params.") + k, what);
      }
    };
    auto positive = [](double v) { return v > 0.0; };
    auto non_negative = [](double v) { return v >= 0.0; };
    auto unit = [](double v) { return v >= 0.0 && v < 1.0; };
    num("pi", p.pi, positive, "must be > 0");
    num("theta", p.theta, positive, "must be > 0");
    num("phi", p.phi, non_negative, "must be >= 0");
    num("gamma", p.gamma, positive, "must be > 0 (phi/gamma and delta/gamma divide by it)");
    num("delta", p.delta, non_negative, "must be >= 0");
    num("T", p.T, unit, "must be in [0,1)");
    num("R", p.R, unit, "must be in [0,1)");
    num("prior_strength", p.prior_strength, positive, "must be > 0");
    num("tick_s", p.tick_s, positive, "must be > 0");
    if (const YAML::Node v = n["steps_per_tick"]) {
      const long long k = y_.integer(v, "params.steps_per_tick");
      if (k < 0 || k > 1000000) y_.fail(v, "params.steps_per_tick", "must be an integer in [0, 1000000]");
      p.steps_per_tick = static_cast<int>(k);
    }
    return p;
  }

  void read_fds(Network& net, const YAML::Node& list) {
    y_.expect_seq(list, "fds");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node n = list[i];
      const std::string key = "fds[" + std::to_string(i) + "]";
      y_.expect_map(n, key);
      FdSpec spec;
      Marks marks;
      if (!n["name"]) y_.fail(n, key + ".name", "an FD needs a name");
      spec.name = y_.string(n["name"], key + ".name");
      marks["name"] = n["name"].Mark();
      if (n["type"]) {
        spec.type = y_.string(n["type"], key + ".type");
        marks["type"] = n["type"].Mark();
      }
      if (!registry_.has_fd(spec.type)) fail_config(marks, n, key, registry_error([&] { registry_.fd_keys(spec.type); }));
      y_.only_keys(n, key, with(kFdKeys, registry_.fd_keys(spec.type)));
      if (n["init"]) {
        spec.init = y_.number(n["init"], key + ".init");
        marks["init"] = n["init"].Mark();
      }
      for (const auto& k : registry_.fd_keys(spec.type)) {
        if (n[k]) {
          spec.params.set(k, y_.string(n[k], key + "." + k));
          marks[k] = n[k].Mark();
        }
      }
      try {
        net.add_fd(spec, registry_);
      } catch (const ConfigError& e) {
        fail_config(marks, n, key, e);
      }
    }
  }

  void read_markers(Network& net, const YAML::Node& list) {
    y_.expect_seq(list, "markers");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node n = list[i];
      const std::string key = "markers[" + std::to_string(i) + "]";
      std::string name, fd;
      if (n.IsScalar()) {
        name = n.Scalar();
      } else {
        y_.expect_map(n, key);
        y_.only_keys(n, key, {"name", "fd"});
        if (!n["name"]) y_.fail(n, key + ".name", "a marker needs a name");
        name = y_.string(n["name"], key + ".name");
        if (n["fd"]) fd = y_.string(n["fd"], key + ".fd");
      }
      FdId bound = kNone;
      if (!fd.empty()) {
        bound = net.fd_id(fd);
        if (bound == kNone) y_.fail(n["fd"], key + ".fd", "undefined FD '" + fd + "'");
      }
      try {
        net.add_marker(name, bound);
      } catch (const ConfigError& e) {
        y_.fail(n, key + "." + e.key(), e.message());
      }
    }
  }

  void read_cms(Network& net, const YAML::Node& list) {
    y_.expect_seq(list, "cms");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node n = list[i];
      const std::string key = "cms[" + std::to_string(i) + "]";
      y_.expect_map(n, key);
      CmSpec spec;
      Marks marks;
      if (!n["name"]) y_.fail(n, key + ".name", "a CM needs a name");
      spec.name = y_.string(n["name"], key + ".name");
      marks["name"] = n["name"].Mark();
      if (n["type"]) {
        spec.type = y_.string(n["type"], key + ".type");
        marks["type"] = n["type"].Mark();
      }
      if (!registry_.has_cm(spec.type)) fail_config(marks, n, key, registry_error([&] { registry_.cm_keys(spec.type); }));
      y_.only_keys(n, key, with(kCmKeys, registry_.cm_keys(spec.type)));
      if (const YAML::Node pre = n["pre"]) {
        y_.expect_seq(pre, key + ".pre");
        for (std::size_t j = 0; j < pre.size(); ++j) {
          const std::string k = "pre[" + std::to_string(j) + "]";
          spec.pre.push_back(y_.string(pre[j], key + "." + k));
          marks[k] = pre[j].Mark();
        }
      }
      read_value_map(n["corr"], key, "corr", spec.corr, marks);
      if (const YAML::Node fixed = n["fixed"]) {
        y_.expect_seq(fixed, key + ".fixed");
        for (std::size_t j = 0; j < fixed.size(); ++j) {
          const std::string k = "fixed[" + std::to_string(j) + "]";
          spec.fixed.push_back(y_.string(fixed[j], key + "." + k));
          marks[k] = fixed[j].Mark();
        }
      }
      read_value_map(n["effects"], key, "effects", spec.effects, marks);
      if (const YAML::Node d = n["duration"]) {
        const long long v = y_.integer(d, key + ".duration");
        if (v < 1 || v > 1000000000) y_.fail(d, key + ".duration", "must be an integer >= 1");
        spec.duration = static_cast<int>(v);
      }
      if (const YAML::Node f = n["finish"]) spec.finish = y_.boolean(f, key + ".finish");
      for (const auto& k : registry_.cm_keys(spec.type)) {
        if (n[k]) {
          spec.params.set(k, y_.string(n[k], key + "." + k));
          marks[k] = n[k].Mark();
        }
      }
      try {
        net.add_cm(spec, registry_);
      } catch (const ConfigError& e) {
        fail_config(marks, n, key, e);
      }
    }
  }

  void read_value_map(const YAML::Node& m, const std::string& key, const std::string& field,
                      std::vector<std::pair<std::string, double>>& out, Marks& marks) {
    if (!m) return;
    y_.expect_map(m, key + "." + field);
    for (auto it = m.begin(); it != m.end(); ++it) {
      const std::string name = y_.string(it->first, key + "." + field);
      const std::string k = field + "." + name;
      out.emplace_back(name, y_.number(it->second, key + "." + k));
      marks[k] = it->first.Mark();
    }
  }

  void read_goals(Network& net, const YAML::Node& list) {
    y_.expect_seq(list, "goals");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node n = list[i];
      const std::string key = "goals[" + std::to_string(i) + "]";
      y_.expect_map(n, key);
      y_.only_keys(n, key, {"cond", "kind"});
      if (!n["cond"]) y_.fail(n, key + ".cond", "a goal needs a cond");
      const std::string cond = y_.string(n["cond"], key + ".cond");
      GoalKind kind = GoalKind::Once;
      if (n["kind"]) {
        const std::string k = y_.string(n["kind"], key + ".kind");
        if (k == "permanent") {
          kind = GoalKind::Permanent;
        } else if (k != "once") {
          y_.fail(n["kind"], key + ".kind", "expected 'once' or 'permanent', got '" + k + "'");
        }
      }
      try {
        net.set_goal(net.parse_literal(cond), kind);
      } catch (const ConfigError& e) {
        y_.fail(n["cond"], key + ".cond", e.message());
      }
    }
  }

  template <class F>
  static ConfigError registry_error(F&& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return e;
    }
    return ConfigError("type", "unknown type");
  }

  [[noreturn]] void fail_config(const Marks& marks, const YAML::Node& node, const std::string& key,
                                const ConfigError& e) {
    auto it = marks.find(e.key());
    const std::string full = e.key().empty() ? key : key + "." + e.key();
    if (it != marks.end()) y_.fail(it->second, full, e.message());
    y_.fail(node, full, e.message());
  }

  YamlReader y_;
  const Registry& registry_;
};

}  // namespace

std::unique_ptr<Network> load_network_string(const std::string& text, const Registry& registry,
                                             const std::string& file) {
  Loader loader(file, registry);
  try {
    return loader.load(text);
  } catch (const YAML::Exception& e) {  // conversions we did not anticipate
    throw LoadError(file, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1, "", e.msg);
  }
}

std::unique_ptr<Network> load_network_file(const std::string& path, const Registry& registry) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, 0, 0, "", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_network_string(ss.str(), registry, path);
}

}  // namespace abba::io
