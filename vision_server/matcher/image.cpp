#include "vision_server/matcher/image.hpp"

#include "pal/core/error.hpp"

namespace cleaning::vision {

GrayView GrayView::of(const cv::Mat& m) {
  if (m.empty()) throw pal::Error("GrayView::of: the image is empty");
  if (m.type() != CV_8UC1)
    throw pal::Error("GrayView::of: expected an 8-bit grayscale image (CV_8UC1), got type {} with {} channels",
                     m.type(), m.channels());
  return GrayView{m.ptr<std::uint8_t>(0), m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step[0])};
}

}  // namespace cleaning::vision
