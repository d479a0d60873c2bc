#include "robots/motor/canopen/cia402.hpp"

namespace canopen::cia402 {

State state_from_statusword(uint16_t s) {
  if ((s & 0x4F) == 0x00) return State::NotReadyToSwitchOn;
  if ((s & 0x4F) == 0x40) return State::SwitchOnDisabled;
  if ((s & 0x6F) == 0x21) return State::ReadyToSwitchOn;
  if ((s & 0x6F) == 0x23) return State::SwitchedOn;
  if ((s & 0x6F) == 0x27) return State::OperationEnabled;
  if ((s & 0x6F) == 0x07) return State::QuickStopActive;
  if ((s & 0x4F) == 0x0F) return State::FaultReactionActive;
  if ((s & 0x4F) == 0x08) return State::Fault;
  return State::Unknown;
}

uint16_t statusword_state_bits(State s) {
  switch (s) {
    case State::NotReadyToSwitchOn: return 0x00;
    case State::SwitchOnDisabled: return 0x40;
    case State::ReadyToSwitchOn: return 0x21;
    case State::SwitchedOn: return 0x23;
    case State::OperationEnabled: return 0x27;
    case State::QuickStopActive: return 0x07;
    case State::FaultReactionActive: return 0x0F;
    case State::Fault: return 0x08;
    case State::Unknown: break;
  }
  return 0x00;
}

Command command_from_controlword(uint16_t c) {
  if (c & cw::kFaultResetBit) return Command::FaultReset;
  if ((c & 0x02) == 0x00) return Command::DisableVoltage;  // bit 1 clear: x x 0 x
  if ((c & 0x06) == 0x02) return Command::QuickStop;       // bits 2,1 = 0,1
  if ((c & 0x07) == 0x06) return Command::Shutdown;        // bits 2,1,0 = 1,1,0
  if ((c & 0x0F) == 0x07) return Command::SwitchOn;        // bits 3..0 = 0,1,1,1
  if ((c & 0x0F) == 0x0F) return Command::EnableOperation;
  return Command::None;
}

uint16_t controlword_for(Command c) {
  switch (c) {
    case Command::Shutdown: return cw::kShutdown;
    case Command::SwitchOn: return cw::kSwitchOn;
    case Command::EnableOperation: return cw::kEnableOperation;
    case Command::DisableVoltage: return cw::kDisableVoltage;
    case Command::QuickStop: return cw::kQuickStop;
    case Command::FaultReset: return cw::kFaultResetBit;
    case Command::None: break;
  }
  return cw::kDisableVoltage;
}

const char* state_name(State s) {
  switch (s) {
    case State::NotReadyToSwitchOn: return "not ready to switch on";
    case State::SwitchOnDisabled: return "switch on disabled";
    case State::ReadyToSwitchOn: return "ready to switch on";
    case State::SwitchedOn: return "switched on";
    case State::OperationEnabled: return "operation enabled";
    case State::QuickStopActive: return "quick stop active";
    case State::FaultReactionActive: return "fault reaction active";
    case State::Fault: return "fault";
    case State::Unknown: break;
  }
  return "unknown";
}

const char* command_name(Command c) {
  switch (c) {
    case Command::None: return "none";
    case Command::Shutdown: return "shutdown";
    case Command::SwitchOn: return "switch on";
    case Command::EnableOperation: return "enable operation";
    case Command::DisableVoltage: return "disable voltage";
    case Command::QuickStop: return "quick stop";
    case Command::FaultReset: return "fault reset";
  }
  return "?";
}

uint16_t next_controlword_towards_enabled(State current, uint16_t previous) {
  switch (current) {
    case State::SwitchOnDisabled: return cw::kShutdown;
    case State::ReadyToSwitchOn: return cw::kSwitchOn;
    case State::SwitchedOn:
    case State::OperationEnabled: return cw::kEnableOperation;
    case State::QuickStopActive: return cw::kDisableVoltage;  // leave quick stop via switch on disabled
    case State::Fault:
      // Bit 7 must rise: send it only after a controlword without it.
      return (previous & cw::kFaultResetBit) ? cw::kDisableVoltage : cw::kFaultResetBit;
    case State::NotReadyToSwitchOn:
    case State::FaultReactionActive:
    case State::Unknown: break;
  }
  return cw::kDisableVoltage;
}

}  // namespace canopen::cia402
