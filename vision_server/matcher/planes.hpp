#pragma once
// Sample planes of one frame. A template magnified mag_x times reads every mag_x-th
// column, so the frame is split once per frame into mag_x planes (plane p holds columns
// p, p+mag_x, ...): in its plane a magnified template reads consecutive bytes, the SIMD
// kernels load whole rows, and positions x, x+mag_x, ... are consecutive columns.
// The y magnification is only a row step. Rows are padded (kPlanePadding) for the
// kernels' full-width loads.
#include <array>
#include <cstdint>
#include <vector>

#include "vision_server/matcher/image.hpp"
#include "vision_server/matcher/kernels.hpp"

namespace cleaning::vision {

class PlaneSet {
 public:
  // Splits the frame for every magnification whose bit (1 << (mag_x - 1)) is set.
  void build(const GrayView& frame, unsigned mag_mask);

  // Pointer to the plane pixel holding image pixel (x, y) (the plane of x mod mag_x).
  const std::uint8_t* at(int mag_x, int x, int y) const {
    const Plane& p = planes_[static_cast<std::size_t>(mag_x - 1)];
    const int phase = x % mag_x;
    return p.data.data() + p.offset[static_cast<std::size_t>(phase)] + static_cast<std::ptrdiff_t>(y) * p.stride + x / mag_x;
  }
  std::ptrdiff_t stride(int mag_x) const { return planes_[static_cast<std::size_t>(mag_x - 1)].stride; }

 private:
  struct Plane {
    std::vector<std::uint8_t> data;  // all phases, one after the other
    std::array<std::ptrdiff_t, 4> offset{};
    std::ptrdiff_t stride = 0;
  };
  std::array<Plane, 4> planes_;
};

}  // namespace cleaning::vision
