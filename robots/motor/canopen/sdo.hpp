#pragma once
// Expedited SDO (CiA 301): initiate download/upload of up to 4 bytes, and abort. Segmented and
// block transfers are recognised as such and reported as Unsupported so the peer can be
// answered with abort 0x05040001 instead of being left to time out.
#include <array>
#include <cstdint>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/result.hpp"
#include "robots/motor/canopen/sdo_abort.hpp"

namespace canopen {

struct SdoMessage {
  enum class Kind {
    DownloadRequest,  // client -> server, expedited, `size` bytes in `data` (0: size not indicated)
    DownloadAck,      // server -> client, 0x60
    UploadRequest,    // client -> server, 0x40
    UploadData,       // server -> client, expedited, `size` bytes (0: size not indicated)
    Abort,            // either direction, `abort_code`
    Unsupported,      // a valid SDO frame of a kind we do not implement (segmented, block)
  };
  Kind kind = Kind::Unsupported;
  uint8_t command = 0;  // byte 0 as received
  uint16_t index = 0;
  uint8_t sub = 0;
  uint8_t size = 0;
  std::array<uint8_t, 4> data{};
  uint32_t abort_code = 0;

  uint32_t value() const;  // data as a little-endian unsigned of `size` bytes (4 when not indicated)
};

pal::can::Frame encode_sdo_download_request(NodeId server, uint16_t index, uint8_t sub, uint32_t value, uint8_t size);
pal::can::Frame encode_sdo_upload_request(NodeId server, uint16_t index, uint8_t sub);
pal::can::Frame encode_sdo_download_ack(NodeId server, uint16_t index, uint8_t sub);
pal::can::Frame encode_sdo_upload_data(NodeId server, uint16_t index, uint8_t sub, uint32_t value, uint8_t size);
// `cob_id` is 0x600+n from a client or 0x580+n from a server.
pal::can::Frame encode_sdo_abort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t abort_code);

Result<SdoMessage> decode_sdo_request(const pal::can::Frame& f);   // frames on 0x600+n
Result<SdoMessage> decode_sdo_response(const pal::can::Frame& f);  // frames on 0x580+n

}  // namespace canopen
