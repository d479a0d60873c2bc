#pragma once
// One exception type for every "bad input" error of the project: the message names
// what was wrong and where (file, line, key, channel, ...), ready to print as is.
#include <stdexcept>
#include <string>
#include <fmt/format.h>

namespace pal {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  template <typename... Args>
  explicit Error(fmt::format_string<Args...> f, Args&&... args)
      : std::runtime_error(fmt::format(f, std::forward<Args>(args)...)) {}
};

}  // namespace pal
