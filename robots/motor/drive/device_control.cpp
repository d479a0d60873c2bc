#include "robots/motor/drive/device_control.hpp"

namespace motor::drive {

void DeviceControl::go(std::vector<Transition>& out, int number, State to) {
  out.push_back({number, state_, to});
  state_ = to;
}

std::vector<Transition> DeviceControl::power_on() {
  std::vector<Transition> out;
  state_ = State::NotReadyToSwitchOn;
  out.push_back({0, State::NotReadyToSwitchOn, State::NotReadyToSwitchOn});
  go(out, 1, State::SwitchOnDisabled);  // self-test and initialisation are instantaneous here
  last_cw_ = 0;
  started_ = true;
  return out;
}

std::vector<Transition> DeviceControl::controlword(uint16_t cw, int16_t qs_option, bool fault_cleared) {
  const bool rising_reset = (cw & canopen::cia402::cw::kFaultResetBit) && !(last_cw_ & canopen::cia402::cw::kFaultResetBit);
  last_cw_ = cw;
  if (state_ == State::Fault) {
    std::vector<Transition> out;
    if (rising_reset && fault_cleared) go(out, 15, State::SwitchOnDisabled);
    return out;
  }
  if (cw & canopen::cia402::cw::kFaultResetBit) return {};  // bit 7 outside fault: no command
  return command(canopen::cia402::command_from_controlword(cw), qs_option);
}

std::vector<Transition> DeviceControl::command(Command c, int16_t qs_option) {
  std::vector<Transition> out;
  if (!started_) return out;
  switch (state_) {
    case State::SwitchOnDisabled:
      if (c == Command::Shutdown) go(out, 2, State::ReadyToSwitchOn);
      break;
    case State::ReadyToSwitchOn:
      if (c == Command::SwitchOn) go(out, 3, State::SwitchedOn);
      else if (c == Command::EnableOperation) {
        go(out, 3, State::SwitchedOn);
        go(out, 4, State::OperationEnabled);
      } else if (c == Command::DisableVoltage || c == Command::QuickStop)
        go(out, 7, State::SwitchOnDisabled);
      break;
    case State::SwitchedOn:
      if (c == Command::EnableOperation) go(out, 4, State::OperationEnabled);
      else if (c == Command::Shutdown) go(out, 6, State::ReadyToSwitchOn);
      else if (c == Command::DisableVoltage || c == Command::QuickStop) go(out, 10, State::SwitchOnDisabled);
      break;
    case State::OperationEnabled:
      if (c == Command::SwitchOn) go(out, 5, State::SwitchedOn);  // "disable operation"
      else if (c == Command::Shutdown) go(out, 8, State::ReadyToSwitchOn);
      else if (c == Command::DisableVoltage) go(out, 9, State::SwitchOnDisabled);
      else if (c == Command::QuickStop) {
        go(out, 11, State::QuickStopActive);
        if (qs_option == quick_stop_option::kDisableDrive) go(out, 12, State::SwitchOnDisabled);
      }
      break;
    case State::QuickStopActive:
      if (c == Command::DisableVoltage) go(out, 12, State::SwitchOnDisabled);
      else if (c == Command::EnableOperation && quick_stop_option::stays(qs_option))
        go(out, 16, State::OperationEnabled);
      break;
    case State::NotReadyToSwitchOn:
    case State::FaultReactionActive:
    case State::Fault:
    case State::Unknown: break;
  }
  return out;
}

std::vector<Transition> DeviceControl::fault() {
  std::vector<Transition> out;
  if (state_ == State::FaultReactionActive || state_ == State::Fault) return out;
  go(out, 13, State::FaultReactionActive);
  return out;
}

std::vector<Transition> DeviceControl::stop_complete(int16_t qs_option) {
  std::vector<Transition> out;
  if (state_ == State::QuickStopActive && !quick_stop_option::stays(qs_option)) go(out, 12, State::SwitchOnDisabled);
  else if (state_ == State::FaultReactionActive) go(out, 14, State::Fault);
  return out;
}

}  // namespace motor::drive
