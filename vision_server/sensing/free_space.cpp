#include "vision_server/sensing/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "pal/core/error.hpp"
#include "pal/core/params.hpp"

namespace cleaning::vision {
namespace {

double spread(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size())) / m;
}

}  // namespace

FreeSpaceDetector::FreeSpaceDetector(const CarpetGridConfig& config, int w, int h, Isa isa) : grid_(config, w, h, isa) {
  cal_.grid = config;
  cal_.image_width = w;
  cal_.image_height = h;
}

FreeSpaceDetector::FreeSpaceDetector(const FreeSpaceCalibration& cal, Isa isa)
    : grid_(cal.grid, cal.image_width, cal.image_height, isa), cal_(cal), calibrated_(true) {
  grid_.set_carpet(cal.carpet, cal.floor_brightness);
}

void FreeSpaceDetector::begin_calibration(const GrayView& bare) {
  // Not a calibration sample itself: the cells where the templates were cut would match perfectly.
  grid_.learn_carpet(bare);
  cal_.carpet = grid_.carpet();
  cal_.floor_brightness = grid_.reference_brightness();
  cal_.frame_brightness = mean_brightness(bare);
  samples_.clear();
  calibrated_ = false;
}

void FreeSpaceDetector::add_calibration_frame(const GrayView& bare) {
  if (grid_.carpet().empty()) throw pal::Error("free space: add_calibration_frame before begin_calibration");
  samples_.push_back(grid_.values(bare).clone());
}

const FreeSpaceCalibration& FreeSpaceDetector::finish_calibration(int degree, double sigmas) {
  if (samples_.empty())
    throw pal::Error("free space: finish_calibration without calibration frames (add_calibration_frame after begin_calibration)");
  const GridGeometry& g = grid_.geometry();
  std::vector<cv::Point2d> at;
  std::vector<double> v;
  for (const cv::Mat1f& s : samples_)
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) {
        at.push_back(g.centre(c, r));
        v.push_back(s(r, c));
      }
  cal_.lens = Polynomial2D::fit(degree, grid_.image_width(), grid_.image_height(), at, v);
  // Once more without the outliers (beyond 3.5 robust sigmas: a stray object, a perfect self-match).
  {
    std::vector<double> res;
    for (std::size_t i = 0; i < v.size(); ++i) res.push_back(std::abs(v[i] - cal_.lens(at[i].x, at[i].y)));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double limit = 3.5 * 1.4826 * sorted[sorted.size() / 2];
    std::vector<cv::Point2d> at2;
    std::vector<double> v2;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (res[i] <= limit) at2.push_back(at[i]), v2.push_back(v[i]);
    if (static_cast<int>(v2.size()) >= Polynomial2D::terms(degree))
      cal_.lens = Polynomial2D::fit(degree, grid_.image_width(), grid_.image_height(), at2, v2);
  }
  std::vector<double> normalised;
  for (std::size_t i = 0; i < v.size(); ++i) normalised.push_back(v[i] / cal_.lens(at[i].x, at[i].y));
  cal_.spread_raw = spread(v);
  cal_.spread_normalised = spread(normalised);
  cal_.threshold = 1.0 + sigmas * cal_.spread_normalised;
  calibrated_ = true;
  samples_.clear();
  return cal_;
}

cv::Mat1f FreeSpaceDetector::weights() const {
  const GridGeometry& g = grid_.geometry();
  cv::Mat1f w(g.rows, g.cols);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const cv::Point2d p = g.centre(c, r);
      w(r, c) = static_cast<float>(1.0 / std::max(cal_.lens(p.x, p.y), 1e-6));
    }
  return w;
}

FreeSpaceResult FreeSpaceDetector::detect(const GrayView& frame) {
  if (!calibrated_) throw pal::Error("free space: detect before calibration (calibrate or load a calibration)");
  FreeSpaceResult r;
  r.raw = grid_.values(frame);
  r.value = r.raw.mul(weights());
  r.threshold = cal_.threshold;
  r.gain = grid_.last_gain();
  r.floor_brightness = grid_.last_floor_brightness();
  r.free = cv::Mat1b(r.value.rows, r.value.cols);
  for (int i = 0; i < r.value.rows; ++i)
    for (int j = 0; j < r.value.cols; ++j) r.free(i, j) = r.value(i, j) < r.threshold ? 1 : 0;
  return r;
}

std::string FreeSpaceCalibration::to_yaml() const {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "free_space" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "image_width" << YAML::Value << image_width;
  e << YAML::Key << "image_height" << YAML::Value << image_height;
  e << YAML::Key << "cols" << YAML::Value << grid.cols << YAML::Key << "rows" << YAML::Value << grid.rows;
  e << YAML::Key << "template_size" << YAML::Value << grid.template_size;
  e << YAML::Key << "magnification" << YAML::Value << grid.magnification;
  e << YAML::Key << "search_radius" << YAML::Value << grid.search_radius;
  e << YAML::Key << "floor_brightness" << YAML::Value << YAML::Precision(17) << floor_brightness;
  e << YAML::Key << "frame_brightness" << YAML::Value << YAML::Precision(17) << frame_brightness;
  e << YAML::Key << "threshold" << YAML::Value << threshold;
  e << YAML::Key << "spread_raw" << YAML::Value << spread_raw;
  e << YAML::Key << "spread_normalised" << YAML::Value << spread_normalised;
  e << YAML::Key << "lens" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "degree" << YAML::Value << lens.degree();
  e << YAML::Key << "coefficients" << YAML::Value << YAML::Flow << lens.coefficients();
  e << YAML::EndMap;
  e << YAML::Key << "carpet" << YAML::Value << YAML::BeginSeq;
  for (const Template& t : carpet) {
    std::vector<int> px(t.pixels(), t.pixels() + t.size() * t.size());
    e << YAML::Flow << px;
  }
  e << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

void FreeSpaceCalibration::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw pal::Error("{}: cannot write the free-space calibration", path);
  out << to_yaml();
  if (!out) throw pal::Error("{}: writing the free-space calibration failed", path);
}

FreeSpaceCalibration FreeSpaceCalibration::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw pal::Error("{}: cannot open the free-space calibration", path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

FreeSpaceCalibration FreeSpaceCalibration::parse(const std::string& yaml, const std::string& source) {
  pal::Params p = pal::Params::parse(yaml, source);
  FreeSpaceCalibration c;
  c.image_width = p.require<int>("free_space.image_width");
  c.image_height = p.require<int>("free_space.image_height");
  c.grid.cols = p.require<int>("free_space.cols");
  c.grid.rows = p.require<int>("free_space.rows");
  c.grid.template_size = p.require<int>("free_space.template_size");
  c.grid.magnification = p.require<int>("free_space.magnification");
  c.grid.search_radius = p.require<int>("free_space.search_radius");
  // (Files from before the floor's brightness was the grid's light have reference_brightness instead: calibrate again.)
  c.floor_brightness = p.require<double>("free_space.floor_brightness");
  c.frame_brightness = p.require<double>("free_space.frame_brightness");
  if (!(c.frame_brightness > 0))
    throw pal::Error("{}: key 'free_space.frame_brightness': must be > 0, got {}", p.where("free_space.frame_brightness"), c.frame_brightness);
  c.threshold = p.require<double>("free_space.threshold");
  c.spread_raw = p.get<double>("free_space.spread_raw", 0.0);
  c.spread_normalised = p.get<double>("free_space.spread_normalised", 0.0);
  const int degree = p.require<int>("free_space.lens.degree");
  const auto coeffs = p.require<std::vector<double>>("free_space.lens.coefficients");
  try {
    c.lens = Polynomial2D(degree, c.image_width, c.image_height, coeffs);
  } catch (const pal::Error& e) {
    throw pal::Error("{}: key 'free_space.lens': {}", p.where("free_space.lens"), e.what());
  }
  const YAML::Node carpet = p.node("free_space.carpet");
  if (!carpet || !carpet.IsSequence() || carpet.size() == 0)
    throw pal::Error("{}: key 'free_space.carpet' must be a non-empty list of templates", p.where("free_space"));
  for (std::size_t i = 0; i < carpet.size(); ++i) {
    const std::string where = p.where(carpet[i]) + ": key 'free_space.carpet[" + std::to_string(i) + "]'";
    std::vector<int> px;
    try {
      px = carpet[i].as<std::vector<int>>();
    } catch (const YAML::Exception&) {
      throw pal::Error("{}: expected a list of grey values", where);
    }
    const int n = c.grid.template_size * c.grid.template_size;
    if (static_cast<int>(px.size()) != n) throw pal::Error("{}: expected {} grey values, got {}", where, n, px.size());
    std::vector<std::uint8_t> bytes;
    for (int v : px) {
      if (v < 0 || v > 255) throw pal::Error("{}: grey value {} is outside 0..255", where, v);
      bytes.push_back(static_cast<std::uint8_t>(v));
    }
    try {
      c.carpet.emplace_back(c.grid.template_size, c.grid.magnification, c.grid.magnification, bytes);
    } catch (const pal::Error& e) {
      throw pal::Error("{}: {}", where, e.what());
    }
  }
  c.grid.carpet_templates = static_cast<int>(c.carpet.size());
  p.finish();
  return c;
}

}  // namespace cleaning::vision
