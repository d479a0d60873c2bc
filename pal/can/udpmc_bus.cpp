#include "pal/can/udpmc_bus.hpp"

#include <arpa/inet.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <optional>
#include <system_error>

#include <fmt/format.h>

#include "pal/can/udpmc_codec.hpp"

namespace pal::can {
namespace {

constexpr size_t kMaxDatagram = 4096;  // python-can's max_buffer

sockaddr_in make_addr(in_addr_t addr, uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = addr;
  a.sin_port = htons(port);
  return a;
}

void set_int(int fd, int level, int name, int value, const std::string& what) {
  if (::setsockopt(fd, level, name, &value, sizeof value) < 0) throw BusError(io::errno_text(what, errno));
}

// The interface the kernel routes `group` to (an RTM_GETROUTE query), 0 when there is no
// route. python-can joins with INADDR_ANY, which means exactly that interface.
unsigned route_interface(in_addr group) {
  io::UniqueFd nl(::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE));
  if (nl.get() < 0) return 0;
  struct {
    nlmsghdr h;
    rtmsg r;
    char attrs[64];
  } req{};
  req.h.nlmsg_len = NLMSG_LENGTH(sizeof(rtmsg));
  req.h.nlmsg_type = RTM_GETROUTE;
  req.h.nlmsg_flags = NLM_F_REQUEST;
  req.r.rtm_family = AF_INET;
  req.r.rtm_dst_len = 32;
  auto* rta = reinterpret_cast<rtattr*>(reinterpret_cast<char*>(&req) + NLMSG_ALIGN(req.h.nlmsg_len));
  rta->rta_type = RTA_DST;
  rta->rta_len = RTA_LENGTH(sizeof group);
  std::memcpy(RTA_DATA(rta), &group, sizeof group);
  req.h.nlmsg_len = NLMSG_ALIGN(req.h.nlmsg_len) + RTA_ALIGN(rta->rta_len);
  if (::send(nl.get(), &req, req.h.nlmsg_len, 0) < 0) return 0;
  alignas(nlmsghdr) char buf[4096];
  pollfd p{nl.get(), POLLIN, 0};
  if (::poll(&p, 1, 1000) != 1) return 0;
  const ssize_t n = ::recv(nl.get(), buf, sizeof buf, 0);
  if (n <= 0) return 0;
  auto* h = reinterpret_cast<nlmsghdr*>(buf);
  if (!NLMSG_OK(h, static_cast<unsigned>(n)) || h->nlmsg_type != RTM_NEWROUTE) return 0;
  auto* r = static_cast<rtmsg*>(NLMSG_DATA(h));
  int len = static_cast<int>(RTM_PAYLOAD(h));
  for (rtattr* a = RTM_RTA(r); RTA_OK(a, len); a = RTA_NEXT(a, len))
    if (a->rta_type == RTA_OIF) {
      unsigned oif = 0;
      std::memcpy(&oif, RTA_DATA(a), sizeof oif);
      return oif;
    }
  return 0;
}

// When the group does not route to lo, a python-can peer on this host joins elsewhere and
// cannot hear our lo-only bus: say so once per process.
void check_route_once(const std::string& url, in_addr group, unsigned lo) {
  static std::atomic<bool> done{false};
  if (done.exchange(true)) return;
  const unsigned oif = route_interface(group);
  if (oif == lo) return;
  char name[IF_NAMESIZE] = "";
  const std::string where = oif == 0 ? std::string("has no route here")
                                     : fmt::format("routes to {} here", ::if_indextoname(oif, name) ? name : "?");
  notice(fmt::format(
      "{}: the group {}, so python-can peers on this host (which join on the routed interface) "
      "will not hear this bus, which stays on lo. Fix: ip link set lo multicast on; ip route add "
      "224.0.0.0/4 dev lo (in a network namespace; scripts/vcan-run does this)",
      url, where));
}

}  // namespace

UdpmcBus::UdpmcBus(std::string group, uint16_t port)
    : group_(std::move(group)),
      port_(port),
      batch_(32, kMaxDatagram, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t))) {
  const std::string where = url();
  in_addr g{};
  if (::inet_pton(AF_INET, group_.c_str(), &g) != 1 || !IN_MULTICAST(ntohl(g.s_addr)))
    throw BusError(fmt::format("{}: '{}' is not an IPv4 multicast group", where, group_));
  const unsigned lo = ::if_nametoindex("lo");
  if (lo == 0) throw BusError(fmt::format("{}: this network namespace has no loopback interface 'lo'", where));

  rx_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (rx_.get() < 0) throw BusError(io::errno_text(where + ": socket(AF_INET, SOCK_DGRAM)", errno));
  // Several buses (ours, python-can's) share the port, each gets every datagram.
  set_int(rx_.get(), SOL_SOCKET, SO_REUSEADDR, 1, where + ": SO_REUSEADDR");
  set_int(rx_.get(), SOL_SOCKET, SO_REUSEPORT, 1, where + ": SO_REUSEPORT");
  set_int(rx_.get(), SOL_SOCKET, SO_TIMESTAMPNS, 1, where + ": SO_TIMESTAMPNS");
  set_int(rx_.get(), SOL_SOCKET, SO_RXQ_OVFL, 1, where + ": SO_RXQ_OVFL");
  // Room for bursts (about 3 MB, a few thousand datagrams); root may exceed rmem_max.
  const int rcvbuf = 1 << 21;
  if (::setsockopt(rx_.get(), SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) < 0)
    ::setsockopt(rx_.get(), SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  // Only datagrams for the group we joined, not for any group some other socket joined.
  set_int(rx_.get(), IPPROTO_IP, IP_MULTICAST_ALL, 0, where + ": IP_MULTICAST_ALL");
  sockaddr_in bind_addr = make_addr(g.s_addr, port_);
  if (::bind(rx_.get(), reinterpret_cast<sockaddr*>(&bind_addr), sizeof bind_addr) < 0)
    throw BusError(io::errno_text(fmt::format("{}: bind({}:{})", where, group_, port_), errno));
  ip_mreqn join{};
  join.imr_multiaddr = g;
  join.imr_ifindex = static_cast<int>(lo);
  if (::setsockopt(rx_.get(), IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) < 0) {
    const int err = errno;
    throw BusError(io::errno_text(fmt::format("{}: joining {} on lo{}", where, group_,
                                              err == ENODEV ? " (is lo up? ip link set lo up)" : ""), err));
  }

  tx_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (tx_.get() < 0) throw BusError(io::errno_text(where + ": socket(AF_INET, SOCK_DGRAM)", errno));
  // TTL 0: looped back to this host's members, never transmitted (python-can: hop_limit=0).
  set_int(tx_.get(), IPPROTO_IP, IP_MULTICAST_TTL, 0, where + ": IP_MULTICAST_TTL");
  set_int(tx_.get(), IPPROTO_IP, IP_MULTICAST_LOOP, 1, where + ": IP_MULTICAST_LOOP");
  ip_mreqn via{};
  via.imr_ifindex = static_cast<int>(lo);
  if (::setsockopt(tx_.get(), IPPROTO_IP, IP_MULTICAST_IF, &via, sizeof via) < 0)
    throw BusError(io::errno_text(where + ": IP_MULTICAST_IF lo", errno));
  sockaddr_in local = make_addr(htonl(INADDR_LOOPBACK), 0);
  if (::bind(tx_.get(), reinterpret_cast<sockaddr*>(&local), sizeof local) < 0)
    throw BusError(io::errno_text(where + ": bind(127.0.0.1:0)", errno));
  sockaddr_in dst = make_addr(g.s_addr, port_);
  if (::connect(tx_.get(), reinterpret_cast<sockaddr*>(&dst), sizeof dst) < 0) {
    const int err = errno;
    throw BusError(io::errno_text(fmt::format("{}: connect to {}:{} via lo{}", where, group_, port_,
                                              err == ENETUNREACH ? " (is lo up? ip link set lo up)" : ""), err));
  }
  socklen_t len = sizeof local;
  ::getsockname(tx_.get(), reinterpret_cast<sockaddr*>(&local), &len);
  tx_port_ = ntohs(local.sin_port);
  check_route_once(where, g, lo);
}

std::string UdpmcBus::url() const { return fmt::format("udpmc:{}:{}", group_, port_); }

bool UdpmcBus::send(const Frame& f, std::chrono::nanoseconds timeout) {
  std::vector<uint8_t> datagram;
  datagram.reserve(160);
  udpmc::encode(f, datagram);
  std::optional<io::Deadline> deadline;  // only computed when the buffer is full
  for (;;) {
    const ssize_t n = ::send(tx_.get(), datagram.data(), datagram.size(), 0);
    if (n == static_cast<ssize_t>(datagram.size())) {
      ++stats_.frames_out;
      return true;
    }
    const int err = n < 0 ? errno : EMSGSIZE;
    if (err == EINTR) continue;
    // ECONNREFUSED: an ICMP error from an earlier datagram; nothing is wrong with this one.
    if (err == ECONNREFUSED) continue;
    if (err == EAGAIN || err == ENOBUFS) {
      if (!deadline) deadline.emplace(timeout);
      if (deadline->poll_ms() == 0) {
        ++stats_.dropped;
        return false;
      }
      if (err == EAGAIN) io::wait(tx_.get(), POLLOUT, *deadline);
      else ::usleep(100);
      continue;
    }
    throw BusError(io::errno_text(url() + ": send", err));
  }
}

std::optional<Frame> UdpmcBus::accept_datagram(std::span<const uint8_t> datagram, double timestamp) {
  const udpmc::Decoded d = udpmc::decode(datagram);
  switch (d.status) {
    case udpmc::Decoded::Status::malformed:
      ++stats_.malformed;
      return std::nullopt;
    case udpmc::Decoded::Status::fd_frame:
      ++stats_.dropped;
      return std::nullopt;
    case udpmc::Decoded::Status::ok:
      break;
  }
  if (!accepts(filters_, d.frame)) {
    ++stats_.filtered;
    return std::nullopt;
  }
  Frame f = d.frame;
  f.timestamp = timestamp;
  ++stats_.frames_in;
  return f;
}

std::optional<Frame> UdpmcBus::receive(std::chrono::nanoseconds timeout) {
  std::optional<io::Deadline> deadline;  // only computed when we have to wait
  for (;;) {
    io::BatchReceiver::Datagram d;
    while (batch_.next(d)) {
      double stamp = 0;
      for (cmsghdr* c = CMSG_FIRSTHDR(d.header); c != nullptr; c = CMSG_NXTHDR(d.header, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          stamp = static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          kernel_drops_ = drops;
        }
      }
      // Our own datagrams come back through the loop; SocketCAN does not echo to the sender either.
      const auto* from = static_cast<const sockaddr_in*>(d.header->msg_name);
      if (from->sin_family == AF_INET && from->sin_addr.s_addr == htonl(INADDR_LOOPBACK) &&
          ntohs(from->sin_port) == tx_port_)
        continue;
      if (d.truncated) {  // larger than any frame python-can could send (its buffer is 4096)
        ++stats_.malformed;
        continue;
      }
      if (auto f = accept_datagram(d.bytes, stamp)) return f;
    }
    try {
      if (batch_.fill(rx_.get())) continue;
    } catch (const std::system_error& e) {
      throw BusError(url() + ": " + e.what());
    }
    if (timeout.count() == 0) return std::nullopt;
    if (!deadline) deadline.emplace(timeout);
    if (!io::wait(rx_.get(), POLLIN, *deadline)) return std::nullopt;
  }
}

void UdpmcBus::set_filters(std::span<const Filter> filters) { filters_.assign(filters.begin(), filters.end()); }

Stats UdpmcBus::stats() const {
  Stats s = stats_;
  s.dropped += kernel_drops_;
  return s;
}

}  // namespace pal::can
