#include "sim/world/camera/marker.hpp"

#include <opencv2/imgproc.hpp>

namespace cleaning::sim {

std::array<MarkerFeature, 10> MarkerGeometry::features() const {
  const double hx = length_m / 2, hy = width_m / 2;
  return {{{"corner_front_left", hx, hy},
           {"corner_front_right", hx, -hy},
           {"corner_rear_right", -hx, -hy},
           {"corner_rear_left", -hx, hy},
           {"left_front_third", hx / 3, hy},
           {"left_rear_third", -hx / 3, hy},
           {"right_front_third", hx / 3, -hy},
           {"right_rear_third", -hx / 3, -hy},
           {"front_middle", hx, 0.0},
           {"rear_middle", -hx, 0.0}}};
}

cv::Mat makeMarkerTexture(const MarkerGeometry& g, double px_per_m) {
  const int w = std::max(16, static_cast<int>(g.length_m * px_per_m));
  const int h = std::max(16, static_cast<int>(g.width_m * px_per_m));
  cv::Mat m(h, w, CV_8U, cv::Scalar(235));
  // Marker point (x forward, y left) -> texture pixel.
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>((x + g.length_m / 2) * px_per_m),
                     static_cast<int>((g.width_m / 2 - y) * px_per_m));
  };
  const int t = std::max(2, static_cast<int>(0.12 * std::min(w, h)));  // frame thickness
  const cv::Scalar black(20);
  cv::rectangle(m, cv::Rect(0, 0, w, h), black, t * 2);  // half of it is outside
  const int s = t;                                      // size of the marks
  // Distinct marks just inside each corner.
  cv::rectangle(m, cv::Rect(w - t - s - 2, t + 2, s, s), black, cv::FILLED);           // front-left: square
  cv::circle(m, {w - t - s / 2 - 2, h - t - s / 2 - 2}, s / 2, black, cv::FILLED);    // front-right: disc
  std::vector<cv::Point> tri{{t + 2, h - t - 2}, {t + 2 + s, h - t - 2}, {t + 2, h - t - 2 - s}};
  cv::fillConvexPoly(m, tri, black);                                                   // rear-right: triangle
  cv::line(m, {t + 2, t + 2}, {t + 2 + s, t + 2 + s}, black, std::max(1, s / 4));       // rear-left: cross
  cv::line(m, {t + 2 + s, t + 2}, {t + 2, t + 2 + s}, black, std::max(1, s / 4));
  // Side features: teeth and notches on the frame, a different shape on each side.
  const auto features = g.features();
  for (int i = 4; i < 10; ++i) {
    const cv::Point c = px(features[i].x, features[i].y);
    if (i == 4 || i == 5) {  // left side: square tooth pointing in
      cv::rectangle(m, cv::Rect(c.x - s / 2, t, s, s), black, cv::FILLED);
    } else if (i == 6 || i == 7) {  // right side: white notch through the frame
      cv::rectangle(m, cv::Rect(c.x - s / 3, h - t, 2 * s / 3, t), cv::Scalar(235), cv::FILLED);
    } else if (i == 8) {  // front: triangle pointing in
      std::vector<cv::Point> p{{w - t, c.y - s / 2}, {w - t, c.y + s / 2}, {w - t - s, c.y}};
      cv::fillConvexPoly(m, p, black);
    } else {  // rear: two white notches
      cv::rectangle(m, cv::Rect(0, c.y - s / 2, t, s / 3), cv::Scalar(235), cv::FILLED);
      cv::rectangle(m, cv::Rect(0, c.y + s / 6, t, s / 3), cv::Scalar(235), cv::FILLED);
    }
  }
  return m;
}

}  // namespace cleaning::sim
