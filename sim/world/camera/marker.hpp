#pragma once
// Flo's rectangular marker pattern (paper Figure 6a), painted on Flo's top. Ten features
// (four corners, two on each long side, one on each short side) each look different so
// that ten templates can be taken from them.
#include <array>
#include <opencv2/core.hpp>
#include <string>

namespace cleaning::sim {

struct MarkerFeature {
  std::string name;
  double x, y;  // metres in Flo's frame (x forward, y left), on the marker plane
};

struct MarkerGeometry {
  double length_m = 0.36;  // along Flo's x
  double width_m = 0.30;   // along Flo's y
  double height_m = 0.33;  // marker plane above the floor (Flo's top)
  std::array<MarkerFeature, 10> features() const;
};

// The pattern as an 8-bit texture seen from above with Flo's front to the right:
// column 0 is Flo's rear, row 0 is Flo's left side. px_per_m sets the resolution.
cv::Mat makeMarkerTexture(const MarkerGeometry& g, double px_per_m = 500.0);

}  // namespace cleaning::sim
