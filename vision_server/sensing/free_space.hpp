#pragma once
// Free floor space (section 2.2, Figures 3 and 4a). Calibration: on bare carpet, a 2-D
// polynomial over image position is fitted to the grid's values (the lens's effect);
// at run time each value is divided by the polynomial there (so bare carpet reads about
// 1.0 everywhere) and cells below the threshold are free.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision_server/sensing/carpet_grid.hpp"
#include "vision_server/sensing/polynomial2d.hpp"

namespace cleaning::vision {

// What calibration learns; saved to and loaded from YAML.
struct FreeSpaceCalibration {
  CarpetGridConfig grid;
  int image_width = 0, image_height = 0;
  std::vector<Template> carpet;
  double floor_brightness = 0;  // of the floor ahead when the carpet was learnt (carpet_grid.hpp): the grid's light
  double frame_brightness = 0;  // the learning frame's mean: the light for Flo's marker (pipeline.cpp)
  Polynomial2D lens;       // expected raw value of bare carpet at an image position
  double threshold = 1.5;  // on the normalised value
  // Spread (standard deviation / mean) of the bare-carpet values seen in calibration,
  // before and after the lens weighting: the numbers behind Figure 3.
  double spread_raw = 0, spread_normalised = 0;

  void save(const std::string& path) const;
  std::string to_yaml() const;
  // Throws pal::Error naming the file, line and key of a bad or missing value.
  static FreeSpaceCalibration load(const std::string& path);
  static FreeSpaceCalibration parse(const std::string& yaml, const std::string& source_name);
};

struct FreeSpaceResult {
  cv::Mat1f raw;    // grid values as matched
  cv::Mat1f value;  // weighted by the lens model (about 1 on bare carpet)
  cv::Mat1b free;   // 1 free, 0 occupied
  double threshold = 0;
  double gain = 1;  // brightness gain applied
  double floor_brightness = 0;  // the frame's, measured for the gain (carpet_grid.hpp)
};

class FreeSpaceDetector {
 public:
  FreeSpaceDetector(const CarpetGridConfig& config, int image_width, int image_height, Isa isa = best_isa());
  explicit FreeSpaceDetector(const FreeSpaceCalibration& cal, Isa isa = best_isa());

  // Calibration mode: begin_calibration learns the carpet templates from a frame of bare
  // carpet; add_calibration_frame (other frames of bare carpet) collects the samples.
  void begin_calibration(const GrayView& bare_carpet);
  void add_calibration_frame(const GrayView& bare_carpet);
  // Fits the lens polynomial (degree 0 is a flat model: "uncalibrated"; degree 4 can
  // follow a centre hump with raised corners, perspective plus barrel distortion), drops
  // outliers beyond 3.5 robust sigmas and fits again, and sets the threshold to
  // 1 + sigmas * the spread of the normalised bare-carpet values.
  // Throws pal::Error if no frames were added.
  const FreeSpaceCalibration& finish_calibration(int degree = 4, double sigmas = 4.0);
  bool calibrated() const { return calibrated_; }
  const FreeSpaceCalibration& calibration() const { return cal_; }
  void set_threshold(double t) { cal_.threshold = t; }

  // Throws pal::Error before calibration.
  FreeSpaceResult detect(const GrayView& frame);
  CarpetGrid& grid() { return grid_; }
  // The lens weight of every cell (1 / expected bare-carpet value).
  cv::Mat1f weights() const;

 private:
  CarpetGrid grid_;
  FreeSpaceCalibration cal_;
  bool calibrated_ = false;
  std::vector<cv::Mat1f> samples_;
};

}  // namespace cleaning::vision
