#include "robots/motor/canopen/heartbeat.hpp"

#include <fmt/format.h>

#include "robots/motor/canopen/frame_check.hpp"

namespace canopen {

pal::can::Frame encode_heartbeat(NodeId node, NmtState state) {
  pal::can::Frame f;
  f.id = cob::heartbeat(node);
  f.dlc = 1;
  f.data[0] = static_cast<uint8_t>(state);
  return f;
}

Result<HeartbeatMessage> decode_heartbeat(const pal::can::Frame& f) {
  const CobInfo c = classify(f.id);
  if (c.service != Service::Heartbeat) return Error{fmt::format("heartbeat: {} is not a heartbeat COB-ID", describe(f.id))};
  if (auto e = check_shape(f, "heartbeat", 1, 1)) return Error{*e};
  switch (f.data[0]) {
    case 0x00: case 0x04: case 0x05: case 0x7F: break;
    default:
      return Error{fmt::format("heartbeat: node {} reports state 0x{:02X}, not one of 0x00/0x04/0x05/0x7F", c.node,
                               f.data[0])};
  }
  return HeartbeatMessage{c.node, static_cast<NmtState>(f.data[0])};
}

}  // namespace canopen
