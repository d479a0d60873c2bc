#include "robots/motor/canopen/pdo.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "robots/motor/canopen/frame_check.hpp"

namespace canopen {

int PdoLayout::bytes() const {
  int bits = 0;
  for (const auto& e : entries) bits += e.bits;
  return bits / 8;
}

pal::can::Frame encode_pdo(uint32_t cob_id, const PdoLayout& layout, const std::vector<uint32_t>& values) {
  if (values.size() != layout.entries.size())
    throw std::invalid_argument(fmt::format("PDO 0x{:03X}: {} values for {} mapped objects", cob_id, values.size(),
                                            layout.entries.size()));
  pal::can::Frame f;
  f.id = cob_id & pdo_cob_flags::kIdMask;
  int pos = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const int nbytes = layout.entries[i].bits / 8;
    if (layout.entries[i].bits % 8 != 0 || nbytes < 1 || nbytes > 4 || pos + nbytes > kMaxPdoBytes)
      throw std::invalid_argument(fmt::format("PDO 0x{:03X}: entry {} of {} bits does not fit", cob_id, i,
                                              layout.entries[i].bits));
    for (int b = 0; b < nbytes; ++b) f.data[pos++] = static_cast<uint8_t>(values[i] >> (8 * b));
  }
  f.dlc = static_cast<uint8_t>(pos);
  return f;
}

Result<std::vector<uint32_t>> decode_pdo(const pal::can::Frame& f, const PdoLayout& layout) {
  const int want = layout.bytes();
  if (auto e = check_shape(f, "PDO", want, want)) return Error{*e};
  std::vector<uint32_t> out;
  out.reserve(layout.entries.size());
  int pos = 0;
  for (const auto& e : layout.entries) {
    uint32_t v = 0;
    for (int b = 0; b < e.bits / 8; ++b) v |= static_cast<uint32_t>(f.data[pos++]) << (8 * b);
    out.push_back(v);
  }
  return out;
}

}  // namespace canopen
