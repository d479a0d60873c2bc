#include "robots/flo/open_side.hpp"

#include <cmath>

namespace flo {

double turn_right_towards_open(const std::vector<double>& angles, const std::vector<double>& ranges,
                               double fallback, double margin) {
  double best = fallback, best_range = -1;
  for (std::size_t i = 0; i < angles.size() && i < ranges.size(); ++i) {
    double turn = -std::remainder(angles[i], 2 * M_PI);  // sonar angles are to the left
    if (turn < 0) turn += 2 * M_PI;
    if (turn < M_PI / 4 - 0.01 || turn > M_PI + 0.01) continue;
    if (ranges[i] > best_range + margin) best_range = ranges[i], best = turn;
  }
  return best;
}

}  // namespace flo
