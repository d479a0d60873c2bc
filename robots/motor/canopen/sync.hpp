#pragma once
// SYNC (COB-ID 0x080): empty, or one counter byte 1..240 when the producer counts.
#include <cstdint>
#include <optional>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/result.hpp"

namespace canopen {

struct SyncMessage {
  std::optional<uint8_t> counter;
};

pal::can::Frame encode_sync(std::optional<uint8_t> counter = std::nullopt);
Result<SyncMessage> decode_sync(const pal::can::Frame& f);

}  // namespace canopen
