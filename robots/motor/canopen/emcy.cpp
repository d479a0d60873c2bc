#include "robots/motor/canopen/emcy.hpp"

#include <fmt/format.h>

#include "robots/motor/canopen/frame_check.hpp"

namespace canopen {

pal::can::Frame encode_emcy(const EmcyMessage& m) {
  pal::can::Frame f;
  f.id = cob::emcy(m.node);
  f.dlc = 8;
  f.data[0] = static_cast<uint8_t>(m.code & 0xFF);
  f.data[1] = static_cast<uint8_t>(m.code >> 8);
  f.data[2] = m.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = m.vendor[i];
  return f;
}

Result<EmcyMessage> decode_emcy(const pal::can::Frame& f) {
  const CobInfo c = classify(f.id);
  if (c.service != Service::Emcy) return Error{fmt::format("EMCY: {} is not an EMCY COB-ID", describe(f.id))};
  if (auto e = check_shape(f, "EMCY", 8, 8)) return Error{*e};
  EmcyMessage m;
  m.node = c.node;
  m.code = static_cast<uint16_t>(f.data[0] | (f.data[1] << 8));
  m.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) m.vendor[i] = f.data[3 + i];
  return m;
}

const char* emcy_code_text(uint16_t code) {
  switch (code) {
    case emcy_code::kNoError: return "error reset";
    case emcy_code::kGeneric: return "generic error";
    case emcy_code::kOverCurrent: return "over-current";
    case emcy_code::kOverVoltage: return "over-voltage";
    case emcy_code::kOverTemperature: return "over-temperature";
    case emcy_code::kEncoder: return "encoder fault";
    case emcy_code::kCommunication: return "communication error";
    case emcy_code::kHeartbeatError: return "heartbeat error";
    case emcy_code::kPdoLengthShort: return "PDO not processed due to length error";
    case emcy_code::kPdoLengthExceeded: return "PDO length exceeded";
    case emcy_code::kFollowingError: return "following error";
    default: return "unlisted";
  }
}

}  // namespace canopen
