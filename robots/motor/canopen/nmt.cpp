#include "robots/motor/canopen/nmt.hpp"

#include <fmt/format.h>

#include "robots/motor/canopen/frame_check.hpp"

namespace canopen {

const char* nmt_command_name(NmtCommand c) {
  switch (c) {
    case NmtCommand::Start: return "start";
    case NmtCommand::Stop: return "stop";
    case NmtCommand::EnterPreOperational: return "enter pre-operational";
    case NmtCommand::ResetNode: return "reset node";
    case NmtCommand::ResetCommunication: return "reset communication";
  }
  return "?";
}

const char* nmt_state_name(NmtState s) {
  switch (s) {
    case NmtState::BootUp: return "boot-up";
    case NmtState::Stopped: return "stopped";
    case NmtState::Operational: return "operational";
    case NmtState::PreOperational: return "pre-operational";
  }
  return "?";
}

pal::can::Frame encode_nmt(NmtCommand command, NodeId node) {
  pal::can::Frame f;
  f.id = cob::kNmt;
  f.dlc = 2;
  f.data[0] = static_cast<uint8_t>(command);
  f.data[1] = node;
  return f;
}

Result<NmtMessage> decode_nmt(const pal::can::Frame& f) {
  if (f.id != cob::kNmt) return Error{fmt::format("NMT: frame 0x{:03X} is not 0x000", f.id)};
  if (auto e = check_shape(f, "NMT", 2, 2)) return Error{*e};
  const uint8_t cs = f.data[0];
  switch (cs) {
    case 0x01: case 0x02: case 0x80: case 0x81: case 0x82: break;
    default: return Error{fmt::format("NMT: unknown command specifier 0x{:02X}", cs)};
  }
  if (f.data[1] > kMaxNodeId) return Error{fmt::format("NMT: node id {} is above 127", f.data[1])};
  return NmtMessage{static_cast<NmtCommand>(cs), f.data[1]};
}

}  // namespace canopen
