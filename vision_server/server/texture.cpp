#include "vision_server/server/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace cleaning::vision {

cv::Mat1f cell_texture(const GrayView& f, const GridGeometry& g, int size) {
  cv::Mat1f out(g.rows, g.cols);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const cv::Point2d p = g.centre(c, r);
      const int x0 = std::clamp(static_cast<int>(std::lround(p.x - (size - 1) / 2.0)), 0, f.width - size);
      const int y0 = std::clamp(static_cast<int>(std::lround(p.y - (size - 1) / 2.0)), 0, f.height - size);
      int sum = 0;
      for (int y = y0; y < y0 + size; ++y)
        for (int x = x0; x < x0 + size; ++x) sum += f.at(x, y);
      const int n = size * size;
      // Deviation from the mean, in integers (scaled by n) so the value is exact.
      long dev = 0;
      for (int y = y0; y < y0 + size; ++y)
        for (int x = x0; x < x0 + size; ++x) dev += std::labs(static_cast<long>(f.at(x, y)) * n - sum);
      out(r, c) = static_cast<float>(static_cast<double>(dev) / (static_cast<double>(n) * n));
    }
  return out;
}

}  // namespace cleaning::vision
