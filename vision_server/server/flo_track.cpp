#include "vision_server/server/flo_track.hpp"

#include <cmath>

#include "pal/core/error.hpp"

namespace cleaning::vision {
namespace {
std::vector<Eigen::Vector2d> model_of(const TopMarker& m) {
  const auto p = m.points();
  return {p.begin(), p.end()};
}
}  // namespace

FloTrack::FloTrack(const CameraModel& camera, const TopMarker& marker, const FloTrackConfig& config, Isa isa)
    : config_(config), geo_(camera, marker), finder_(geo_, config.finder), network_(model_of(marker), config.network, isa),
      model_(model_of(marker)) {}

void FloTrack::start(const PlanarPose& guess) {
  guess_ = guess;
  anywhere_ = false;
  state_ = TrackState::kSearching;
  bad_frames_ = 0;
}

void FloTrack::start_anywhere() {
  anywhere_ = true;
  state_ = TrackState::kSearching;
  bad_frames_ = 0;
}

void FloTrack::stop() { state_ = TrackState::kOff; }

std::optional<std::vector<Eigen::Vector2d>> FloTrack::start_network(const GrayView& frame, const PlanarPose& pose) {
  std::vector<Eigen::Vector2d> pts;
  const int b = config_.border_px;
  for (const auto& e : geo_.expected_points(pose)) {
    if (!e || e->x() < b || e->y() < b || e->x() >= frame.width - b || e->y() >= frame.height - b) return std::nullopt;
    pts.push_back(*e);
  }
  try {
    network_.initialise(frame, pts);
  } catch (const pal::Error&) {
    return std::nullopt;  // a point too near the border for its template
  }
  return pts;
}

bool FloTrack::try_acquire(const GrayView& frame, double gain, FloEstimate& out) {
  const auto d = anywhere_ ? finder_.find_anywhere(frame, gain) : finder_.find(frame, guess_, gain);
  if (!d) return false;
  const auto pts = start_network(frame, d->pose);
  if (!pts) return false;  // keep looking
  ++acquisitions_;
  state_ = TrackState::kTracking;
  bad_frames_ = 0;
  checked_ = d->oriented;
  frames_since_check_ = 0;
  out.visible = true;
  out.from_finder = true;
  out.heading_checked = checked_;
  out.pose = d->pose;
  out.n_tracked = 4;
  out.cov = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.1 * 0.1).asDiagonal();
  for (std::size_t i = 0; i < pts->size(); ++i) out.points[i] = (*pts)[i];
  return true;
}

FloEstimate FloTrack::update(const GrayView& frame, double gain) {
  FloEstimate out;
  if (state_ == TrackState::kOff) return out;
  if (state_ == TrackState::kSearching) {
    try_acquire(frame, gain, out);
    return out;
  }
  const int matched = network_.update(frame);
  std::vector<Eigen::Vector2d> img;
  std::vector<Eigen::Matrix2d> covs;
  std::vector<bool> use;
  const double lim = network_.config().confident_px;
  const auto& pts = network_.points();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    img.push_back(pts[i].position);
    covs.push_back(pts[i].cov);
    // Only a template that found itself in this frame says where the marker is: the
    // others are the network's guesses from the rest, which keep each other's covariance
    // small even when none matched (the camera covered: the last pose was carried on).
    use.push_back(pts[i].matched && pts[i].cov.trace() / 2 < lim * lim);
    out.points[i] = pts[i].position;
  }
  const MarkerPoseFit fit = geo_.fit(model_, img, covs, use);
  out.n_tracked = matched;
  if (fit.valid && fit.used >= config_.min_points && fit.rms_px <= config_.max_rms_px) {
    out.visible = true;
    out.pose = fit.pose;
    out.cov = fit.cov;
    out.rms_px = fit.rms_px;
    bad_frames_ = 0;
    guess_ = fit.pose;
    anywhere_ = false;
    if (config_.pattern_check_frames > 0 && ++frames_since_check_ >= config_.pattern_check_frames) {
      frames_since_check_ = 0;
      const auto k = finder_.pattern_turn(frame, fit.pose);
      if (k && *k == 0) checked_ = true;
      if (k && *k != 0) {
        // The templates are the marker's, put to the wrong points: take them again at the
        // turned pose's points (they are where the same image features are).
        PlanarPose turned = fit.pose;
        turned.heading = std::remainder(turned.heading + *k * M_PI / 2, 2 * M_PI);
        if (const auto pts_now = start_network(frame, turned)) {  // else tried again at the next check
          ++pattern_turns_;
          checked_ = true;
          out.pose = guess_ = turned;
          for (std::size_t i = 0; i < pts_now->size(); ++i) out.points[i] = (*pts_now)[i];
        }
      }
    }
    out.heading_checked = checked_;
  } else if (++bad_frames_ >= config_.lost_after_frames) {
    ++losses_;
    state_ = TrackState::kSearching;  // near the last good pose
  }
  return out;
}

}  // namespace cleaning::vision
