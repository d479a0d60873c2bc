#include "robots/abba/core/spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "robots/abba/core/errors.hpp"

namespace abba {

void NodeParams::set(const std::string& key, std::string value) {
  for (auto& [k, v] : items_) {
    if (k == key) {
      v = std::move(value);
      return;
    }
  }
  items_.emplace_back(key, std::move(value));
}

bool NodeParams::has(const std::string& key) const { return find(key) != nullptr; }

const std::string* NodeParams::find(const std::string& key) const {
  for (const auto& [k, v] : items_) {
    if (k == key) return &v;
  }
  return nullptr;
}

double NodeParams::get_double(const std::string& key) const {
  const std::string* text = find(key);
  if (text == nullptr) throw ConfigError(key, "required parameter is missing");
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text->c_str(), &end);
  if (text->empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(value)) {
    throw ConfigError(key, "expected a number, got '" + *text + "'");
  }
  return value;
}

double NodeParams::get_double(const std::string& key, double fallback) const {
  return has(key) ? get_double(key) : fallback;
}

std::string NodeParams::get_string(const std::string& key, const std::string& fallback) const {
  const std::string* text = find(key);
  return text == nullptr ? fallback : *text;
}

std::pair<std::string, bool> parse_literal_name(const std::string& text) {
  if (!text.empty() && text[0] == '!') return {text.substr(1), true};
  return {text, false};
}

}  // namespace abba
