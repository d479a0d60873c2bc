#pragma once
// One classic CAN 2.0 frame, the unit every CAN backend and the CANopen codec exchange.
#include <array>
#include <cstdint>

namespace pal::can {

struct Frame {
  uint32_t id = 0;            // 11-bit (or 29-bit when extended) identifier, no flag bits
  bool extended = false;
  bool remote = false;        // RTR
  bool error = false;         // an error frame (SocketCAN CAN_ERR_FLAG); id holds the error class
  uint8_t dlc = 0;            // 0..8
  std::array<uint8_t, 8> data{};
  double timestamp = 0.0;     // seconds; receive time (kernel or sender's clock), 0 when unknown

  bool operator==(const Frame& o) const {
    if (id != o.id || extended != o.extended || remote != o.remote || error != o.error || dlc != o.dlc) return false;
    for (int i = 0; i < dlc && i < 8; ++i)
      if (data[i] != o.data[i]) return false;
    return true;
  }
};

}  // namespace pal::can
