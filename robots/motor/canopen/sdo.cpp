#include "robots/motor/canopen/sdo.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "robots/motor/canopen/frame_check.hpp"

namespace canopen {
namespace {

pal::can::Frame sdo_frame(uint32_t id, uint8_t command, uint16_t index, uint8_t sub, uint32_t payload) {
  pal::can::Frame f;
  f.id = id;
  f.dlc = 8;  // CiA 301: SDO frames always carry 8 bytes
  f.data[0] = command;
  f.data[1] = static_cast<uint8_t>(index & 0xFF);
  f.data[2] = static_cast<uint8_t>(index >> 8);
  f.data[3] = sub;
  for (int i = 0; i < 4; ++i) f.data[4 + i] = static_cast<uint8_t>(payload >> (8 * i));
  return f;
}

void check_size(uint8_t size) {
  if (size < 1 || size > 4) throw std::invalid_argument(fmt::format("expedited SDO size {} outside 1..4", size));
}

uint32_t mask(uint32_t value, uint8_t size) { return size >= 4 ? value : value & ((1u << (8 * size)) - 1); }

SdoMessage common(const pal::can::Frame& f) {
  SdoMessage m;
  m.command = f.data[0];
  m.index = static_cast<uint16_t>(f.data[1] | (f.data[2] << 8));
  m.sub = f.data[3];
  for (int i = 0; i < 4; ++i) m.data[i] = f.data[4 + i];
  return m;
}

// e=1 expedited; s=1 size indicated with n = 4 - size unused bytes.
uint8_t expedited_size(uint8_t command) { return (command & 0x01) ? static_cast<uint8_t>(4 - ((command >> 2) & 0x03)) : 0; }

}  // namespace

uint32_t SdoMessage::value() const {
  const int n = size == 0 ? 4 : size;
  uint32_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<uint32_t>(data[i]) << (8 * i);
  return v;
}

pal::can::Frame encode_sdo_download_request(NodeId server, uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
  check_size(size);
  const auto cmd = static_cast<uint8_t>(0x23 | ((4 - size) << 2));  // 0x2F/0x2B/0x27/0x23
  return sdo_frame(cob::sdo_request(server), cmd, index, sub, mask(value, size));
}

pal::can::Frame encode_sdo_upload_request(NodeId server, uint16_t index, uint8_t sub) {
  return sdo_frame(cob::sdo_request(server), 0x40, index, sub, 0);
}

pal::can::Frame encode_sdo_download_ack(NodeId server, uint16_t index, uint8_t sub) {
  return sdo_frame(cob::sdo_response(server), 0x60, index, sub, 0);
}

pal::can::Frame encode_sdo_upload_data(NodeId server, uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
  check_size(size);
  const auto cmd = static_cast<uint8_t>(0x43 | ((4 - size) << 2));  // 0x4F/0x4B/0x47/0x43
  return sdo_frame(cob::sdo_response(server), cmd, index, sub, mask(value, size));
}

pal::can::Frame encode_sdo_abort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t abort_code) {
  return sdo_frame(cob_id, 0x80, index, sub, abort_code);
}

Result<SdoMessage> decode_sdo_request(const pal::can::Frame& f) {
  if (classify(f.id).service != Service::SdoRequest)
    return Error{fmt::format("SDO request: {} is not an SDO request COB-ID", describe(f.id))};
  if (auto e = check_shape(f, "SDO request", 8, 8)) return Error{*e};
  SdoMessage m = common(f);
  switch (m.command >> 5) {  // client command specifier
    case 1:
      if (m.command & 0x02) {
        m.kind = SdoMessage::Kind::DownloadRequest;
        m.size = expedited_size(m.command);
      }  // else segmented download: Unsupported
      break;
    case 2: m.kind = SdoMessage::Kind::UploadRequest; break;
    case 4:
      m.kind = SdoMessage::Kind::Abort;
      m.abort_code = m.value();
      break;
    default: break;  // 0/3 segments, 5/6 block transfer
  }
  return m;
}

Result<SdoMessage> decode_sdo_response(const pal::can::Frame& f) {
  if (classify(f.id).service != Service::SdoResponse)
    return Error{fmt::format("SDO response: {} is not an SDO response COB-ID", describe(f.id))};
  if (auto e = check_shape(f, "SDO response", 8, 8)) return Error{*e};
  SdoMessage m = common(f);
  switch (m.command >> 5) {  // server command specifier
    case 3: m.kind = SdoMessage::Kind::DownloadAck; break;
    case 2:
      if (m.command & 0x02) {
        m.kind = SdoMessage::Kind::UploadData;
        m.size = expedited_size(m.command);
      }  // else segmented upload: Unsupported
      break;
    case 4:
      m.kind = SdoMessage::Kind::Abort;
      m.abort_code = m.value();
      break;
    default: break;
  }
  return m;
}

}  // namespace canopen
