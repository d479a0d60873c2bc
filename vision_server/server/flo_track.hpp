#pragma once
// Tracking Flo for the server: looking for the marker near the pose a client gave
// (MarkerFinder), then the Kalman template network on its ten points, Flo's pose from
// the points the network is sure of, and back to looking (near the last good pose)
// when the network has lost it for a few frames; every few frames the marker's pattern is
// read at the tracked pose, and a track turned by quarter turns is set right. Optionally,
// with no pose given, looking for the marker anywhere.
#include <optional>

#include "vision_server/sensing/template_network.hpp"
#include "vision_server/server/marker_finder.hpp"
#include "vision_server/server/top_marker.hpp"

namespace cleaning::vision {

struct FloTrackConfig {
  NetworkConfig network;
  MarkerFinderConfig finder;
  int lost_after_frames = 5;    // frames without a good pose before looking again
  double max_rms_px = 2.5;      // of a pose's reprojection
  int min_points = 4;
  int border_px = 2;            // points closer than this to the border cannot start a template
  int pattern_check_frames = 10;  // while tracking, the marker's pattern is read this often: a track started
                                  // turned by 90 or 180 degrees (ordered by the guess, or far off) is turned
                                  // right and its templates taken again (0: never)
};

enum class TrackState { kOff, kSearching, kTracking };

struct FloEstimate {
  bool visible = false;
  bool from_finder = false;     // this frame's pose is the finder's (the network just started)
  bool heading_checked = false; // the track's corner order is the pattern's (at the start or a check since)
  PlanarPose pose;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  int n_tracked = 0;
  double rms_px = 0;
  std::array<Eigen::Vector2d, TopMarker::kPoints> points{};
};

class FloTrack {
 public:
  FloTrack(const CameraModel& camera, const TopMarker& marker, const FloTrackConfig& config = {}, Isa isa = best_isa());

  void start(const PlanarPose& guess);  // look near here
  void start_anywhere();                // look everywhere
  void stop();
  TrackState state() const { return state_; }

  FloEstimate update(const GrayView& frame, double gain = 1.0);

  int64_t acquisitions() const { return acquisitions_; }
  int64_t losses() const { return losses_; }
  int64_t pattern_turns() const { return pattern_turns_; }
  const TemplateNetwork& network() const { return network_; }
  const MarkerGeometry& geometry() const { return geo_; }

 private:
  bool try_acquire(const GrayView& frame, double gain, FloEstimate& out);
  // The network started on the marker's points for Flo at `pose`; their image positions, or
  // nullopt (and the network as it was) if one is too near the border.
  std::optional<std::vector<Eigen::Vector2d>> start_network(const GrayView& frame, const PlanarPose& pose);

  FloTrackConfig config_;
  MarkerGeometry geo_;
  MarkerFinder finder_;
  TemplateNetwork network_;
  std::vector<Eigen::Vector2d> model_;
  TrackState state_ = TrackState::kOff;
  bool anywhere_ = false;
  PlanarPose guess_;
  int bad_frames_ = 0;
  int frames_since_check_ = 0;
  bool checked_ = false;        // the corner order is the pattern's
  int64_t acquisitions_ = 0, losses_ = 0, pattern_turns_ = 0;
};

}  // namespace cleaning::vision
