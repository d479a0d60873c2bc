#include "vision_server/sensing/carpet_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "pal/core/error.hpp"

namespace cleaning::vision {

double mean_brightness(const GrayView& f) {
  const cv::Mat m(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.data), static_cast<std::size_t>(f.stride));
  return cv::mean(m)[0];
}

double floor_brightness(const GrayView& f) {
  std::array<int, 256> hist{};
  const int y0 = (2 * f.height) / 3, x0 = f.width / 4, x1 = (3 * f.width) / 4;
  for (int y = y0; y < f.height; ++y) {
    const std::uint8_t* row = f.row(y);
    for (int x = x0; x < x1; ++x) ++hist[row[x]];
  }
  const int n = (f.height - y0) * (x1 - x0);
  // Interpolated within the median's bin: whole grey levels would step the gain by 1%.
  int seen = 0;
  for (int g = 0; g < 256; ++g) {
    const int h = hist[static_cast<std::size_t>(g)];
    if ((seen + h) * 2 >= n) return g - 0.5 + (n / 2.0 - seen) / std::max(h, 1);
    seen += h;
  }
  return 255;
}

CarpetGrid::CarpetGrid(const CarpetGridConfig& c, int image_width, int image_height, Isa isa)
    : config_(c), w_(image_width), h_(image_height), matcher_(isa) {
  if (c.cols < 1 || c.rows < 1) throw pal::Error("carpet grid: cols and rows must be >= 1, got {}x{}", c.cols, c.rows);
  if (c.carpet_templates < 1) throw pal::Error("carpet grid: carpet_templates must be >= 1, got {}", c.carpet_templates);
  if (c.search_radius < 0) throw pal::Error("carpet grid: search_radius must be >= 0, got {}", c.search_radius);
  const int span = (c.template_size - 1) * c.magnification + 1;
  if (span > image_width || span > image_height)
    throw pal::Error("carpet grid: a {}x{} template magnified {} does not fit a {}x{} image", c.template_size,
                     c.template_size, c.magnification, image_width, image_height);
  (void)Template(c.template_size, c.magnification, c.magnification,
                 std::vector<std::uint8_t>(static_cast<std::size_t>(c.template_size * c.template_size)));
  geometry_.cols = c.cols;
  geometry_.rows = c.rows;
  geometry_.dx = static_cast<double>(image_width) / c.cols;
  geometry_.dy = static_cast<double>(image_height) / c.rows;
  geometry_.x0 = geometry_.dx / 2 - 0.5;
  geometry_.y0 = geometry_.dy / 2 - 0.5;
}

void CarpetGrid::learn_carpet(const GrayView& bare) {
  if (bare.width != w_ || bare.height != h_)
    throw pal::Error("carpet grid: learning frame is {}x{}, expected {}x{}", bare.width, bare.height, w_, h_);
  const int m = config_.magnification, s = config_.template_size;
  const int span = (s - 1) * m + 1;
  std::vector<Template> t;
  const int k = config_.carpet_templates;
  for (int i = 0; i < k; ++i) {
    // Along the row at 3/4 of the image height, from 1/4 to 3/4 of its width.
    const double fx = k == 1 ? 0.5 : 0.25 + 0.5 * i / (k - 1);
    const int x = std::clamp(static_cast<int>(std::lround(fx * w_ - span / 2.0)), 0, w_ - span);
    const int y = std::clamp(static_cast<int>(std::lround(0.75 * h_ - span / 2.0)), 0, h_ - span);
    t.push_back(Template::capture(bare, x, y, s, m, m));
  }
  set_carpet(t, floor_brightness(bare));
}

void CarpetGrid::set_carpet(const std::vector<Template>& templates, double reference_brightness) {
  if (templates.empty()) throw pal::Error("carpet grid: no carpet templates");
  if (!(reference_brightness > 0)) throw pal::Error("carpet grid: reference brightness must be > 0, got {}", reference_brightness);
  for (const Template& t : templates)
    if (t.size() != config_.template_size || t.mag_x() != config_.magnification || t.mag_y() != config_.magnification)
      throw pal::Error("carpet grid: template {}x{} magnified {}x{} does not match the grid's {}x{} magnified {}", t.size(),
                       t.size(), t.mag_x(), t.mag_y(), config_.template_size, config_.template_size, config_.magnification);
  carpet_ = templates;
  reference_brightness_ = reference_brightness;
  for (int id : ids_) matcher_.remove(id);
  ids_.clear();
  const int span = (config_.template_size - 1) * config_.magnification + 1;
  for (int r = 0; r < config_.rows; ++r)
    for (int c = 0; c < config_.cols; ++c) {
      const cv::Point2d p = geometry_.centre(c, r);
      const int x = static_cast<int>(std::lround(p.x - (span - 1) / 2.0));
      const int y = static_cast<int>(std::lround(p.y - (span - 1) / 2.0));
      for (const Template& t : carpet_)
        ids_.push_back(matcher_.add(t, Window::around(x, y, config_.search_radius, config_.search_radius)));
    }
  gain_ = 1.0;
}

void CarpetGrid::load_templates(double gain) {
  std::vector<Template> scaled;
  for (const Template& t : carpet_) {
    std::vector<std::uint8_t> px(static_cast<std::size_t>(t.size() * t.size()));
    for (std::size_t i = 0; i < px.size(); ++i)
      px[i] = static_cast<std::uint8_t>(std::clamp(std::lround(t.pixels()[i] * gain), 0L, 255L));
    scaled.emplace_back(t.size(), t.mag_x(), t.mag_y(), px);
  }
  const std::size_t k = carpet_.size();
  for (std::size_t i = 0; i < ids_.size(); ++i) matcher_.replace(ids_[i], scaled[i % k]);
  gain_ = gain;
}

cv::Mat1f CarpetGrid::values(const GrayView& frame) {
  if (frame.width != w_ || frame.height != h_)
    throw pal::Error("carpet grid: frame is {}x{}, expected {}x{}", frame.width, frame.height, w_, h_);
  if (carpet_.empty()) throw pal::Error("carpet grid: no carpet learnt (learn_carpet or set_carpet first)");
  // The gain in steps of 1% (requantising the templates costs): a function of this frame
  // alone, so the values do not depend on the frames before it.
  floor_ = floor_brightness(frame);
  const double gain = std::pow(1.01, std::round(std::log(std::max(floor_, 1.0) / reference_brightness_) / std::log(1.01)));
  if (gain != gain_) load_templates(gain);
  matcher_.match(frame);
  const std::size_t k = carpet_.size();
  const double per_pixel = 1.0 / (config_.template_size * config_.template_size);
  cv::Mat1f out(config_.rows, config_.cols);
  for (int cell = 0; cell < config_.rows * config_.cols; ++cell) {
    std::uint32_t best = UINT32_MAX;
    for (std::size_t j = 0; j < k; ++j) {
      const MatchResult& r = matcher_.result(ids_[static_cast<std::size_t>(cell) * k + j]);
      if (r.valid) best = std::min(best, r.sad);
    }
    out(cell / config_.cols, cell % config_.cols) = static_cast<float>(best * per_pixel / gain_);
  }
  return out;
}

}  // namespace cleaning::vision
