#pragma once
// Receive filters in SocketCAN's id:mask form, applied by the kernel (socketcan) or in
// software with the kernel's exact rules (udpmc), so a filter means the same on both.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "pal/can/frame.hpp"

namespace pal::can {

// linux/can.h flag bits, repeated here so users need no kernel CAN headers.
inline constexpr uint32_t kEffFlag = 0x80000000U;  // extended frame format
inline constexpr uint32_t kRtrFlag = 0x40000000U;  // remote transmission request
inline constexpr uint32_t kErrFlag = 0x20000000U;  // error frame
inline constexpr uint32_t kSffMask = 0x000007FFU;
inline constexpr uint32_t kEffMask = 0x1FFFFFFFU;
inline constexpr uint32_t kErrMask = 0x1FFFFFFFU;

// A frame passes when (raw_id(frame) & can_mask) == (can_id & can_mask); with inverted, when
// it does not. can_id/can_mask may carry kEffFlag/kRtrFlag like struct can_filter.
struct Filter {
  uint32_t can_id = 0;
  uint32_t can_mask = 0;
  bool inverted = false;
  bool operator==(const Filter&) const = default;
};

// The id as the kernel matches it: identifier plus EFF/RTR flag bits.
uint32_t raw_id(const Frame& f);

bool matches(const Filter& filter, const Frame& f);

// True when any filter matches (the kernel ORs CAN_RAW_FILTER entries). An empty list passes
// everything. Error frames are not subject to id filters (the kernel has a separate error mask).
bool accepts(std::span<const Filter> filters, const Frame& f);

// candump's filter syntax: "ID:MASK" or "ID~MASK" (inverted), hex. An ID written with
// exactly 8 digits is extended (sets kEffFlag), as in candump. Throws std::invalid_argument
// naming the text and what is wrong.
Filter parse_filter(std::string_view text);

std::string to_string(const Filter& f);

}  // namespace pal::can
