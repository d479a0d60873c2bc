#pragma once
// CiA 402 device control: the controlword commands a master sends, the states a statusword
// encodes, and the step a master takes next to reach "operation enabled".
#include <cstdint>

namespace canopen::cia402 {

enum class State {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
  Unknown,  // a statusword matching no row of the table
};

enum class Command {
  None,              // no transition requested (e.g. bits not matching any command)
  Shutdown,          // 0x06: transitions 2, 6, 8
  SwitchOn,          // 0x07: transition 3 (also "disable operation", transition 5)
  EnableOperation,   // 0x0F: transitions 4, 16 (and 3+4 from ready to switch on)
  DisableVoltage,    // 0x00: transitions 7, 9, 10, 12
  QuickStop,         // 0x02: transitions 7, 10, 11
  FaultReset,        // rising edge of bit 7: transition 15
};

namespace sw {  // statusword bits
constexpr uint16_t kReadyToSwitchOn = 1u << 0;
constexpr uint16_t kSwitchedOn = 1u << 1;
constexpr uint16_t kOperationEnabled = 1u << 2;
constexpr uint16_t kFault = 1u << 3;
constexpr uint16_t kVoltageEnabled = 1u << 4;
constexpr uint16_t kQuickStop = 1u << 5;  // 0 = quick stop active
constexpr uint16_t kSwitchOnDisabled = 1u << 6;
constexpr uint16_t kWarning = 1u << 7;
constexpr uint16_t kRemote = 1u << 9;
constexpr uint16_t kTargetReached = 1u << 10;
constexpr uint16_t kInternalLimit = 1u << 11;
constexpr uint16_t kSpeedZero = 1u << 12;  // profile velocity mode: "speed" bit
}  // namespace sw

namespace cw {  // controlword values and bits
constexpr uint16_t kShutdown = 0x06;
constexpr uint16_t kSwitchOn = 0x07;
constexpr uint16_t kEnableOperation = 0x0F;
constexpr uint16_t kDisableVoltage = 0x00;
constexpr uint16_t kQuickStop = 0x02;
constexpr uint16_t kFaultResetBit = 0x80;
constexpr uint16_t kHaltBit = 0x100;
}  // namespace cw

State state_from_statusword(uint16_t statusword);
// The state bits (0-3, 5, 6) of `s`; a device adds voltage enabled, remote, etc.
uint16_t statusword_state_bits(State s);
// Decodes the command bits (0-3, 7) without edge detection: bit 7 set reads as FaultReset.
Command command_from_controlword(uint16_t controlword);
uint16_t controlword_for(Command c);
const char* state_name(State s);
const char* command_name(Command c);

// The controlword a master sends next to walk `current` towards operation enabled. A fault is
// reset by a rising edge of bit 7, so it alternates with `previous` (the last controlword sent).
uint16_t next_controlword_towards_enabled(State current, uint16_t previous);

}  // namespace canopen::cia402
