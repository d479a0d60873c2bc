#include "pal/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <system_error>
#include <vector>

#include <fmt/format.h>

namespace pal::can {
namespace {

static_assert(kEffFlag == CAN_EFF_FLAG && kRtrFlag == CAN_RTR_FLAG && kErrFlag == CAN_ERR_FLAG);
static_assert(kEffMask == CAN_EFF_MASK && kSffMask == CAN_SFF_MASK);

std::string no_can_text(const std::string& iface, int err) {
  return fmt::format(
      "socketcan:{}: this kernel has no CAN support (socket(AF_CAN) failed: {}). "
      "Alternatives: use udpmc: (python-can's UDP multicast bus, e.g. udpmc:239.74.163.2:43113, "
      "or auto: which falls back to it), or run the program under scripts/vcan-run, which gives "
      "it vcan0/vcan1 on a real kernel CAN stack (user-mode Linux when this kernel lacks CAN)",
      iface, std::strerror(err));
}

// Link type and flags of an interface, through any socket.
bool query_iface(int sock, const std::string& iface, int& arphrd, short& flags) {
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(sock, SIOCGIFHWADDR, &ifr) < 0) return false;
  arphrd = ifr.ifr_hwaddr.sa_family;
  if (::ioctl(sock, SIOCGIFFLAGS, &ifr) < 0) return false;
  flags = ifr.ifr_flags;
  return true;
}

}  // namespace

bool SocketCanBus::kernel_has_can() {
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return false;
  ::close(s);
  return true;
}

bool SocketCanBus::interface_exists(const std::string& iface) {
  if (::if_nametoindex(iface.c_str()) == 0) return false;
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return false;
  int arphrd = 0;
  short flags = 0;
  const bool ok = query_iface(s, iface, arphrd, flags) && arphrd == ARPHRD_CAN;
  ::close(s);
  return ok;
}

SocketCanBus::SocketCanBus(std::string iface)
    : iface_(std::move(iface)),
      batch_(64, sizeof(can_frame) + 1, CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(uint32_t))) {
  fd_.reset(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (fd_.get() < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT) throw BusError(no_can_text(iface_, err));
    throw BusError(io::errno_text(fmt::format("socketcan:{}: socket(AF_CAN, SOCK_RAW, CAN_RAW)", iface_), err));
  }
  const unsigned index = ::if_nametoindex(iface_.c_str());
  if (index == 0)
    throw BusError(fmt::format(
        "socketcan:{}: there is no network interface '{}' (for a virtual bus: "
        "ip link add dev {} type vcan && ip link set up {}; or run under scripts/vcan-run)",
        iface_, iface_, iface_, iface_));
  int arphrd = 0;
  short flags = 0;
  if (!query_iface(fd_.get(), iface_, arphrd, flags))
    throw BusError(io::errno_text(fmt::format("socketcan:{}: reading the interface's type", iface_), errno));
  if (arphrd != ARPHRD_CAN)
    throw BusError(fmt::format("socketcan:{}: '{}' is not a CAN interface (link type {}, CAN is {})",
                               iface_, iface_, arphrd, ARPHRD_CAN));
  if (!(flags & IFF_UP))
    throw BusError(fmt::format("socketcan:{}: interface '{}' is down (ip link set up {})", iface_, iface_, iface_));

  // Room for bursts (a few thousand frames); root may exceed net.core.rmem_max.
  const int rcvbuf = 1 << 22;
  if (::setsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) < 0)
    ::setsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  const int on = 1;
  if (::setsockopt(fd_.get(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0 ||
      ::setsockopt(fd_.get(), SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) < 0 ||
      ::setsockopt(fd_.get(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) < 0)
    throw BusError(io::errno_text(fmt::format("socketcan:{}: setsockopt", iface_), errno));

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0)
    throw BusError(io::errno_text(fmt::format("socketcan:{}: bind", iface_), errno));
}

bool SocketCanBus::send(const Frame& f, std::chrono::nanoseconds timeout) {
  can_frame cf{};
  cf.can_id = raw_id(f);
  if (f.error) cf.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  cf.can_dlc = f.dlc > 8 ? 8 : f.dlc;
  if (!f.remote) std::memcpy(cf.data, f.data.data(), cf.can_dlc);
  std::optional<io::Deadline> deadline;  // only computed when the buffer is full
  for (;;) {
    const ssize_t n = ::write(fd_.get(), &cf, sizeof cf);
    if (n == static_cast<ssize_t>(sizeof cf)) {
      ++stats_.frames_out;
      return true;
    }
    const int err = n < 0 ? errno : EIO;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == ENOBUFS) {
      // ENOBUFS: the device queue is full; poll() does not signal when it drains, so nap.
      if (!deadline) deadline.emplace(timeout);
      if (deadline->poll_ms() == 0) {
        ++stats_.dropped;
        return false;
      }
      if (err == EAGAIN) io::wait(fd_.get(), POLLOUT, *deadline);
      else ::usleep(100);
      continue;
    }
    throw BusError(io::errno_text(fmt::format("socketcan:{}: write", iface_), err));
  }
}

std::optional<Frame> SocketCanBus::receive(std::chrono::nanoseconds timeout) {
  std::optional<io::Deadline> deadline;  // only computed when we have to wait
  for (;;) {
    io::BatchReceiver::Datagram d;
    while (batch_.next(d)) {
      Frame f;
      for (cmsghdr* c = CMSG_FIRSTHDR(d.header); c != nullptr; c = CMSG_NXTHDR(d.header, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_TIMESTAMP) {
          timeval tv{};
          std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
          f.timestamp = static_cast<double>(tv.tv_sec) + static_cast<double>(tv.tv_usec) * 1e-6;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          kernel_drops_ = drops;
        }
      }
      can_frame cf{};
      if (d.truncated || d.bytes.size() != sizeof cf) {
        ++stats_.malformed;
        continue;
      }
      std::memcpy(&cf, d.bytes.data(), sizeof cf);
      if (cf.can_dlc > 8) {
        ++stats_.malformed;
        continue;
      }
      f.error = (cf.can_id & CAN_ERR_FLAG) != 0;
      f.extended = f.error || (cf.can_id & CAN_EFF_FLAG) != 0;  // error classes use 29 bits
      f.remote = !f.error && (cf.can_id & CAN_RTR_FLAG) != 0;
      f.id = cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      f.dlc = cf.can_dlc;
      if (!f.remote) std::memcpy(f.data.data(), cf.data, 8);
      ++stats_.frames_in;
      return f;
    }
    try {
      if (batch_.fill(fd_.get())) continue;
    } catch (const std::system_error& e) {
      throw BusError(fmt::format("socketcan:{}: {}", iface_, e.what()));
    }
    if (timeout.count() == 0) return std::nullopt;
    if (!deadline) deadline.emplace(timeout);
    if (!io::wait(fd_.get(), POLLIN, *deadline)) return std::nullopt;
  }
}

void SocketCanBus::set_filters(std::span<const Filter> filters) {
  std::vector<can_filter> k;
  for (const Filter& f : filters)
    k.push_back({f.inverted ? (f.can_id | CAN_INV_FILTER) : (f.can_id & ~CAN_INV_FILTER), f.can_mask & ~CAN_ERR_FLAG});
  if (k.empty()) k.push_back({0, 0});  // zero filters would mean "receive nothing"
  if (::setsockopt(fd_.get(), SOL_CAN_RAW, CAN_RAW_FILTER, k.data(),
                   static_cast<socklen_t>(k.size() * sizeof(can_filter))) < 0)
    throw BusError(io::errno_text(fmt::format("socketcan:{}: setsockopt(CAN_RAW_FILTER)", iface_), errno));
}

Stats SocketCanBus::stats() const {
  Stats s = stats_;
  s.dropped += kernel_drops_;
  return s;
}

}  // namespace pal::can
