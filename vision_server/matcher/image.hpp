#pragma once
// A read-only view of an 8-bit grayscale image: the matcher's only input type, so the
// engine needs no OpenCV at its core; of() adapts a cv::Mat without copying.
#include <cstddef>
#include <cstdint>

#include <opencv2/core/mat.hpp>

namespace cleaning::vision {

struct GrayView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  // bytes from one row to the next

  std::uint8_t at(int x, int y) const { return data[static_cast<std::ptrdiff_t>(y) * stride + x]; }
  const std::uint8_t* row(int y) const { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }

  // Throws pal::Error unless the Mat is CV_8UC1.
  static GrayView of(const cv::Mat& m);
};

}  // namespace cleaning::vision
