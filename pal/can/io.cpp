#include "pal/can/io.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <algorithm>
#include <system_error>

namespace pal::can::io {

void UniqueFd::reset(int fd) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

Deadline::Deadline(std::chrono::nanoseconds timeout)
    : forever(timeout.count() < 0), at(Clock::now() + (forever ? std::chrono::nanoseconds(0) : timeout)) {}

int Deadline::poll_ms() const {
  if (forever) return -1;
  const auto left = at - Clock::now();
  if (left <= std::chrono::nanoseconds(0)) return 0;
  return static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
}

bool wait(int fd, short events, const Deadline& deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, deadline.poll_ms());
    if (n > 0) return true;  // POLLERR/POLLHUP too: the following call reports the error
    if (n == 0) {
      if (deadline.poll_ms() == 0) return false;
      continue;  // poll's millisecond rounding woke us early
    }
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "poll");
  }
}

std::string errno_text(std::string_view what, int err) {
  return std::string(what) + ": " + std::strerror(err);
}

}  // namespace pal::can::io

namespace pal::can::io {

BatchReceiver::BatchReceiver(size_t slots, size_t payload, size_t control)
    : payload_(payload), control_(control), data_(slots * payload), controls_(slots * control), names_(slots),
      iov_(slots), msgs_(slots) {}

bool BatchReceiver::fill(int fd) {
  for (size_t i = 0; i < msgs_.size(); ++i) {
    iov_[i] = {data_.data() + i * payload_, payload_};
    msghdr& h = msgs_[i].msg_hdr;
    h = {};
    h.msg_name = &names_[i];
    h.msg_namelen = sizeof(sockaddr_storage);
    h.msg_iov = &iov_[i];
    h.msg_iovlen = 1;
    h.msg_control = controls_.data() + i * control_;
    h.msg_controllen = control_;
    msgs_[i].msg_len = 0;
  }
  for (;;) {
    const int n = ::recvmmsg(fd, msgs_.data(), static_cast<unsigned>(msgs_.size()), MSG_DONTWAIT, nullptr);
    if (n > 0) {
      count_ = static_cast<size_t>(n);
      next_ = 0;
      return true;
    }
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) return false;
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "recvmmsg");
  }
}

bool BatchReceiver::next(Datagram& d) {
  if (next_ >= count_) return false;
  mmsghdr& m = msgs_[next_];
  d.bytes = std::span<const uint8_t>(data_.data() + next_ * payload_, std::min<size_t>(m.msg_len, payload_));
  d.truncated = (m.msg_hdr.msg_flags & MSG_TRUNC) != 0;
  d.header = &m.msg_hdr;
  ++next_;
  return true;
}

}  // namespace pal::can::io
