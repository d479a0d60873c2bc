#pragma once
// Calibration mode (Figure 3): the first frame of bare carpet gives the carpet templates,
// the next ones (every `every`-th, so the robot has moved between them) the samples the
// lens polynomial is fitted to.
#include "vision_server/sensing/free_space.hpp"

namespace cleaning::vision {

struct CalibratorConfig {
  CarpetGridConfig grid;
  int frames = 40;      // samples to collect after the learning frame
  int every = 3;        // use every n-th frame
  int degree = 4;       // of the lens polynomial (0: a flat model, "uncalibrated")
  double sigmas = 4.0;  // threshold = 1 + sigmas * spread of normalised bare carpet
};

class Calibrator {
 public:
  Calibrator(const CalibratorConfig& config, int image_width, int image_height, Isa isa = best_isa());
  // Returns true once enough frames are in. Throws pal::Error on a frame of the wrong size.
  bool add(const GrayView& frame);
  int collected() const { return collected_; }
  bool done() const { return collected_ >= config_.frames; }
  // Fits and returns the calibration. Throws pal::Error before any sample.
  FreeSpaceCalibration finish();

 private:
  CalibratorConfig config_;
  FreeSpaceDetector detector_;
  int seen_ = 0, collected_ = 0;
};

}  // namespace cleaning::vision
