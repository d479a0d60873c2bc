#include "robots/abba/io/load_error.hpp"

namespace abba::io {
namespace {
std::string format(const std::string& file, int line, int column, const std::string& key, const std::string& msg) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!key.empty()) out += "key '" + key + "': ";
  return out + msg;
}
}  // namespace

LoadError::LoadError(std::string file, int line, int column, std::string key, std::string message)
    : std::runtime_error(format(file, line, column, key, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace abba::io
