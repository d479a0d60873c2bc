#include "vision_server/server/calibrator.hpp"

#include "pal/core/error.hpp"

namespace cleaning::vision {

Calibrator::Calibrator(const CalibratorConfig& c, int w, int h, Isa isa) : config_(c), detector_(c.grid, w, h, isa) {
  if (c.frames < 1) throw pal::Error("calibration: frames must be >= 1, got {}", c.frames);
  if (c.every < 1) throw pal::Error("calibration: every must be >= 1, got {}", c.every);
  if (c.degree < 0 || c.degree > 6) throw pal::Error("calibration: degree must be 0..6, got {}", c.degree);
}

bool Calibrator::add(const GrayView& frame) {
  if (done()) return true;
  if (seen_++ == 0) {
    detector_.begin_calibration(frame);
    return false;
  }
  if ((seen_ - 1) % config_.every != 0) return false;
  detector_.add_calibration_frame(frame);
  ++collected_;
  return done();
}

FreeSpaceCalibration Calibrator::finish() {
  if (collected_ == 0) throw pal::Error("calibration: no bare-carpet frames collected after the first");
  return detector_.finish_calibration(config_.degree, config_.sigmas);
}

}  // namespace cleaning::vision
