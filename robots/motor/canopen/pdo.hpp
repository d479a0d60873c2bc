#pragma once
// Process data objects: mapping entries (0x16xx/0x1Axx sub-entries), the COB-ID flag bits of
// the communication parameters (0x14xx/0x18xx sub 1), and packing of mapped values.
#include <cstdint>
#include <vector>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/result.hpp"

namespace canopen {

constexpr int kMaxPdoBytes = 8;
constexpr int kMaxMappedObjects = 8;

namespace pdo_cob_flags {
constexpr uint32_t kInvalid = 1u << 31;  // PDO does not exist / is not valid
constexpr uint32_t kNoRtr = 1u << 30;    // TPDO: no RTR allowed
constexpr uint32_t kExtended = 1u << 29;  // 29-bit CAN-ID (not supported here)
constexpr uint32_t kIdMask = 0x7FF;
}  // namespace pdo_cob_flags

// Transmission types (sub 2): 0 acyclic synchronous, 1..240 every n-th SYNC,
// 254/255 event-driven (manufacturer/profile specific).
constexpr bool is_synchronous(uint8_t transmission_type) { return transmission_type <= 240; }

struct MappingEntry {
  uint16_t index = 0;
  uint8_t sub = 0;
  uint8_t bits = 0;

  constexpr uint32_t encode() const { return (uint32_t{index} << 16) | (uint32_t{sub} << 8) | bits; }
  static constexpr MappingEntry decode(uint32_t v) {
    return {static_cast<uint16_t>(v >> 16), static_cast<uint8_t>((v >> 8) & 0xFF), static_cast<uint8_t>(v & 0xFF)};
  }
  bool operator==(const MappingEntry&) const = default;
};

struct PdoLayout {
  std::vector<MappingEntry> entries;  // byte-aligned objects only (8/16/24/32 bits)
  int bytes() const;
};

// Packs one raw value per entry (its low `bits` bits, little-endian). Throws
// std::invalid_argument when the values do not fit the layout.
pal::can::Frame encode_pdo(uint32_t cob_id, const PdoLayout& layout, const std::vector<uint32_t>& values);
// Unpacks; the DLC must equal the mapped length (CiA 301 lets a device reject either way).
Result<std::vector<uint32_t>> decode_pdo(const pal::can::Frame& f, const PdoLayout& layout);

constexpr int32_t sign_extend(uint32_t raw, int bits) {
  if (bits >= 32) return static_cast<int32_t>(raw);
  const uint32_t m = 1u << (bits - 1);
  raw &= (1u << bits) - 1;
  return static_cast<int32_t>((raw ^ m)) - static_cast<int32_t>(m);
}

}  // namespace canopen
