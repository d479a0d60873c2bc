#pragma once
// Small helpers for reading YAML with errors that point at the node.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "robots/abba/io/load_error.hpp"

namespace abba::io {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& message) const;
  [[noreturn]] void fail(const YAML::Mark& at, const std::string& key, const std::string& message) const;
  YAML::Node parse(const std::string& text) const;  // LoadError on a syntax error

  double number(const YAML::Node& n, const std::string& key) const;
  long long integer(const YAML::Node& n, const std::string& key) const;
  bool boolean(const YAML::Node& n, const std::string& key) const;
  std::string string(const YAML::Node& n, const std::string& key) const;
  void expect_map(const YAML::Node& n, const std::string& key) const;
  void expect_seq(const YAML::Node& n, const std::string& key) const;
  // Fails on a key of map n that is not in allowed, listing the allowed ones.
  void only_keys(const YAML::Node& n, const std::string& key, const std::vector<std::string>& allowed) const;

 private:
  std::string file_;
};

}  // namespace abba::io
