#pragma once
// Which way to leave an island of furniture: among the chairs a fixed quarter turn right
// often faces the next chair. Of the sonar's directions from a quarter turn right round to
// behind (turning right, away from what was followed on the left), the most open one.
#include <vector>

namespace flo {

// How far to turn right (rad, in [pi/4, pi]) towards the longest sonar range there;
// `fallback` when no sonar direction lies in that sector. Directions are taken in the
// sonar's order and one must beat the best so far by `margin` (m): with Flo's ring (ahead,
// then counter-clockwise) ties go to the larger turn, back the way Flo came.
double turn_right_towards_open(const std::vector<double>& angles, const std::vector<double>& ranges,
                               double fallback, double margin = 0.05);

}  // namespace flo
