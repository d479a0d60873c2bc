#pragma once
// A thin reader over yaml-cpp that knows where each value came from, so that every
// scenario error names the file, the line and the key.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cleaning::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class YamlValue {
 public:
  YamlValue(YAML::Node node, std::string key, std::shared_ptr<const std::string> file);

  // "file:line: key 'a.b[2].c': what"
  [[noreturn]] void fail(const std::string& what) const;
  std::string where() const;  // "file:line: key 'a.b[2].c'"
  const std::string& key() const { return key_; }
  int line() const;
  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }

  // Maps: a member that must exist, one that may, and the set of keys allowed.
  YamlValue at(const std::string& name) const;
  bool has(const std::string& name) const;
  void allowOnly(std::initializer_list<const char*> names) const;

  // Sequences.
  std::vector<YamlValue> items() const;

  double number() const;
  double number(double lo, double hi) const;  // with a range check
  int integer(int lo, int hi) const;
  uint64_t unsignedInteger() const;
  bool boolean() const;
  std::string text() const;
  std::vector<double> numbers(size_t n) const;  // a sequence of exactly n numbers

  // Optional members with defaults.
  double number(const std::string& name, double dflt, double lo, double hi) const;
  int integer(const std::string& name, int dflt, int lo, int hi) const;
  bool boolean(const std::string& name, bool dflt) const;
  std::string text(const std::string& name, const std::string& dflt) const;

 private:
  YAML::Node node_;
  std::string key_;
  std::shared_ptr<const std::string> file_;
};

// Loads a YAML file; a syntax error becomes a ScenarioError with file and line.
YamlValue loadYamlFile(const std::string& path);
YamlValue loadYamlString(const std::string& text, const std::string& name);

}  // namespace cleaning::sim
