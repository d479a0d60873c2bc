#include "vision_server/matcher/planes.hpp"

#include <cstring>

namespace cleaning::vision {

void PlaneSet::build(const GrayView& frame, unsigned mag_mask) {
  for (int m = 1; m <= 4; ++m) {
    if (!(mag_mask & (1u << (m - 1)))) continue;
    Plane& p = planes_[static_cast<std::size_t>(m - 1)];
    const int cols = (frame.width + m - 1) / m;  // the widest phase
    p.stride = (cols + kPlanePadding + 31) / 32 * 32;
    const std::ptrdiff_t phase_bytes = p.stride * frame.height;
    p.data.assign(static_cast<std::size_t>(phase_bytes * m + kPlanePadding), 0);
    for (int ph = 0; ph < m; ++ph) p.offset[static_cast<std::size_t>(ph)] = ph * phase_bytes;
    for (int y = 0; y < frame.height; ++y) {
      const std::uint8_t* src = frame.row(y);
      if (m == 1) {
        std::memcpy(p.data.data() + y * p.stride, src, static_cast<std::size_t>(frame.width));
        continue;
      }
      for (int ph = 0; ph < m; ++ph) {
        std::uint8_t* dst = p.data.data() + p.offset[static_cast<std::size_t>(ph)] + y * p.stride;
        for (int x = ph, c = 0; x < frame.width; x += m, ++c) dst[c] = src[x];
      }
    }
  }
}

}  // namespace cleaning::vision
