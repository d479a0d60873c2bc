#pragma once
// Flo's announcements to Joh (paper section 2): "dump_start" when DumpLitter begins to
// leave a pile (empty payload) and "pile" when it is done, with the pile's position
// relative to Flo as it is when the message is sent.
// "pile" payload, 12 bytes: three IEEE-754 float32, little-endian, in this order:
//   x_m   forward of Flo's centre, y_m to its left (metres, Flo's body frame),
//   age_s seconds between leaving the pile and sending this message.
#include <optional>
#include <vector>

namespace flo {

struct PileReport {
  float x_m = 0, y_m = 0, age_s = 0;
};

std::vector<unsigned char> encode_pile(const PileReport& p);
// nullopt when the payload is not 12 bytes.
std::optional<PileReport> decode_pile(const std::vector<unsigned char>& payload);

}  // namespace flo
