#pragma once
// Small POSIX helpers shared by the backends: an owning fd and deadline-based waiting.
#include <chrono>
#include <string_view>
#include <utility>

namespace pal::can::io {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) reset(std::exchange(o.fd_, -1));
    return *this;
  }
  ~UniqueFd() { reset(); }
  int get() const { return fd_; }
  void reset(int fd = -1);

 private:
  int fd_ = -1;
};

using Clock = std::chrono::steady_clock;

// The deadline a timeout means; negative timeouts mean no deadline.
struct Deadline {
  explicit Deadline(std::chrono::nanoseconds timeout);
  bool forever = false;
  Clock::time_point at;
  // Milliseconds left for poll(), rounded up, -1 when forever, 0 when passed.
  int poll_ms() const;
};

// Waits until fd has `events` (POLLIN/POLLOUT) or the deadline passes; true when ready.
// Retries on EINTR. Throws std::system_error on poll failure.
bool wait(int fd, short events, const Deadline& deadline);

// "what: strerror(errno)".
std::string errno_text(std::string_view what, int err);

}  // namespace pal::can::io

#include <sys/socket.h>

#include <cstdint>
#include <span>
#include <vector>

namespace pal::can::io {

// Receives up to `slots` datagrams per recvmmsg() call and hands them out one by one: under
// load one system call then serves many frames (a system call costs ~20 us in user-mode Linux).
class BatchReceiver {
 public:
  struct Datagram {
    std::span<const uint8_t> bytes;
    bool truncated = false;
    msghdr* header = nullptr;  // for CMSG_FIRSTHDR/CMSG_NXTHDR and msg_name
  };

  BatchReceiver(size_t slots, size_t payload, size_t control);
  // Reads what the socket holds (non-blocking); false when nothing was there.
  // Throws std::system_error on errors other than EAGAIN/EINTR.
  bool fill(int fd);
  bool next(Datagram& d);

 private:
  size_t payload_, control_;
  std::vector<uint8_t> data_, controls_;
  std::vector<sockaddr_storage> names_;
  std::vector<iovec> iov_;
  std::vector<mmsghdr> msgs_;
  size_t count_ = 0, next_ = 0;
};

}  // namespace pal::can::io
