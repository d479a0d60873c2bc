#pragma once
// python-can's udp_multicast bus ("udpmc:GROUP:PORT"), kept on this host: the group is joined
// and sent to on lo only, with TTL 0, so no datagram or IGMP report reaches a real network.
// python-can peers hear us when the group routes via lo (ip route add 224.0.0.0/4 dev lo, as
// scripts/vcan-run and the tests' namespaces set up); otherwise open() prints a notice.
#include <cstdint>
#include <string>
#include <vector>

#include "pal/can/bus.hpp"
#include "pal/can/io.hpp"

namespace pal::can {

class UdpmcBus final : public Bus {
 public:
  UdpmcBus(std::string group, uint16_t port);

  bool send(const Frame& frame, std::chrono::nanoseconds timeout) override;
  using Bus::send;
  std::optional<Frame> receive(std::chrono::nanoseconds timeout) override;
  int fd() const override { return rx_.get(); }
  void set_filters(std::span<const Filter> filters) override;
  Stats stats() const override;
  std::string name() const override { return "udpmc"; }
  std::string url() const override;

  // Feeds one datagram through decoding, filtering and counting as if received; for tests of
  // the malformed-datagram path that need no socket. Returns the frame if it is delivered.
  std::optional<Frame> accept_datagram(std::span<const uint8_t> datagram, double timestamp);

 private:
  std::string group_;
  uint16_t port_;
  io::UniqueFd rx_;  // bound to GROUP:PORT, member on lo
  io::UniqueFd tx_;  // bound to 127.0.0.1:ephemeral; its port tells our own datagrams apart
  uint16_t tx_port_ = 0;
  std::vector<Filter> filters_;
  io::BatchReceiver batch_;
  Stats stats_;
  uint64_t kernel_drops_ = 0;
};

}  // namespace pal::can
