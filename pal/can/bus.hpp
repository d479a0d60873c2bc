#pragma once
// One CAN bus, whatever carries it: a SocketCAN interface or python-can's UDP multicast bus.
// Open one with pal::can::open("socketcan:vcan0" | "udpmc" | "auto" ...), see url.hpp.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pal/can/filter.hpp"
#include "pal/can/frame.hpp"
#include "pal/can/url.hpp"

namespace pal::can {

// Opening or using a bus failed; the message names the bus and the cause.
struct BusError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Stats {
  uint64_t frames_in = 0;   // delivered by receive()
  uint64_t frames_out = 0;  // accepted by send()
  uint64_t malformed = 0;   // datagrams that are not a valid frame (udpmc), short reads (socketcan)
  uint64_t dropped = 0;     // lost before us: kernel receive-queue overflow (SO_RXQ_OVFL),
                            // CAN FD frames we cannot carry, and sends refused by a full buffer
  uint64_t filtered = 0;    // valid frames that no software filter accepted (udpmc)
};

class Bus {
 public:
  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // Queues one frame. When the kernel buffer is full, waits up to `timeout` for room; returns
  // false (and counts a drop) if there is still none. Throws BusError on other failures.
  virtual bool send(const Frame& frame, std::chrono::nanoseconds timeout = std::chrono::milliseconds(100)) = 0;

  // The next frame that passes the filters, waiting up to `timeout` (negative: forever).
  // Frames carry the kernel's receive timestamp (seconds since the epoch).
  virtual std::optional<Frame> receive(std::chrono::nanoseconds timeout) = 0;

  // Readable when receive() may return a frame without waiting (it may still find only a
  // malformed or filtered datagram and return nothing with timeout 0).
  virtual int fd() const = 0;

  // Replaces the receive filters (kernel CAN_RAW_FILTER on socketcan, software on udpmc).
  // An empty list receives everything.
  virtual void set_filters(std::span<const Filter> filters) = 0;

  virtual Stats stats() const = 0;

  // The interface name ("vcan0") or "udpmc", for candump-style output.
  virtual std::string name() const = 0;
  // The canonical URL this bus was opened with ("socketcan:vcan0", "udpmc:239.74.163.2:43113").
  virtual std::string url() const = 0;

 protected:
  Bus() = default;
};

// Opens the bus a URL names (url.hpp). Throws UrlError for a malformed URL and BusError when
// the bus cannot be opened (no CAN in the kernel, no such interface, socket errors).
std::unique_ptr<Bus> open(std::string_view url);

// Where notices go (auto's choice of backend, udpmc routing hints). Default: stderr, prefixed
// "pal::can: ". Pass nullptr to restore the default.
using NoticeHandler = std::function<void(std::string_view)>;
void set_notice_handler(NoticeHandler handler);
void notice(std::string_view text);

}  // namespace pal::can
