#include "robots/abba/lcm/learnt_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>

#include "pal/core/error.hpp"
#include "robots/abba/io/learnt_yaml.hpp"

namespace abba::lcm {

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw pal::Error("{}: cannot write: {}", tmp, std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw pal::Error("{}: write failed: {}", tmp, std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  // Durable before it replaces the previous state: a power cut leaves one or the other.
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw pal::Error("{}: fsync failed: {}", tmp, std::strerror(e));
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw pal::Error("{}: cannot rename {} into place: {}", path, tmp, std::strerror(errno));
}

std::string corrupt_aside_name(const std::string& path) {
  std::string name = path + ".corrupt";
  for (int i = 1; std::filesystem::exists(name); ++i) name = path + ".corrupt." + std::to_string(i);
  return name;
}

bool load_learnt_or_set_aside(Network& net, const std::string& path, const Registry& registry) {
  if (!std::filesystem::exists(path)) return false;
  try {
    io::load_learnt_file(net, path, registry);
    return true;
  } catch (const std::exception& e) {
    const std::string aside = corrupt_aside_name(path);
    std::error_code ec;
    std::filesystem::rename(path, aside, ec);
    if (ec) throw pal::Error("learnt state {}; it could not be moved aside to {} ({})", e.what(), aside, ec.message());
    throw pal::Error("learnt state {}; the file was moved aside to {} and is not used", e.what(), aside);
  }
}

}  // namespace abba::lcm
