#include "vision_server/matcher/template.hpp"

#include <cstdlib>

#include "pal/core/error.hpp"

namespace cleaning::vision {

void Template::check(int size, int mag_x, int mag_y) {
  if (size != 8 && size != 16) throw pal::Error("template: size must be 8 or 16, got {}", size);
  if (mag_x < 1 || mag_x > kMaxMag || mag_y < 1 || mag_y > kMaxMag)
    throw pal::Error("template: magnification must be 1..{} in x and y, got {}x{}", kMaxMag, mag_x, mag_y);
}

Template::Template(int size, int mag_x, int mag_y, std::span<const std::uint8_t> pixels)
    : size_(size), mag_x_(mag_x), mag_y_(mag_y) {
  check(size, mag_x, mag_y);
  if (pixels.size() != static_cast<std::size_t>(size * size))
    throw pal::Error("template: {}x{} needs {} pixels, got {}", size, size, size * size, pixels.size());
  std::copy(pixels.begin(), pixels.end(), px_.begin());
}

Template Template::capture(const GrayView& image, int x, int y, int size, int mag_x, int mag_y) {
  check(size, mag_x, mag_y);
  Template t;
  t.size_ = size;
  t.mag_x_ = mag_x;
  t.mag_y_ = mag_y;
  if (!t.valid_positions(image.width, image.height).contains(x, y))
    throw pal::Error("template capture at ({}, {}): a {}x{} template magnified {}x{} spans {}x{} pixels and "
                     "leaves the {}x{} image", x, y, size, size, mag_x, mag_y, t.span_x(), t.span_y(),
                     image.width, image.height);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) t.px_[static_cast<std::size_t>(j * size + i)] = image.at(x + i * mag_x, y + j * mag_y);
  return t;
}

std::uint32_t sad_reference(const GrayView& image, const Template& t, int x, int y) {
  std::uint32_t sum = 0;
  for (int j = 0; j < t.size(); ++j)
    for (int i = 0; i < t.size(); ++i)
      sum += static_cast<std::uint32_t>(std::abs(int{t.at(i, j)} - int{image.at(x + i * t.mag_x(), y + j * t.mag_y())}));
  return sum;
}

}  // namespace cleaning::vision
