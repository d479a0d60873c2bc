#pragma once
// The CiA 402 device control state machine of one drive (the transitions 0..16 of the table).
// It decides states only; the drive node does the ramps and tells it when a stop completed.
#include <cstdint>
#include <vector>

#include "robots/motor/canopen/cia402.hpp"

namespace motor::drive {

using canopen::cia402::Command;
using canopen::cia402::State;

struct Transition {
  int number;  // 0..16 as numbered in CiA 402
  State from;
  State to;
  bool operator==(const Transition&) const = default;
};

// Quick stop option codes (0x605A) this drive supports.
namespace quick_stop_option {
constexpr int16_t kDisableDrive = 0;       // power off at once, then switch on disabled
constexpr int16_t kSlowDownRamp = 1;       // 0x6084 ramp, then switch on disabled
constexpr int16_t kQuickStopRamp = 2;      // 0x6085 ramp, then switch on disabled
constexpr int16_t kSlowDownRampStay = 5;   // 0x6084 ramp, stay in quick stop active
constexpr int16_t kQuickStopRampStay = 6;  // 0x6085 ramp, stay in quick stop active
constexpr bool supported(int16_t v) { return v == 0 || v == 1 || v == 2 || v == 5 || v == 6; }
constexpr bool stays(int16_t v) { return v >= 5; }
}  // namespace quick_stop_option

// Fault reaction option codes (0x605E).
namespace fault_reaction_option {
constexpr int16_t kDisableDrive = 0;
constexpr int16_t kSlowDownRamp = 1;
constexpr int16_t kQuickStopRamp = 2;
constexpr bool supported(int16_t v) { return v >= 0 && v <= 2; }
}  // namespace fault_reaction_option

class DeviceControl {
 public:
  State state() const { return state_; }

  // Transitions 0 and 1: start -> not ready to switch on -> switch on disabled.
  std::vector<Transition> power_on();

  // A controlword from SDO or RPDO. Fault reset acts on the rising edge of bit 7 and only
  // when `fault_cleared` (the cause has gone).
  std::vector<Transition> controlword(uint16_t cw, int16_t quick_stop_option, bool fault_cleared);

  // A command raised inside the drive (abort connection option 0x6007).
  std::vector<Transition> command(Command c, int16_t quick_stop_option);

  // Transition 13 (a fault while not already in fault reaction or fault).
  std::vector<Transition> fault();

  // The stop ramp of quick stop active or fault reaction active reached zero:
  // 12 (quick stop options 1, 2) or 14.
  std::vector<Transition> stop_complete(int16_t quick_stop_option);

 private:
  void go(std::vector<Transition>& out, int number, State to);
  State state_ = State::NotReadyToSwitchOn;
  bool started_ = false;
  uint16_t last_cw_ = 0;
};

}  // namespace motor::drive
