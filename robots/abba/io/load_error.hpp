#pragma once
// An error in a file the io layer reads: names the file, line, column (1-based) and key.
#include <stdexcept>
#include <string>

namespace abba::io {

class LoadError : public std::runtime_error {
 public:
  LoadError(std::string file, int line, int column, std::string key, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
  std::string message_;
};

}  // namespace abba::io
