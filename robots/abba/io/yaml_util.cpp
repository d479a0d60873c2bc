#include "robots/abba/io/yaml_util.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace abba::io {

void YamlReader::fail(const YAML::Mark& at, const std::string& key, const std::string& message) const {
  if (at.is_null()) throw LoadError(file_, 0, 0, key, message);
  throw LoadError(file_, at.line + 1, at.column + 1, key, message);
}

void YamlReader::fail(const YAML::Node& at, const std::string& key, const std::string& message) const {
  fail(at.Mark(), key, message);
}

YAML::Node YamlReader::parse(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail(e.mark, "", "YAML syntax error: " + e.msg);
  }
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a number");
  const std::string& s = n.Scalar();
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) fail(n, key, "expected a number, got '" + s + "'");
  return v;
}

long long YamlReader::integer(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected an integer");
  const std::string& s = n.Scalar();
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0) fail(n, key, "expected an integer, got '" + s + "'");
  return v;
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& key) const {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
  }
  fail(n, key, "expected true or false");
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a string");
  return n.Scalar();
}

void YamlReader::expect_map(const YAML::Node& n, const std::string& key) const {
  if (!n.IsMap()) fail(n, key, "expected a map");
}

void YamlReader::expect_seq(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence()) fail(n, key, "expected a list");
}

void YamlReader::only_keys(const YAML::Node& n, const std::string& key, const std::vector<std::string>& allowed) const {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(it->first, key.empty() ? k : key + "." + k, "unknown key (allowed: " + list + ")");
    }
  }
}

}  // namespace abba::io
