#pragma once
// A grid of carpet templates over the image (Figure 4a): every cell matches each stored
// carpet template in a small window around the cell's centre and keeps the best SAD.
// Values are mean absolute differences per template pixel, normalised for the light: the
// templates are scaled by the gain (the floor's brightness now / when the carpet was
// learnt, floor_brightness) and the SAD divided by it, so a global change of lighting
// leaves the values of bare carpet where they were.
#include <vector>

#include <opencv2/core.hpp>

#include "vision_server/matcher/engine.hpp"

namespace cleaning::vision {

struct CarpetGridConfig {
  int cols = 16;
  int rows = 12;
  int template_size = 16;
  int magnification = 1;  // both axes
  int search_radius = 2;  // +- positions around each cell's centre
  int carpet_templates = 4;
};

// Cell (c, r) has its centre at (x0 + c*dx, y0 + r*dy) in image pixels.
struct GridGeometry {
  int cols = 0, rows = 0;
  double x0 = 0, y0 = 0, dx = 1, dy = 1;
  cv::Point2d centre(double c, double r) const { return {x0 + c * dx, y0 + r * dy}; }
};

class CarpetGrid {
 public:
  // Throws pal::Error on a config that does not fit the image.
  CarpetGrid(const CarpetGridConfig& config, int image_width, int image_height, Isa isa = best_isa());

  // Captures config.carpet_templates templates from a frame of bare carpet, spread along
  // the lower middle of the image (the floor nearest the robot).
  void learn_carpet(const GrayView& bare);
  void set_carpet(const std::vector<Template>& templates, double reference_brightness);
  const std::vector<Template>& carpet() const { return carpet_; }
  double reference_brightness() const { return reference_brightness_; }

  // rows x cols of values (lower is more carpet-like). Throws pal::Error if the frame's
  // size is not the configured one or no carpet was learnt.
  cv::Mat1f values(const GrayView& frame);
  double last_gain() const { return gain_; }
  double last_floor_brightness() const { return floor_; }  // of the last frame (floor_brightness)

  const CarpetGridConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return geometry_; }
  int image_width() const { return w_; }
  int image_height() const { return h_; }

 private:
  void load_templates(double gain);

  CarpetGridConfig config_;
  int w_, h_;
  GridGeometry geometry_;
  TemplateMatcher matcher_;
  std::vector<Template> carpet_;
  double reference_brightness_ = 0;
  double gain_ = 1.0;         // of the templates now in the matcher
  double floor_ = 0;          // the last frame's floor_brightness
  std::vector<int> ids_;      // cell-major: cell * carpet + k
};

double mean_brightness(const GrayView& frame);
// The light on the floor just ahead: the median grey of the image's lower middle (from 2/3
// of its height down, from 1/4 to 3/4 of its width), where the carpet templates are cut.
// The frame's mean followed what was in view: with a pale wall filling the top half under
// lights dimmed to 0.6 it gave a gain of 0.79, the templates were too bright for the carpet,
// and bare carpet near the robot read 2-3 (occupied) and hid a pile in plain view.
double floor_brightness(const GrayView& frame);

}  // namespace cleaning::vision
