#pragma once
// A texture test for free space. Matching carpet templates (the paper's test) calls a
// cell free when its SAD against the carpet is low; but a flat surface of about the
// carpet's mean brightness (a grey wall, a cabinet, a robot's side) scores lower still,
// since the carpet's own texture costs more than its absence. So a cell is free only if
// it is also textured: the mean absolute deviation of its pixels from their mean (the SAD
// against a flat template of the patch's own grey) is at least min_texture at the
// calibration's brightness.
#include <opencv2/core.hpp>

#include "vision_server/matcher/image.hpp"
#include "vision_server/sensing/carpet_grid.hpp"

namespace cleaning::vision {

// rows x cols: the mean absolute deviation (grey levels) of the size x size patch at each cell's centre.
cv::Mat1f cell_texture(const GrayView& frame, const GridGeometry& g, int size = 16);

}  // namespace cleaning::vision
