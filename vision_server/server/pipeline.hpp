#pragma once
// The vision server's work, without LCM: requests in, one frame at a time through the
// stages (the clients' templates, free space, the interest operator's litter, Flo),
// messages out. The executable feeds it from its subscriptions and publishes what it
// returns, so the same code runs on wall time and in lockstep.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cleaning/flo_pose_t.hpp"
#include "cleaning/free_space_t.hpp"
#include "cleaning/image_t.hpp"
#include "cleaning/litter_seen_t.hpp"
#include "cleaning/vision_results_t.hpp"
#include "cleaning/vision_template_t.hpp"
#include "cleaning/vision_track_t.hpp"
#include "vision_server/sensing/free_space.hpp"
#include "vision_server/sensing/interest_operator.hpp"
#include "vision_server/server/flo_track.hpp"
#include "vision_server/server/template_service.hpp"

namespace pal {
class Params;
}

namespace cleaning::vision {

struct LitterConfig {
  InterestConfig interest{.sigma_cells = 1.0, .min_strength = 0.25, .max_radius_cells = 3, .min_intensity = 95, .max_intensity = 255};  // min_intensity is at the calibration's brightness
  double max_range_m = 4.0;   // candidates farther than this (or above the horizon) are dropped
  int max_candidates = 10;
  bool flat_neutral = true;   // flat cells count as carpet for the interest operator (pipeline.cpp)
  double min_carpet_around = 0;  // of the cells round an object, at least this fraction free floor (pipeline.cpp)
  double pale_ratio = 0;      // > 0: litter's pixels are this much brighter than the floor ahead
                              // (floor_brightness), the operator's colour test (interest_operator.hpp)
  double dark_ratio = 0;      // > 0: ...with no more than max_dark_pixels darker than this times the floor
};

struct PipelineConfig {
  std::string calibration;    // free-space calibration YAML; empty: none (no free space, no litter)
  std::optional<double> threshold;  // overrides the calibration's
  double min_texture = 0;     // grey levels at the calibration's brightness (texture.hpp); 0: off
  double noise_texture = 0;   // grey levels at any light: a flat face's texture from the camera's noise
  std::size_t max_templates = 20000;
  Isa isa = best_isa();
  LitterConfig litter;
  TopMarker marker;
  FloTrackConfig flo;
  bool find_flo_anywhere = false;  // look for Flo with no pose given (after a track request with on and
                                   // a NaN pose, or always when set)

  // Keys under `prefix` (see config/vision_server.yaml); pal::Error names file, line and key.
  static PipelineConfig from_params(pal::Params& p);
};

enum class Stage { kTemplates = 0, kFreeSpace, kLitter, kFlo, kTotal, kCount };
const char* stage_name(Stage s);

struct StageTime {
  double last_ms = 0, mean_ms = 0, max_ms = 0;
  int64_t runs = 0;
  void add(double ms);
};

struct FrameOutput {
  bool accepted = false;
  std::string error;                      // why a frame was refused
  std::vector<vision_results_t> results;  // one per client with templates
  std::optional<free_space_t> free_space;
  std::optional<litter_seen_t> litter;
  std::optional<flo_pose_t> flo;
};

class Pipeline {
 public:
  explicit Pipeline(const PipelineConfig& config);
  // For tests and calibration: a calibration given directly.
  Pipeline(const PipelineConfig& config, const FreeSpaceCalibration& cal);

  void set_camera(const CameraModel& camera);
  bool has_camera() const { return camera_.has_value(); }
  bool calibrated() const { return free_space_ != nullptr; }

  RequestOutcome on_template(const vision_template_t& req);
  // Starts (on) or stops Flo tracking; refused (with the reason) if the pose is not finite.
  RequestOutcome on_track(const vision_track_t& req);
  FrameOutput on_frame(const image_t& img);

  // Counters.
  int64_t frames() const { return frames_; }
  int64_t rejected_frames() const { return rejected_; }
  int64_t dropped_frames() const { return dropped_; }
  int64_t track_requests() const { return track_requests_; }
  int64_t bad_track_requests() const { return bad_track_; }
  const StageTime& time(Stage s) const { return times_[static_cast<std::size_t>(s)]; }
  TemplateService& templates() { return templates_; }
  const TemplateService& templates() const { return templates_; }
  FreeSpaceDetector* free_space() { return free_space_.get(); }
  const FloTrack* flo() const { return flo_.get(); }
  TrackState flo_state() const { return flo_ ? flo_->state() : TrackState::kOff; }

 private:
  void stage_free_space_and_litter(const GrayView& g, const image_t& img, FrameOutput& out);
  void stage_flo(const GrayView& g, const image_t& img, double gain, FrameOutput& out);

  PipelineConfig config_;
  TemplateService templates_;
  std::unique_ptr<FreeSpaceDetector> free_space_;
  std::optional<CameraModel> camera_;
  std::unique_ptr<FloTrack> flo_;
  std::optional<vision_track_t> pending_track_;  // until a camera model and a frame are there
  std::optional<vision_track_t> last_track_;     // to start again after a new camera model
  std::vector<std::uint8_t> frame_copy_;          // the current frame, for template loads
  GrayView current_;
  int64_t last_frame_number_ = -1;
  int64_t frames_ = 0, rejected_ = 0, dropped_ = 0, track_requests_ = 0, bad_track_ = 0;
  std::array<StageTime, static_cast<std::size_t>(Stage::kCount)> times_{};
};

}  // namespace cleaning::vision
