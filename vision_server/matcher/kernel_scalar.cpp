// The scalar kernel: plain loops, the reference the SIMD kernels are tested against.
#include <cstdlib>

#include "vision_server/matcher/kernels.hpp"

namespace cleaning::vision::detail {

void block_scalar(const BlockArgs& a) {
  const std::ptrdiff_t rs = a.stride * a.row_step;
  for (int b = 0; b < a.ny; ++b) {
    for (int x = 0; x < a.nx; ++x) {
      const std::uint8_t* base = a.img + b * a.stride + x;
      unsigned sum = 0;
      for (int j = 0; j < a.size; ++j) {
        const std::uint8_t* r = base + j * rs;
        const std::uint8_t* t = a.tmpl + j * a.size;
        for (int i = 0; i < a.size; ++i) sum += static_cast<unsigned>(std::abs(int{t[i]} - int{r[i]}));
      }
      a.out[b * a.out_stride + x * a.out_xstep] = static_cast<std::uint16_t>(sum);
    }
  }
}

int argmin_scalar(const std::uint16_t* v, int n) {
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (v[i] < v[best]) best = i;
  return best;
}

}  // namespace cleaning::vision::detail
