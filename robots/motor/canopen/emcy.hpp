#pragma once
// Emergency (COB-ID 0x080 + node): error code (U16), error register (0x1001), 5 vendor bytes.
#include <array>
#include <cstdint>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/result.hpp"

namespace canopen {

// Error codes this project emits (CiA 301 / CiA 402 tables).
namespace emcy_code {
constexpr uint16_t kNoError = 0x0000;            // "error reset or no error"
constexpr uint16_t kGeneric = 0x1000;
constexpr uint16_t kOverCurrent = 0x2310;        // continuous over-current
constexpr uint16_t kOverVoltage = 0x3210;
constexpr uint16_t kOverTemperature = 0x4210;
constexpr uint16_t kEncoder = 0x7305;            // incremental sensor 1 fault
constexpr uint16_t kCommunication = 0x8100;     // communication, generic
constexpr uint16_t kHeartbeatError = 0x8130;     // life guard or heartbeat error
constexpr uint16_t kPdoLengthShort = 0x8210;     // PDO not processed due to length error
constexpr uint16_t kPdoLengthExceeded = 0x8220;  // PDO length exceeded
constexpr uint16_t kFollowingError = 0x8611;
}  // namespace emcy_code

// Bits of the error register (0x1001).
namespace error_register {
constexpr uint8_t kGeneric = 0x01;
constexpr uint8_t kCurrent = 0x02;
constexpr uint8_t kVoltage = 0x04;
constexpr uint8_t kTemperature = 0x08;
constexpr uint8_t kCommunication = 0x10;
constexpr uint8_t kDeviceProfile = 0x20;
constexpr uint8_t kManufacturer = 0x80;
}  // namespace error_register

struct EmcyMessage {
  NodeId node = 0;
  uint16_t code = 0;
  uint8_t error_register = 0;
  std::array<uint8_t, 5> vendor{};
};

pal::can::Frame encode_emcy(const EmcyMessage& m);
Result<EmcyMessage> decode_emcy(const pal::can::Frame& f);
const char* emcy_code_text(uint16_t code);  // a short name, "unlisted" for others

}  // namespace canopen
