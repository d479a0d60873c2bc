#include "vision_server/matcher/engine.hpp"

#include "pal/core/error.hpp"

namespace cleaning::vision {

TemplateMatcher::TemplateMatcher(Isa isa) : kernels_(&kernels(isa)) {}

int TemplateMatcher::add(const Template& t, const Window& window, bool tracking) {
  int id;
  if (!free_.empty()) {
    id = free_.back();
    free_.pop_back();
  } else {
    id = static_cast<int>(slots_.size());
    slots_.emplace_back();
  }
  Slot& s = slots_[static_cast<std::size_t>(id)];
  s = Slot{};
  s.used = true;
  s.t = t;
  s.window = window;
  s.tracking = tracking;
  s.last.id = id;
  ++active_;
  return id;
}

TemplateMatcher::Slot& TemplateMatcher::slot(int id) {
  if (id < 0 || id >= static_cast<int>(slots_.size()) || !slots_[static_cast<std::size_t>(id)].used)
    throw pal::Error("template matcher: no template with id {}", id);
  return slots_[static_cast<std::size_t>(id)];
}
const TemplateMatcher::Slot& TemplateMatcher::slot(int id) const { return const_cast<TemplateMatcher*>(this)->slot(id); }

void TemplateMatcher::load(int id, const GrayView& image, int x, int y) {
  Slot& s = slot(id);
  s.t = Template::capture(image, x, y, s.t.size(), s.t.mag_x(), s.t.mag_y());
}
void TemplateMatcher::replace(int id, const Template& t) { slot(id).t = t; }
void TemplateMatcher::remove(int id) {
  slot(id).used = false;
  free_.push_back(id);
  --active_;
}
bool TemplateMatcher::contains(int id) const {
  return id >= 0 && id < static_cast<int>(slots_.size()) && slots_[static_cast<std::size_t>(id)].used;
}
void TemplateMatcher::set_window(int id, const Window& w) { slot(id).window = w; }
void TemplateMatcher::move_window(int id, int dx, int dy) {
  Window& w = slot(id).window;
  w.x += dx;
  w.y += dy;
}
void TemplateMatcher::set_tracking(int id, bool on) { slot(id).tracking = on; }
void TemplateMatcher::keep_surface(int id, bool on) { slot(id).keep_surface = on; }
const Template& TemplateMatcher::templ(int id) const { return slot(id).t; }
const Window& TemplateMatcher::window(int id) const { return slot(id).window; }
const MatchResult& TemplateMatcher::result(int id) const { return slot(id).last; }

const Surface& TemplateMatcher::surface(int id) const {
  const Slot& s = slot(id);
  if (!s.keep_surface) throw pal::Error("template matcher: template {} does not keep its surface (keep_surface)", id);
  return s.surface;
}

MatchResult TemplateMatcher::match_one(const KernelSet& k, const PlaneSet& planes, int frame_w, int frame_h,
                                       const Template& t, const Window& window, std::vector<std::uint16_t>& scratch) {
  MatchResult r;
  r.searched = intersect(window, t.valid_positions(frame_w, frame_h));
  if (r.searched.empty()) {
    r.searched.width = r.searched.height = 0;
    return r;
  }
  const Window& c = r.searched;
  scratch.resize(static_cast<std::size_t>(c.count()));
  const int mx = t.mag_x();
  // Positions c.x + q, c.x + q + mx, ... lie in one plane as consecutive columns.
  for (int q = 0; q < mx && q < c.width; ++q) {
    BlockArgs a;
    a.tmpl = t.pixels();
    a.size = t.size();
    a.img = planes.at(mx, c.x + q, c.y);
    a.stride = planes.stride(mx);
    a.row_step = t.mag_y();
    a.nx = (c.width - q + mx - 1) / mx;
    a.ny = c.height;
    a.out = scratch.data() + q;
    a.out_stride = c.width;
    a.out_xstep = mx;
    k.block(a);
  }
  const int best = k.argmin(scratch.data(), c.count());
  r.valid = true;
  r.x = c.x + best % c.width;
  r.y = c.y + best / c.width;
  r.sad = scratch[static_cast<std::size_t>(best)];
  return r;
}

const std::vector<MatchResult>& TemplateMatcher::match(const GrayView& frame) {
  if (frame.empty()) throw pal::Error("template matcher: empty frame");
  unsigned mags = 0;
  for (const Slot& s : slots_)
    if (s.used) mags |= 1u << (s.t.mag_x() - 1);
  planes_.build(frame, mags);
  results_.clear();
  for (std::size_t id = 0; id < slots_.size(); ++id) {
    Slot& s = slots_[id];
    if (!s.used) continue;
    s.last = match_one(*kernels_, planes_, frame.width, frame.height, s.t, s.window, scratch_);
    s.last.id = static_cast<int>(id);
    if (s.keep_surface) {
      s.surface.window = s.last.searched;
      s.surface.values.assign(scratch_.begin(), scratch_.begin() + s.last.searched.count());
    }
    if (s.tracking && s.last.valid) s.window = s.window.centred_on(s.last.x, s.last.y);
    results_.push_back(s.last);
  }
  return results_;
}

}  // namespace cleaning::vision
