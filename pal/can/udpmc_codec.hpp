#pragma once
// The wire format of python-can 4.6.1's udp_multicast interface: one UDP datagram per frame,
// holding one msgpack map (can/interfaces/udp_multicast/utils.py, pack_message()).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pal/can/frame.hpp"

namespace pal::can::udpmc {

// Appends the datagram python-can's pack_message() produces for the same message, byte for
// byte: an 11-entry map in its key order, timestamp as float64, channel nil, data as bin.
void encode(const Frame& frame, std::vector<uint8_t>& out);
std::vector<uint8_t> encode(const Frame& frame);

struct Decoded {
  enum class Status { ok, malformed, fd_frame };
  Status status = Status::malformed;
  Frame frame;        // valid when ok; timestamp is left 0 (python-can replaces it on receipt)
  std::string error;  // why, when malformed
};

// Accepts what python-can's unpack_message(check=True) accepts for a classic frame: any key
// order, missing keys take can.Message's defaults (is_extended_id defaults to True), the sent
// timestamp is ignored. Rejects (malformed) anything python-can would reject, plus non-boolean
// flags. Valid CAN FD frames are reported as fd_frame (this bus carries classic CAN only).
Decoded decode(std::span<const uint8_t> datagram);

}  // namespace pal::can::udpmc
