#include "vision_server/server/template_service.hpp"

#include <fmt/format.h>

namespace cleaning::vision {

const char* request_error_name(RequestError e) {
  switch (e) {
    case RequestError::kNone: return "none";
    case RequestError::kUnknownOp: return "unknown_op";
    case RequestError::kNoClient: return "no_client";
    case RequestError::kBadId: return "bad_id";
    case RequestError::kIdNotFound: return "id_not_found";
    case RequestError::kBadSize: return "bad_size";
    case RequestError::kBadMag: return "bad_mag";
    case RequestError::kOutside: return "outside";
    case RequestError::kBadWindow: return "bad_window";
    case RequestError::kNoFrame: return "no_frame";
    case RequestError::kTooMany: return "too_many";
    case RequestError::kCount: break;
  }
  return "?";
}

TemplateService::TemplateService(std::size_t max_templates, Isa isa) : max_(max_templates), engine_(isa) {}

std::size_t TemplateService::clients() const {
  std::size_t n = 0;
  const std::string* last = nullptr;
  for (const auto& [key, id] : ids_)
    if (!last || *last != key.first) ++n, last = &key.first;
  return n;
}

int64_t TemplateService::total_errors() const {
  int64_t n = 0;
  for (std::size_t i = 1; i < errors_.size(); ++i) n += errors_[i];
  return n;
}

std::optional<int> TemplateService::engine_id(const std::string& client, int id) const {
  auto it = ids_.find({client, id});
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

RequestOutcome TemplateService::fail(RequestError e, std::string message) {
  ++errors_[static_cast<std::size_t>(e)];
  return {e, std::move(message)};
}

RequestOutcome TemplateService::handle(const vision_template_t& r, const GrayView* frame) {
  ++requests_;
  if (r.client.empty()) return fail(RequestError::kNoClient, fmt::format("template request (op {}, id {}): empty client name", r.op, r.id));
  if (r.id < 0) return fail(RequestError::kBadId, fmt::format("client '{}': template id {} is negative", r.client, r.id));
  switch (r.op) {
    case vision_template_t::OP_LOAD: return load(r, frame);
    case vision_template_t::OP_MOVE: return move(r);
    case vision_template_t::OP_REMOVE: return remove(r);
    default:
      return fail(RequestError::kUnknownOp,
                  fmt::format("client '{}' template {}: unknown op {} (1 load, 2 move window, 3 remove)", r.client, r.id, r.op));
  }
}

RequestOutcome TemplateService::load(const vision_template_t& r, const GrayView* frame) {
  const std::string who = fmt::format("client '{}' template {}", r.client, r.id);
  if (r.size != 8 && r.size != 16) return fail(RequestError::kBadSize, fmt::format("{}: size {} (must be 8 or 16)", who, r.size));
  if (r.mag_x < 1 || r.mag_x > 4 || r.mag_y < 1 || r.mag_y > 4)
    return fail(RequestError::kBadMag, fmt::format("{}: magnification {}x{} (each must be 1..4)", who, r.mag_x, r.mag_y));
  if (r.win_w <= 0 || r.win_h <= 0)
    return fail(RequestError::kBadWindow, fmt::format("{}: window {}x{} has no positions", who, r.win_w, r.win_h));
  if (!frame || frame->empty()) return fail(RequestError::kNoFrame, fmt::format("{}: load before the first camera frame", who));
  const int span_x = (r.size - 1) * r.mag_x + 1, span_y = (r.size - 1) * r.mag_y + 1;
  if (r.src_x < 0 || r.src_y < 0 || r.src_x + span_x > frame->width || r.src_y + span_y > frame->height)
    return fail(RequestError::kOutside,
                fmt::format("{}: a {}x{} patch magnified {}x{} at ({}, {}) covers ({}..{}, {}..{}), outside the {}x{} frame", who,
                            r.size, r.size, r.mag_x, r.mag_y, r.src_x, r.src_y, r.src_x, r.src_x + span_x - 1, r.src_y,
                            r.src_y + span_y - 1, frame->width, frame->height));
  const Template t = Template::capture(*frame, r.src_x, r.src_y, r.size, r.mag_x, r.mag_y);
  const Window w{r.win_x, r.win_y, r.win_w, r.win_h};
  auto it = ids_.find({r.client, r.id});
  if (it != ids_.end()) {  // reload: same id, new patch and window
    engine_.replace(it->second, t);
    engine_.set_window(it->second, w);
    engine_.set_tracking(it->second, r.track);
    return {};
  }
  if (engine_.size() >= max_) return fail(RequestError::kTooMany, fmt::format("{}: the server holds its limit of {} templates", who, max_));
  ids_[{r.client, r.id}] = engine_.add(t, w, r.track);
  return {};
}

RequestOutcome TemplateService::move(const vision_template_t& r) {
  auto it = ids_.find({r.client, r.id});
  if (it == ids_.end())
    return fail(RequestError::kIdNotFound, fmt::format("client '{}': move window of template {}, which it has not loaded", r.client, r.id));
  // A zero size keeps the window's size: the client only moves it.
  const Window& old = engine_.window(it->second);
  const Window w{r.win_x, r.win_y, r.win_w == 0 ? old.width : r.win_w, r.win_h == 0 ? old.height : r.win_h};
  if (w.width <= 0 || w.height <= 0)
    return fail(RequestError::kBadWindow, fmt::format("client '{}' template {}: window {}x{} has no positions", r.client, r.id, r.win_w, r.win_h));
  engine_.set_window(it->second, w);
  engine_.set_tracking(it->second, r.track);
  return {};
}

RequestOutcome TemplateService::remove(const vision_template_t& r) {
  auto it = ids_.find({r.client, r.id});
  if (it == ids_.end())
    return fail(RequestError::kIdNotFound, fmt::format("client '{}': remove template {}, which it has not loaded", r.client, r.id));
  engine_.remove(it->second);
  ids_.erase(it);
  return {};
}

std::vector<vision_results_t> TemplateService::match(const GrayView& frame, int64_t utime, int64_t frame_number) {
  std::vector<vision_results_t> out;
  if (ids_.empty()) return out;
  engine_.match(frame);
  for (const auto& [key, eid] : ids_) {
    if (out.empty() || out.back().client != key.first) {
      out.emplace_back();
      out.back().utime = utime;
      out.back().frame = frame_number;
      out.back().client = key.first;
      out.back().n = 0;
    }
    vision_results_t& m = out.back();
    const MatchResult& res = engine_.result(eid);
    m.id.push_back(key.second);
    m.x.push_back(static_cast<int16_t>(res.valid ? res.x : res.searched.x));
    m.y.push_back(static_cast<int16_t>(res.valid ? res.y : res.searched.y));
    m.sad.push_back(res.valid ? static_cast<int32_t>(res.sad) : -1);
    ++m.n;
  }
  return out;
}

}  // namespace cleaning::vision
