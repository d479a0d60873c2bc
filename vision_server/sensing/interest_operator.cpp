#include "vision_server/sensing/interest_operator.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pal/core/error.hpp"

namespace cleaning::vision {

InterestOperator::InterestOperator(const InterestConfig& c) : config_(c) {
  if (!(c.sigma_cells > 0)) throw pal::Error("interest operator: sigma_cells must be > 0, got {}", c.sigma_cells);
  if (c.max_radius_cells < 1) throw pal::Error("interest operator: max_radius_cells must be >= 1, got {}", c.max_radius_cells);
  if (c.min_intensity > c.max_intensity)
    throw pal::Error("interest operator: min_intensity {} is above max_intensity {}", c.min_intensity, c.max_intensity);
}

std::vector<InterestPoint> InterestOperator::find(const cv::Mat1f& values, const GridGeometry& g, const GrayView& frame,
                                                  const CameraModel* camera) {
  if (values.rows != g.rows || values.cols != g.cols)
    throw pal::Error("interest operator: values are {}x{} but the grid is {}x{}", values.cols, values.rows, g.cols, g.rows);
  const double s = config_.sigma_cells;
  cv::Mat1f smooth, lap;
  cv::GaussianBlur(values, smooth, cv::Size(0, 0), s, s, cv::BORDER_REPLICATE);
  cv::Laplacian(smooth, lap, CV_32F, 1, 1.0, 0.0, cv::BORDER_REPLICATE);
  response_ = lap * static_cast<float>(-s * s);  // scale-normalised, positive on a blob of high values

  const int R = config_.max_radius_cells;
  const cv::Mat fm(frame.height, frame.width, CV_8UC1, const_cast<std::uint8_t*>(frame.data), static_cast<std::size_t>(frame.stride));
  std::vector<InterestPoint> out;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const float v = response_(r, c);
      if (v < config_.min_strength) continue;
      bool peak = true;
      for (int dr = -1; dr <= 1 && peak; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if ((dr || dc) && rr >= 0 && rr < g.rows && cc >= 0 && cc < g.cols) {
            const float w = response_(rr, cc);
            // Strictly greater than the earlier neighbours, at least the later ones: one peak per plateau.
            if (w > v || (w == v && (dr < 0 || (dr == 0 && dc < 0)))) {
              peak = false;
              break;
            }
          }
        }
      if (!peak) continue;
      // Isolation: walk 8 directions to the zero crossing; it must be inside the grid
      // and within R cells in every direction.
      bool isolated = true;
      double radius = 0;
      const float floor_level = static_cast<float>(config_.crossing_fraction) * v;
      for (const auto& d : kEightDirections) {
        int k = 1;
        for (; k <= R; ++k) {
          const int rr = r + k * d[1], cc = c + k * d[0];
          if (rr < 0 || rr >= g.rows || cc < 0 || cc >= g.cols) {
            k = R + 1;
            break;
          }
          if (response_(rr, cc) <= floor_level) break;
        }
        if (k > R) {
          isolated = false;
          break;
        }
        // Linear interpolation of the crossing between steps k-1 and k.
        const float a = response_(r + (k - 1) * d[1], c + (k - 1) * d[0]) - floor_level,
                    b = response_(r + k * d[1], c + k * d[0]) - floor_level;
        const double frac = a / std::max(1e-9f, a - b);
        radius += (k - 1 + frac) * std::hypot(d[0] * g.dx, d[1] * g.dy);
      }
      if (!isolated) continue;
      radius /= 8;
      // Centroid of the positive response within the crossing radius.
      double sw = 0, sc = 0, sr = 0;
      for (int rr = std::max(0, r - R); rr <= std::min(g.rows - 1, r + R); ++rr)
        for (int cc = std::max(0, c - R); cc <= std::min(g.cols - 1, c + R); ++cc) {
          const float w = response_(rr, cc);
          if (w <= 0 || std::hypot((cc - c) * g.dx, (rr - r) * g.dy) > radius) continue;
          sw += w;
          sc += w * cc;
          sr += w * rr;
        }
      const cv::Point2d centre = sw > 0 ? g.centre(sc / sw, sr / sw) : g.centre(c, r);
      // Colouring: the mean grey level inside half the crossing radius (the object itself).
      cv::Mat1b mask = cv::Mat1b::zeros(frame.height, frame.width);
      cv::circle(mask, cv::Point(static_cast<int>(std::lround(centre.x)), static_cast<int>(std::lround(centre.y))),
                 std::max(1, static_cast<int>(std::lround(radius / 2))), cv::Scalar(255), cv::FILLED);
      const double intensity = cv::mean(fm, mask)[0];
      int pale = 0, dark = 0;
      if (config_.pale_level > 0) {
        // The pale pixels within the crossing radius (the object and the carpet round it).
        const int y0 = std::max(0, static_cast<int>(centre.y - radius)), y1 = std::min(frame.height - 1, static_cast<int>(centre.y + radius));
        const int x0 = std::max(0, static_cast<int>(centre.x - radius)), x1 = std::min(frame.width - 1, static_cast<int>(centre.x + radius));
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x)
            if (std::hypot(x - centre.x, y - centre.y) <= radius) {
              pale += frame.at(x, y) > config_.pale_level;
              dark += frame.at(x, y) < config_.dark_level;
            }
        if (pale < config_.min_pale_pixels || (config_.dark_level > 0 && dark > config_.max_dark_pixels)) continue;
      } else if (intensity < config_.min_intensity || intensity > config_.max_intensity) {
        continue;
      }
      InterestPoint p;
      p.pixel = {centre.x, centre.y};
      p.strength = v;
      p.radius_px = radius;
      p.mean_intensity = intensity;
      p.pale_pixels = pale;
      if (camera) p.floor = camera->image_to_floor(p.pixel);
      out.push_back(p);
    }
  std::sort(out.begin(), out.end(), [](const InterestPoint& a, const InterestPoint& b) { return a.strength > b.strength; });
  return out;
}

}  // namespace cleaning::vision
