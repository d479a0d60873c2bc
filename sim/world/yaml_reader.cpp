#include "sim/world/yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace cleaning::sim {

YamlValue::YamlValue(YAML::Node node, std::string key, std::shared_ptr<const std::string> file)
    : node_(std::move(node)), key_(std::move(key)), file_(std::move(file)) {}

int YamlValue::line() const { return node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0; }

std::string YamlValue::where() const {
  std::ostringstream s;
  s << *file_ << ":" << line() << ": key '" << (key_.empty() ? "<root>" : key_) << "'";
  return s.str();
}

void YamlValue::fail(const std::string& what) const { throw ScenarioError(where() + ": " + what); }

YamlValue YamlValue::at(const std::string& name) const {
  if (!node_.IsMap()) fail("expected a mapping with member '" + name + "'");
  YAML::Node child = node_[name];
  if (!child) {
    const std::string full = key_.empty() ? name : key_ + "." + name;
    YamlValue(node_, full, file_).fail("missing");
  }
  return YamlValue(child, key_.empty() ? name : key_ + "." + name, file_);
}

bool YamlValue::has(const std::string& name) const {
  return node_.IsMap() && node_[name] && !node_[name].IsNull();
}

void YamlValue::allowOnly(std::initializer_list<const char*> names) const {
  if (!node_.IsMap()) fail("expected a mapping");
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* n : names) ok = ok || k == n;
    if (!ok) {
      std::string list;
      for (const char* n : names) list += std::string(list.empty() ? "" : ", ") + n;
      YamlValue(kv.first, key_.empty() ? k : key_ + "." + k, file_).fail("unknown key (allowed: " + list + ")");
    }
  }
}

std::vector<YamlValue> YamlValue::items() const {
  if (!node_.IsSequence()) fail("expected a sequence");
  std::vector<YamlValue> out;
  for (size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], key_ + "[" + std::to_string(i) + "]", file_);
  return out;
}

double YamlValue::number() const {
  if (!node_.IsScalar()) fail("expected a number");
  try {
    const double v = node_.as<double>();
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail("expected a number, got '" + node_.Scalar() + "'");
  }
}

double YamlValue::number(double lo, double hi) const {
  const double v = number();
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "value " << v << " is outside [" << lo << ", " << hi << "]";
    fail(s.str());
  }
  return v;
}

int YamlValue::integer(int lo, int hi) const {
  if (!node_.IsScalar()) fail("expected an integer");
  long long v = 0;
  try {
    v = node_.as<long long>();
  } catch (const YAML::Exception&) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
  if (v < lo || v > hi) fail("value " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

uint64_t YamlValue::unsignedInteger() const {
  if (!node_.IsScalar()) fail("expected an unsigned integer");
  try {
    return node_.as<uint64_t>();
  } catch (const YAML::Exception&) {
    fail("expected an unsigned integer, got '" + node_.Scalar() + "'");
  }
}

bool YamlValue::boolean() const {
  if (!node_.IsScalar()) fail("expected true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got '" + node_.Scalar() + "'");
  }
}

std::string YamlValue::text() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlValue::numbers(size_t n) const {
  if (!node_.IsSequence() || node_.size() != n) fail("expected a sequence of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const auto& v : items()) out.push_back(v.number());
  return out;
}

double YamlValue::number(const std::string& name, double dflt, double lo, double hi) const {
  return has(name) ? at(name).number(lo, hi) : dflt;
}
int YamlValue::integer(const std::string& name, int dflt, int lo, int hi) const {
  return has(name) ? at(name).integer(lo, hi) : dflt;
}
bool YamlValue::boolean(const std::string& name, bool dflt) const { return has(name) ? at(name).boolean() : dflt; }
std::string YamlValue::text(const std::string& name, const std::string& dflt) const {
  return has(name) ? at(name).text() : dflt;
}

namespace {
YamlValue parse(const std::string& text, const std::string& name) {
  auto file = std::make_shared<const std::string>(name);
  try {
    return YamlValue(YAML::Load(text), "", file);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}
}  // namespace

YamlValue loadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

YamlValue loadYamlString(const std::string& text, const std::string& name) { return parse(text, name); }

}  // namespace cleaning::sim
