#pragma once
// The MEP-style tracking engine: a set of templates, each with its own search window;
// match() scores every position of every window by SAD (lower is better) and takes the
// first minimum in raster order. A tracking template's window is re-centred on its
// result after each frame. Windows are clipped to the positions where the template
// lies wholly inside the frame; a window with no such position gives an invalid result.
#include <cstdint>
#include <vector>

#include "vision_server/matcher/image.hpp"
#include "vision_server/matcher/kernels.hpp"
#include "vision_server/matcher/planes.hpp"
#include "vision_server/matcher/template.hpp"
#include "vision_server/matcher/window.hpp"

namespace cleaning::vision {

struct MatchResult {
  int id = -1;
  bool valid = false;     // false: the clipped window was empty
  int x = 0, y = 0;       // best position (top-left of the footprint)
  std::uint32_t sad = 0;  // its SAD
  Window searched;        // the window after clipping
};

// The whole correlation surface of one template's (clipped) window.
struct Surface {
  Window window;
  std::vector<std::uint16_t> values;  // row-major, window.width per row
  std::uint16_t at(int x, int y) const {
    return values[static_cast<std::size_t>((y - window.y) * window.width + (x - window.x))];
  }
};

class TemplateMatcher {
 public:
  explicit TemplateMatcher(Isa isa = best_isa());

  Isa isa() const { return kernels_->isa; }

  // Returns the new template's id (ids are reused after remove()).
  int add(const Template& t, const Window& window, bool tracking = false);
  // Re-captures template id from an image patch at (x, y), keeping its size and magnification.
  void load(int id, const GrayView& image, int x, int y);
  void replace(int id, const Template& t);
  void remove(int id);
  bool contains(int id) const;
  std::size_t size() const { return active_; }

  void set_window(int id, const Window& w);
  void move_window(int id, int dx, int dy);
  void set_tracking(int id, bool on);
  // Keep the full correlation surface of this template's window after each match().
  void keep_surface(int id, bool on);

  const Template& templ(int id) const;
  const Window& window(int id) const;

  // Matches every template in the frame; results in ascending id order.
  const std::vector<MatchResult>& match(const GrayView& frame);
  const MatchResult& result(int id) const;
  // Throws pal::Error unless keep_surface(id, true) was set before the last match().
  const Surface& surface(int id) const;

  // One template in one window, no state: the same computation as match().
  static MatchResult match_one(const KernelSet& k, const PlaneSet& planes, int frame_w, int frame_h,
                               const Template& t, const Window& window, std::vector<std::uint16_t>& scratch);

 private:
  struct Slot {
    bool used = false;
    Template t;
    Window window;
    bool tracking = false;
    bool keep_surface = false;
    Surface surface;
    MatchResult last;
  };
  Slot& slot(int id);
  const Slot& slot(int id) const;

  const KernelSet* kernels_;
  std::vector<Slot> slots_;
  std::vector<int> free_;
  std::size_t active_ = 0;
  PlaneSet planes_;
  std::vector<std::uint16_t> scratch_;
  std::vector<MatchResult> results_;
};

}  // namespace cleaning::vision
