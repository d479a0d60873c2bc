#include "robots/motor/canopen/sync.hpp"

#include <fmt/format.h>

#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/frame_check.hpp"

namespace canopen {

pal::can::Frame encode_sync(std::optional<uint8_t> counter) {
  pal::can::Frame f;
  f.id = cob::kSync;
  if (counter) {
    f.dlc = 1;
    f.data[0] = *counter;
  }
  return f;
}

Result<SyncMessage> decode_sync(const pal::can::Frame& f) {
  if (f.id != cob::kSync) return Error{fmt::format("SYNC: frame 0x{:03X} is not 0x080", f.id)};
  if (auto e = check_shape(f, "SYNC", 0, 1)) return Error{*e};
  if (f.dlc == 0) return SyncMessage{};
  if (f.data[0] < 1 || f.data[0] > 240) return Error{fmt::format("SYNC: counter {} outside 1..240", f.data[0])};
  return SyncMessage{f.data[0]};
}

}  // namespace canopen
