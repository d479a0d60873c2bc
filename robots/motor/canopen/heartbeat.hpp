#pragma once
// Heartbeat (COB-ID 0x700 + node): one byte, the producer's NMT state; boot-up is state 0.
#include "pal/can/frame.hpp"
#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/nmt.hpp"
#include "robots/motor/canopen/result.hpp"

namespace canopen {

struct HeartbeatMessage {
  NodeId node;
  NmtState state;
};

pal::can::Frame encode_heartbeat(NodeId node, NmtState state);
Result<HeartbeatMessage> decode_heartbeat(const pal::can::Frame& f);

}  // namespace canopen
