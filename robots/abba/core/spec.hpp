#pragma once
// Declarative descriptions of FDs and CMs, as a YAML file or a robot states them. The
// network keeps the spec of every node, so that nodes added at run time can be saved and
// created again on load.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace abba {

// Extra, type-specific parameters of a node (e.g. a timer's period_s), as text. Types
// read them through typed getters that throw ConfigError naming the key.
class NodeParams {
 public:
  void set(const std::string& key, std::string value);
  bool has(const std::string& key) const;
  const std::string* find(const std::string& key) const;
  double get_double(const std::string& key) const;  // required
  double get_double(const std::string& key, double fallback) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  const std::vector<std::pair<std::string, std::string>>& items() const { return items_; }

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

struct FdSpec {
  std::string name;
  std::string type = "scripted";
  double init = 0.0;  // initial confidence of a scripted FD
  NodeParams params;
};

struct CmSpec {
  std::string name;
  std::string type = "scripted";
  std::vector<std::string> pre;                         // "X" or "!X", X an FD or marker
  std::vector<std::pair<std::string, double>> corr;     // designer's initial correlations
  std::vector<std::string> fixed;                       // FDs whose correlation is never learnt
  std::vector<std::pair<std::string, double>> effects;  // scripted CMs: FD -> confidence
  int duration = 1;                                     // ticks active before the effects
  std::optional<bool> finish;  // scripted CMs: report finished after the effects
                               // (default: true when there are effects)
  NodeParams params;
};

// Splits "!X" into ("X", true) and "X" into ("X", false).
std::pair<std::string, bool> parse_literal_name(const std::string& text);

}  // namespace abba
