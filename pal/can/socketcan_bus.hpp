#pragma once
// SocketCAN raw socket backend ("socketcan:IFACE"): non-blocking, kernel id filters
// (CAN_RAW_FILTER), all error frames (CAN_RAW_ERR_FILTER), kernel receive timestamps
// (SO_TIMESTAMP) and the kernel's drop counter (SO_RXQ_OVFL).
#include <string>

#include "pal/can/bus.hpp"
#include "pal/can/io.hpp"

namespace pal::can {

class SocketCanBus final : public Bus {
 public:
  explicit SocketCanBus(std::string iface);

  bool send(const Frame& frame, std::chrono::nanoseconds timeout) override;
  using Bus::send;
  std::optional<Frame> receive(std::chrono::nanoseconds timeout) override;
  int fd() const override { return fd_.get(); }
  void set_filters(std::span<const Filter> filters) override;
  Stats stats() const override;
  std::string name() const override { return iface_; }
  std::string url() const override { return "socketcan:" + iface_; }

  // True when this kernel has CAN and `iface` is an existing CAN interface.
  static bool interface_exists(const std::string& iface);
  // True when socket(AF_CAN) works here.
  static bool kernel_has_can();

 private:
  std::string iface_;
  io::UniqueFd fd_;
  io::BatchReceiver batch_;
  Stats stats_;
  uint64_t kernel_drops_ = 0;  // last SO_RXQ_OVFL value (cumulative for the socket)
};

}  // namespace pal::can
