#pragma once
// Search windows are rectangles of candidate template positions (the top-left pixel of
// the template's footprint), as in vision_template_t: win_w x win_h positions.
#include <algorithm>

namespace cleaning::vision {

struct Window {
  int x = 0;
  int y = 0;
  int width = 0;   // number of positions in x
  int height = 0;  // number of positions in y

  // Positions cx-rx .. cx+rx by cy-ry .. cy+ry: the MEP's +-r search.
  static Window around(int cx, int cy, int rx, int ry) { return {cx - rx, cy - ry, 2 * rx + 1, 2 * ry + 1}; }

  bool empty() const { return width <= 0 || height <= 0; }
  int count() const { return empty() ? 0 : width * height; }
  bool contains(int px, int py) const { return px >= x && px < x + width && py >= y && py < y + height; }
  // The centre position (for even sizes the one left/above the middle).
  int centre_x() const { return x + (width - 1) / 2; }
  int centre_y() const { return y + (height - 1) / 2; }
  // The same window moved so that (px, py) is its centre.
  Window centred_on(int px, int py) const { return {px - (width - 1) / 2, py - (height - 1) / 2, width, height}; }

  friend bool operator==(const Window&, const Window&) = default;
};

inline Window intersect(const Window& a, const Window& b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.width, b.x + b.width), y1 = std::min(a.y + a.height, b.y + b.height);
  if (x1 <= x0 || y1 <= y0) return {x0, y0, 0, 0};
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace cleaning::vision
