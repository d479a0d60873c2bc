#pragma once
// NMT module control (COB-ID 0x000) and the NMT states a heartbeat reports.
#include <cstdint>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/result.hpp"

namespace canopen {

enum class NmtCommand : uint8_t {
  Start = 0x01,
  Stop = 0x02,
  EnterPreOperational = 0x80,
  ResetNode = 0x81,
  ResetCommunication = 0x82,
};

// The states as coded in a heartbeat.
enum class NmtState : uint8_t {
  BootUp = 0x00,
  Stopped = 0x04,
  Operational = 0x05,
  PreOperational = 0x7F,
};

struct NmtMessage {
  NmtCommand command;
  NodeId node;  // 0 addresses all nodes
  bool addresses(NodeId n) const { return node == 0 || node == n; }
};

const char* nmt_command_name(NmtCommand c);
const char* nmt_state_name(NmtState s);

pal::can::Frame encode_nmt(NmtCommand command, NodeId node);
Result<NmtMessage> decode_nmt(const pal::can::Frame& f);

}  // namespace canopen
