#include "robots/joh/radio_payload.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace joh {

std::optional<PileReport> decode_pile_report(const std::vector<unsigned char>& p) {
  if (p.size() != 12) return std::nullopt;
  float f[3];
  for (int k = 0; k < 3; ++k) {
    std::uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u |= static_cast<std::uint32_t>(p[static_cast<std::size_t>(4 * k + i)]) << (8 * i);
    std::memcpy(&f[k], &u, 4);
    if (!std::isfinite(f[k])) return std::nullopt;
  }
  return PileReport{f[0], f[1], f[2]};
}

}  // namespace joh
