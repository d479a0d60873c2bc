#pragma once
// A MEP template: 8x8 or 16x16 grey values, magnified 1..4 times in x and y. A
// magnified template samples every mag-th pixel of a larger image area: its pixel
// (i, j) at position (x, y) is compared with image pixel (x + i*mag_x, y + j*mag_y).
#include <array>
#include <cstdint>
#include <span>

#include "vision_server/matcher/image.hpp"
#include "vision_server/matcher/window.hpp"

namespace cleaning::vision {

class Template {
 public:
  static constexpr int kMaxSize = 16;
  static constexpr int kMaxMag = 4;

  Template() = default;  // an 8x8, magnification 1, all zero
  // Pixels row-major, size*size of them. Throws pal::Error on a bad size or magnification.
  Template(int size, int mag_x, int mag_y, std::span<const std::uint8_t> pixels);
  // Samples the image at (x, y) (top-left of the footprint). Throws pal::Error naming
  // the position if the footprint leaves the image.
  static Template capture(const GrayView& image, int x, int y, int size, int mag_x = 1, int mag_y = 1);

  int size() const { return size_; }
  int mag_x() const { return mag_x_; }
  int mag_y() const { return mag_y_; }
  // Extent of the sampled pixels: the last sample is at x + span_x() - 1.
  int span_x() const { return (size_ - 1) * mag_x_ + 1; }
  int span_y() const { return (size_ - 1) * mag_y_ + 1; }
  const std::uint8_t* pixels() const { return px_.data(); }
  std::uint8_t at(int i, int j) const { return px_[static_cast<std::size_t>(j * size_ + i)]; }

  // Positions at which the whole footprint lies inside a width x height image.
  Window valid_positions(int width, int height) const { return {0, 0, width - span_x() + 1, height - span_y() + 1}; }

 private:
  static void check(int size, int mag_x, int mag_y);
  int size_ = 8;
  int mag_x_ = 1;
  int mag_y_ = 1;
  alignas(32) std::array<std::uint8_t, kMaxSize * kMaxSize> px_{};
};

// The definition of the match value, pixel by pixel from the image: the reference
// every kernel must reproduce exactly. (x, y) must be a valid position.
std::uint32_t sad_reference(const GrayView& image, const Template& t, int x, int y);

}  // namespace cleaning::vision
