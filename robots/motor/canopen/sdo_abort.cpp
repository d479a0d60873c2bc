#include "robots/motor/canopen/sdo_abort.hpp"

namespace canopen {

const char* sdo_abort_text(uint32_t c) {
  switch (static_cast<SdoAbort>(c)) {
    case SdoAbort::ToggleBit: return "toggle bit not alternated";
    case SdoAbort::Timeout: return "SDO protocol timed out";
    case SdoAbort::CommandSpecifier: return "client/server command specifier not valid or unknown";
    case SdoAbort::UnsupportedAccess: return "unsupported access to an object";
    case SdoAbort::WriteOnly: return "attempt to read a write only object";
    case SdoAbort::ReadOnly: return "attempt to write a read only object";
    case SdoAbort::NoObject: return "object does not exist in the object dictionary";
    case SdoAbort::NotMappable: return "object cannot be mapped to the PDO";
    case SdoAbort::PdoLengthExceeded: return "the number and length of the objects to be mapped would exceed PDO length";
    case SdoAbort::ParameterIncompatible: return "general parameter incompatibility reason";
    case SdoAbort::HardwareError: return "access failed due to a hardware error";
    case SdoAbort::LengthMismatch: return "data type does not match, length of service parameter does not match";
    case SdoAbort::LengthTooHigh: return "data type does not match, length of service parameter too high";
    case SdoAbort::LengthTooLow: return "data type does not match, length of service parameter too low";
    case SdoAbort::NoSubIndex: return "sub-index does not exist";
    case SdoAbort::ValueRange: return "invalid value for parameter";
    case SdoAbort::ValueTooHigh: return "value of parameter written too high";
    case SdoAbort::ValueTooLow: return "value of parameter written too low";
    case SdoAbort::General: return "general error";
    case SdoAbort::DeviceState: return "data cannot be transferred or stored because of the present device state";
  }
  return "unlisted abort code";
}

}  // namespace canopen
