#pragma once
// Shared by the accuracy tests: the calibration every test uses (from sim images of bare
// carpet, computed once per process), the server's own configuration, and small statistics.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cleaning/image_t.hpp"
#include "pal/core/params.hpp"
#include "tests/vision_server/accuracy/sim_scenes.hpp"
#include "vision_server/server/pipeline.hpp"

namespace cleaning::vision::simscene {

inline CalibratorConfig calibration_config(int degree) {
  CalibratorConfig c;  // the defaults of config/vision_server.yaml
  c.degree = degree;
  return c;
}

// Lens-weighted (degree 4) and flat (degree 0, "before calibration") from the same frames.
inline const FreeSpaceCalibration& calibration(int degree) {
  static const FreeSpaceCalibration flat = calibrate_in_sim(bare_carpet_room(7), calibration_config(0));
  static const FreeSpaceCalibration lens = calibrate_in_sim(bare_carpet_room(7), calibration_config(4));
  return degree == 0 ? flat : lens;
}

// The vision server's configuration and committed calibration, as the running server has them.
inline PipelineConfig server_config() {
  pal::Params params = pal::Params::load(std::string(CLEANING_SOURCE_DIR) + "/config/vision_server.yaml");
  return PipelineConfig::from_params(params);
}
inline FreeSpaceCalibration server_calibration() {
  return FreeSpaceCalibration::load(std::string(CLEANING_SOURCE_DIR) + "/config/vision/free_space_joh.yaml");
}

// A rendered grey image as the camera's message to the server.
inline image_t image_message(const cv::Mat& img, int64_t frame = 1, int64_t utime = 0) {
  image_t m;
  m.utime = utime, m.frame = frame, m.width = static_cast<int16_t>(img.cols), m.height = static_cast<int16_t>(img.rows);
  m.size = img.cols * img.rows;
  m.data.assign(img.data, img.data + m.size);
  return m;
}

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double k = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(k));
  const std::size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (v[j] - v[i]) * (k - static_cast<double>(i));
}

}  // namespace cleaning::vision::simscene
