#pragma once
// Finding Flo's marker without templates (to start tracking, and to pick it up again
// when the network has lost it): its black frame is the darkest closed outline in the
// image; candidate quadrilaterals from the outlines of dark regions are taken back to
// the marker's plane, kept if they are a rectangle of the marker's size, and the corner
// order (which side is Flo's front) is chosen nearest the guessed heading, or without
// a guess by the marker's pattern (its front half carries more black than its rear).
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vision_server/matcher/image.hpp"
#include "vision_server/server/top_marker.hpp"

namespace cleaning::vision {

struct MarkerFinderConfig {
  int block = 21;              // adaptive threshold neighbourhood (pixels, odd)
  double dark_offset = 35;     // darker than the neighbourhood by this (grey levels at gain 1)
  double min_area_px = 40;     // of a candidate's outline
  double size_tolerance = 0.4; // relative, on the plane (the orientation comes from the guess)
  double max_guess_distance_m = 0.8;  // a guess's candidate must be this close
  double front_contrast = 4;   // grey levels: the front half must be this much darker (no guess)
  double body_max_std = 0;     // grey levels: below the marker's near edge, Flo's body side is one flat
                               // face; a chair seat has carpet and legs under it (0: no check)
};

struct MarkerDetection {
  PlanarPose pose;
  std::array<Eigen::Vector2d, 4> corners;  // image, in TopMarker::corners() order
  double size_error = 0;                   // relative
  double front_contrast = 0;               // rear minus front mean grey (no guess)
};

class MarkerFinder {
 public:
  MarkerFinder(const MarkerGeometry& geometry, const MarkerFinderConfig& config = {});

  // With a guess: the candidate nearest it (within max_guess_distance_m), oriented by it.
  std::optional<MarkerDetection> find(const GrayView& frame, const PlanarPose& guess, double gain = 1.0) const;
  // Without: the best-shaped candidate whose front is clear from the pattern.
  std::optional<MarkerDetection> find_anywhere(const GrayView& frame, double gain = 1.0) const;
  // Every rectangle of the marker's size (both front/rear orientations), for tests.
  std::vector<MarkerDetection> candidates(const GrayView& frame, double gain = 1.0) const;

 private:
  double half_mean(const GrayView& frame, const PlanarPose& pose, bool front) const;
  double body_std(const GrayView& frame, const PlanarPose& pose) const;

  MarkerGeometry geo_;
  MarkerFinderConfig config_;
};

}  // namespace cleaning::vision
