#pragma once
// Finding Flo's marker without templates (to start tracking, and to pick it up again
// when the network has lost it): its black frame is the darkest closed outline in the
// image; candidate quadrilaterals from the outlines of dark regions are taken back to
// the marker's plane, kept if they are a rectangle of the marker's size, and the corner
// order (which side is Flo's front) is read from the marker's pattern: its left half
// carries more black than its right (the teeth), its front half more than its rear. The
// rectangle is nearly square, so without that all four orders fit; where the pattern is
// not clear (far off, blurred) the order nearest the guessed heading is taken.
#include <cmath>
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
  double alignment_margin = 0.05;     // the orders along the marker must be this much less dark inside than the
                                     // ones across it (interior_dark) ...
  double orientation_margin = 0.04;  // ... and the pattern's order must score this much (pattern_score; the
                                     // other aligned order scores as much below 0) to be taken
  double pattern_max_range_m = 1.8;  // farther off the marks are a few pixels: the pattern is not read
                                     // (seeded views, Flo sideways at 2-2.5 m: read the wrong way). Else the
                                     // guess orders the corners
  double body_max_std = 0;     // grey levels: below the marker's near edge, Flo's body side is one flat
                               // face; a chair seat has carpet and legs under it (0: no check)
};

struct MarkerDetection {
  PlanarPose pose;
  std::array<Eigen::Vector2d, 4> corners;  // image, in TopMarker::corners() order
  double size_error = 0;                   // relative
  double front_contrast = 0;               // rear minus front mean grey (no guess)
  // The shares of the marker's halves that are black, inside its frame, in this order:
  double pattern_score = NAN;              // left less right plus front less rear (the sim's pattern:
                                           // about 16 % of the left half, 14 % of the front, 9 % of the
                                           // rear and 6.5 % of the right; NaN if partly out of view)
  double interior_dark = NAN;              // their mean: an order across the marker samples its frame
                                           // (both NaN unread: beyond pattern_max_range_m)
  bool oriented = false;                   // the order is the pattern's (else any order that fits)
};

class MarkerFinder {
 public:
  MarkerFinder(const MarkerGeometry& geometry, const MarkerFinderConfig& config = {});

  // With a guess: the candidate nearest it (within max_guess_distance_m), oriented by it.
  std::optional<MarkerDetection> find(const GrayView& frame, const PlanarPose& guess, double gain = 1.0) const;
  // Without: the best-shaped candidate whose front is clear from the pattern.
  std::optional<MarkerDetection> find_anywhere(const GrayView& frame, double gain = 1.0) const;
  // Every rectangle of the marker's size: in the pattern's corner order where it is clear,
  // else in every order that fits.
  std::vector<MarkerDetection> candidates(const GrayView& frame, double gain = 1.0) const;
  // The black share of each half of the marker's inside, inset_m from its edges, for Flo at `pose`.
  struct HalfDark {
    bool valid = false;  // all four halves in view
    double front = 0, rear = 0, left = 0, right = 0;
  };
  HalfDark half_dark(const GrayView& frame, const PlanarPose& pose, double inset_m) const;
  // For a pose of Flo (a tracked one): by how many quarter turns the pattern says its heading
  // is to be turned (0 when it is right), or nullopt where the pattern is not clear.
  std::optional<int> pattern_turn(const GrayView& frame, const PlanarPose& pose) const;

 private:
  enum class Half { kFront, kRear, kLeft, kRight };
  std::vector<std::uint8_t> half_samples(const GrayView& frame, const PlanarPose& pose, Half half, int n_out,
                                         int n_across, double inset) const;
  double half_mean(const GrayView& frame, const PlanarPose& pose, Half half) const;
  double half_dark_fraction(const GrayView& frame, const PlanarPose& pose, Half half, double inset) const;
  void read_pattern(const GrayView& frame, MarkerDetection& d) const;  // interior_dark and pattern_score
  // Of the orders of one rectangle (read_pattern'ed), the pattern's, where it is clear.
  std::optional<std::size_t> pattern_order(const std::vector<MarkerDetection>& orders) const;
  double body_std(const GrayView& frame, const PlanarPose& pose) const;

  MarkerGeometry geo_;
  MarkerFinderConfig config_;
};

}  // namespace cleaning::vision
