#include "robots/abba/io/learnt_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "robots/abba/core/errors.hpp"
#include "robots/abba/core/network.hpp"
#include "robots/abba/io/yaml_util.hpp"

namespace abba::io {
namespace {

constexpr int kVersion = 1;

void emit_pairs(YAML::Emitter& out, const char* key, const std::vector<std::pair<std::string, double>>& v) {
  if (v.empty()) return;
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [k, x] : v) out << YAML::Key << k << YAML::Value << x;
  out << YAML::EndMap;
}

void emit_params(YAML::Emitter& out, const NodeParams& p) {
  for (const auto& [k, v] : p.items()) out << YAML::Key << k << YAML::Value << v;
}

}  // namespace

std::string learnt_state_to_yaml(const LearntState& st) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "abba_learnt_state" << YAML::Value << kVersion;
  out << YAML::Key << "removed_fds" << YAML::Value << YAML::Flow << st.removed_fds;
  out << YAML::Key << "removed_cms" << YAML::Value << YAML::Flow << st.removed_cms;
  out << YAML::Key << "added_fds" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : st.added_fds) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << f.name << YAML::Key << "type"
        << YAML::Value << f.type << YAML::Key << "init" << YAML::Value << f.init;
    emit_params(out, f.params);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "added_cms" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : st.added_cms) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << c.name << YAML::Key << "type" << YAML::Value
        << c.type;
    emit_pairs(out, "effects", c.effects);
    out << YAML::Key << "duration" << YAML::Value << c.duration;
    if (c.finish) out << YAML::Key << "finish" << YAML::Value << *c.finish;
    emit_params(out, c.params);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "markers" << YAML::Value << YAML::BeginSeq;
  for (const auto& m : st.markers) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << m.name;
    if (!m.fd.empty()) out << YAML::Key << "fd" << YAML::Value << m.fd;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "preconditions" << YAML::Value << YAML::BeginMap;
  for (const auto& p : st.preconditions) out << YAML::Key << p.cm << YAML::Value << YAML::Flow << p.pre;
  out << YAML::EndMap;
  out << YAML::Key << "correlations" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : st.correlations) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "cm" << YAML::Value << c.cm << YAML::Key << "fd"
        << YAML::Value << c.fd << YAML::Key << "bt" << YAML::Value << c.counts.bt << YAML::Key << "bf"
        << YAML::Value << c.counts.bf << YAML::Key << "rt" << YAML::Value << c.counts.rt << YAML::Key << "rf"
        << YAML::Value << c.counts.rf << YAML::Key << "w" << YAML::Value << c.w;
    if (c.fixed) out << YAML::Key << "fixed" << YAML::Value << true;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

LearntState learnt_state_from_yaml(const std::string& text, const std::string& file) {
  YamlReader y(file);
  const YAML::Node root = y.parse(text);
  y.expect_map(root, "");
  y.only_keys(root, "", {"abba_learnt_state", "removed_fds", "removed_cms", "added_fds", "added_cms", "markers",
                         "preconditions", "correlations"});
  if (!root["abba_learnt_state"]) y.fail(root, "abba_learnt_state", "not a learnt state file (no version key)");
  if (y.integer(root["abba_learnt_state"], "abba_learnt_state") != kVersion) {
    y.fail(root["abba_learnt_state"], "abba_learnt_state", "unsupported version");
  }
  LearntState st;
  auto strings = [&](const char* key, std::vector<std::string>& out) {
    if (const YAML::Node n = root[key]) {
      y.expect_seq(n, key);
      for (std::size_t i = 0; i < n.size(); ++i) out.push_back(y.string(n[i], std::string(key) + "[" + std::to_string(i) + "]"));
    }
  };
  strings("removed_fds", st.removed_fds);
  strings("removed_cms", st.removed_cms);
  if (const YAML::Node n = root["added_fds"]) {
    y.expect_seq(n, "added_fds");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = "added_fds[" + std::to_string(i) + "]";
      const YAML::Node e = n[i];
      y.expect_map(e, key);
      FdSpec f;
      for (auto it = e.begin(); it != e.end(); ++it) {
        const std::string k = y.string(it->first, key);
        if (k == "name") f.name = y.string(it->second, key + ".name");
        else if (k == "type") f.type = y.string(it->second, key + ".type");
        else if (k == "init") f.init = y.number(it->second, key + ".init");
        else f.params.set(k, y.string(it->second, key + "." + k));
      }
      st.added_fds.push_back(std::move(f));
    }
  }
  if (const YAML::Node n = root["added_cms"]) {
    y.expect_seq(n, "added_cms");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = "added_cms[" + std::to_string(i) + "]";
      const YAML::Node e = n[i];
      y.expect_map(e, key);
      CmSpec c;
      for (auto it = e.begin(); it != e.end(); ++it) {
        const std::string k = y.string(it->first, key);
        if (k == "name") c.name = y.string(it->second, key + ".name");
        else if (k == "type") c.type = y.string(it->second, key + ".type");
        else if (k == "duration") c.duration = static_cast<int>(y.integer(it->second, key + ".duration"));
        else if (k == "finish") c.finish = y.boolean(it->second, key + ".finish");
        else if (k == "effects") {
          y.expect_map(it->second, key + ".effects");
          for (auto jt = it->second.begin(); jt != it->second.end(); ++jt) {
            const std::string fd = y.string(jt->first, key + ".effects");
            c.effects.emplace_back(fd, y.number(jt->second, key + ".effects." + fd));
          }
        } else {
          c.params.set(k, y.string(it->second, key + "." + k));
        }
      }
      st.added_cms.push_back(std::move(c));
    }
  }
  if (const YAML::Node n = root["markers"]) {
    y.expect_seq(n, "markers");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = "markers[" + std::to_string(i) + "]";
      y.expect_map(n[i], key);
      LearntState::Marker m;
      m.name = y.string(n[i]["name"], key + ".name");
      if (n[i]["fd"]) m.fd = y.string(n[i]["fd"], key + ".fd");
      st.markers.push_back(std::move(m));
    }
  }
  if (const YAML::Node n = root["preconditions"]) {
    y.expect_map(n, "preconditions");
    for (auto it = n.begin(); it != n.end(); ++it) {
      LearntState::Preconditions p;
      p.cm = y.string(it->first, "preconditions");
      const std::string key = "preconditions." + p.cm;
      y.expect_seq(it->second, key);
      for (std::size_t j = 0; j < it->second.size(); ++j) {
        p.pre.push_back(y.string(it->second[j], key + "[" + std::to_string(j) + "]"));
      }
      st.preconditions.push_back(std::move(p));
    }
  }
  if (const YAML::Node n = root["correlations"]) {
    y.expect_seq(n, "correlations");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = "correlations[" + std::to_string(i) + "]";
      const YAML::Node e = n[i];
      y.expect_map(e, key);
      y.only_keys(e, key, {"cm", "fd", "bt", "bf", "rt", "rf", "w", "fixed"});
      for (const char* k : {"cm", "fd", "bt", "bf", "rt", "rf", "w"}) {
        if (!e[k]) y.fail(e, key + "." + k, "missing");
      }
      LearntState::Corr c;
      c.cm = y.string(e["cm"], key + ".cm");
      c.fd = y.string(e["fd"], key + ".fd");
      c.counts.bt = y.number(e["bt"], key + ".bt");
      c.counts.bf = y.number(e["bf"], key + ".bf");
      c.counts.rt = y.number(e["rt"], key + ".rt");
      c.counts.rf = y.number(e["rf"], key + ".rf");
      c.w = y.number(e["w"], key + ".w");
      if (!(c.w >= -1.0 && c.w <= 1.0)) y.fail(e["w"], key + ".w", "correlation must be in [-1,1]");
      for (double v : {c.counts.bt, c.counts.bf, c.counts.rt, c.counts.rf}) {
        if (v < 0.0) y.fail(e, key, "counts must be >= 0");
      }
      if (e["fixed"]) c.fixed = y.boolean(e["fixed"], key + ".fixed");
      st.correlations.push_back(std::move(c));
    }
  }
  return st;
}

void save_learnt_file(const Network& net, const std::string& path) {
  const std::string text = learnt_state_to_yaml(export_learnt(net));
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw LoadError(tmp, 0, 0, "", "cannot write the file");
    out << text;
    out.flush();
    if (!out) throw LoadError(tmp, 0, 0, "", "write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw LoadError(path, 0, 0, "", "cannot rename the temporary file into place");
}

void load_learnt_file(Network& net, const std::string& path, const Registry& registry) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, 0, 0, "", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  const LearntState st = learnt_state_from_yaml(ss.str(), path);
  try {
    import_learnt(net, st, registry);
  } catch (const ConfigError& e) {
    throw LoadError(path, 0, 0, e.key(), e.message());
  }
}

}  // namespace abba::io
