#pragma once
// Errors of the core. ConfigError names the key of a spec that is wrong, so that the YAML
// loader can point at the file, line and column where that key was written.
#include <stdexcept>
#include <string>

namespace abba {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& message)
      : std::runtime_error(key.empty() ? message : key + ": " + message),
        key_(std::move(key)),
        message_(message) {}
  // Path of the offending key relative to the node spec, e.g. "pre[1]" or "period_s".
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string key_;
  std::string message_;
};

}  // namespace abba
