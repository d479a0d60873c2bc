#pragma once
// The interest operator (section 2.2, Figures 4b and 5): a zero-crossing convolution,
// the Laplacian of a Gaussian, over the grid of correlation values. A litter pile is a
// small patch of high values (it does not look like carpet) amid low ones: the response
// -sigma^2 * LoG peaks on it and crosses zero all round it within a few cells. A peak
// whose zero crossing does not close within max_radius_cells is part of something large
// (a wall, furniture) and is not isolated; a peak whose pixels are not of the litter's
// brightness is not of "about the right colouring".
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vision_server/matcher/image.hpp"
#include "vision_server/sensing/camera_model.hpp"
#include "vision_server/sensing/carpet_grid.hpp"

namespace cleaning::vision {

struct InterestConfig {
  double sigma_cells = 1.0;     // of the Gaussian
  double min_strength = 0.25;   // least response of a peak (units of the values)
  int max_radius_cells = 3;     // the zero crossing must close within this
  // The crossing is where the response falls to this fraction of the peak's (0: to zero). On
  // bare carpet the response wanders a few hundredths either side of zero, and a pile whose
  // ring stayed at +0.01 for three cells in one direction was taken for part of something large.
  double crossing_fraction = 0;
  double min_intensity = 0;     // mean grey level of the object's pixels must lie in this range
  double max_intensity = 255;
  // Litter is paler than anything else on the floor (sim: 225 against carpet ~95, walls ~155,
  // cabinets 175): with pale_level > 0 an object needs min_pale_pixels pixels brighter than
  // pale_level within its crossing radius, instead of the mean grey test above (whose circle
  // is mostly carpet for a small pile, and passed a pale wall's base).
  double pale_level = 0;
  int min_pale_pixels = 4;
  // ...and no more than max_dark_pixels darker than dark_level (0: no limit) there: the pale
  // pattern of Flo's marker sits in a black border, litter on carpet in nothing so dark.
  double dark_level = 0;
  int max_dark_pixels = 0;
};

// The eight grid directions (column, row steps), counter-clockwise from +column.
inline constexpr int kEightDirections[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

struct InterestPoint {
  Eigen::Vector2d pixel;                // image position (response-weighted centroid)
  std::optional<Eigen::Vector2d> floor; // relative to the robot (x ahead, y left), if below the horizon
  double strength = 0;                  // peak response
  double radius_px = 0;                 // mean distance to the zero crossing
  double mean_intensity = 0;            // of the object's pixels
  int pale_pixels = 0;                  // brighter than pale_level within the radius (when tested)
};

class InterestOperator {
 public:
  explicit InterestOperator(const InterestConfig& config = {});

  // values: a grid of correlation values laid out by geometry; frame: the image they
  // came from (for the colouring test). Strongest first.
  std::vector<InterestPoint> find(const cv::Mat1f& values, const GridGeometry& geometry, const GrayView& frame,
                                  const CameraModel* camera = nullptr);
  // The response of the last find(), same grid as the values (Figure 5's graph).
  const cv::Mat1f& response() const { return response_; }

 private:
  InterestConfig config_;
  cv::Mat1f response_;
};

}  // namespace cleaning::vision
