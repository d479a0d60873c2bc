#pragma once
// The MEP's client interface: clients load templates from patches of the current frame,
// set or move their search windows, remove them, and get every frame's results. Ids are
// the client's own (two clients may both use id 1); the engine's ids stay inside. A bad
// request is refused with a message naming the client, the id and what is wrong, and
// counted by kind; it never throws.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cleaning/vision_results_t.hpp"
#include "cleaning/vision_template_t.hpp"
#include "vision_server/matcher/engine.hpp"

namespace cleaning::vision {

enum class RequestError {
  kNone = 0,
  kUnknownOp,
  kNoClient,       // empty client name
  kBadId,          // negative id
  kIdNotFound,     // move/remove of an id the client has not loaded
  kBadSize,        // not 8 or 16
  kBadMag,         // outside 1..4
  kOutside,        // the template's footprint is (partly) outside the frame
  kBadWindow,      // a window with no positions
  kNoFrame,        // load before the first frame
  kTooMany,        // over the template limit
  kCount
};
const char* request_error_name(RequestError e);

struct RequestOutcome {
  RequestError error = RequestError::kNone;
  std::string message;  // empty when ok
  bool ok() const { return error == RequestError::kNone; }
};

class TemplateService {
 public:
  explicit TemplateService(std::size_t max_templates = 20000, Isa isa = best_isa());

  // `frame` is the current frame (for loads); nullptr before the first one.
  RequestOutcome handle(const vision_template_t& req, const GrayView* frame);
  // Matches every template and returns one message per client that has templates (ids
  // ascending). A result whose clipped window is empty has sad -1 and the window's corner.
  std::vector<vision_results_t> match(const GrayView& frame, int64_t utime, int64_t frame_number);

  std::size_t size() const { return engine_.size(); }
  std::size_t clients() const;
  int64_t errors(RequestError e) const { return errors_[static_cast<std::size_t>(e)]; }
  int64_t total_errors() const;
  int64_t requests() const { return requests_; }
  const TemplateMatcher& engine() const { return engine_; }
  // The engine id of a client's template (nullopt if none).
  std::optional<int> engine_id(const std::string& client, int id) const;

 private:
  RequestOutcome fail(RequestError e, std::string message);
  RequestOutcome load(const vision_template_t& req, const GrayView* frame);
  RequestOutcome move(const vision_template_t& req);
  RequestOutcome remove(const vision_template_t& req);

  std::size_t max_;
  TemplateMatcher engine_;
  std::map<std::pair<std::string, int>, int> ids_;  // (client, client id) -> engine id
  std::array<int64_t, static_cast<std::size_t>(RequestError::kCount)> errors_{};
  int64_t requests_ = 0;
};

}  // namespace cleaning::vision
