#pragma once
// SDO abort codes (CiA 301, 7.2.4.3.17): the ones a server or client here may send.
#include <cstdint>

namespace canopen {

enum class SdoAbort : uint32_t {
  ToggleBit = 0x05030000,
  Timeout = 0x05040000,
  CommandSpecifier = 0x05040001,
  UnsupportedAccess = 0x06010000,
  WriteOnly = 0x06010001,  // attempt to read a write-only object
  ReadOnly = 0x06010002,   // attempt to write a read-only object
  NoObject = 0x06020000,
  NotMappable = 0x06040041,
  PdoLengthExceeded = 0x06040042,
  ParameterIncompatible = 0x06040043,
  HardwareError = 0x06060000,
  LengthMismatch = 0x06070010,
  LengthTooHigh = 0x06070012,
  LengthTooLow = 0x06070013,
  NoSubIndex = 0x06090011,
  ValueRange = 0x06090030,
  ValueTooHigh = 0x06090031,
  ValueTooLow = 0x06090032,
  General = 0x08000000,
  DeviceState = 0x08000022,  // data cannot be transferred because of the present device state
};

constexpr uint32_t code(SdoAbort a) { return static_cast<uint32_t>(a); }
const char* sdo_abort_text(uint32_t code);  // the CiA 301 wording, "unlisted abort code" otherwise

}  // namespace canopen
