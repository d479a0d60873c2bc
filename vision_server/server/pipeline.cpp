#include "vision_server/server/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "pal/core/error.hpp"
#include "pal/core/params.hpp"
#include "vision_server/server/texture.hpp"

namespace cleaning::vision {
namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::kTemplates: return "templates";
    case Stage::kFreeSpace: return "free_space";
    case Stage::kLitter: return "litter";
    case Stage::kFlo: return "flo";
    case Stage::kTotal: return "frame";
    case Stage::kCount: break;
  }
  return "?";
}

void StageTime::add(double ms) {
  last_ms = ms;
  max_ms = std::max(max_ms, ms);
  ++runs;
  // A running mean over about the last 100 frames.
  const double a = runs < 100 ? 1.0 / static_cast<double>(runs) : 0.01;
  mean_ms += a * (ms - mean_ms);
}

PipelineConfig PipelineConfig::from_params(pal::Params& p) {
  PipelineConfig c;
  c.calibration = p.get<std::string>("free_space.calibration", "");
  if (p.has("free_space.threshold")) c.threshold = p.get<double>("free_space.threshold", 0.0);
  c.min_texture = p.get<double>("free_space.min_texture", c.min_texture);
  if (c.min_texture < 0) throw pal::Error("{}: key 'free_space.min_texture': must be >= 0, got {}", p.where("free_space.min_texture"), c.min_texture);
  c.noise_texture = p.get<double>("free_space.noise_texture", c.noise_texture);
  if (c.noise_texture < 0)
    throw pal::Error("{}: key 'free_space.noise_texture': must be >= 0, got {}", p.where("free_space.noise_texture"), c.noise_texture);
  const int max_t = p.get<int>("max_templates", 20000);
  if (max_t < 1) throw pal::Error("{}: key 'max_templates': must be >= 1, got {}", p.where("max_templates"), max_t);
  c.max_templates = static_cast<std::size_t>(max_t);
  const std::string isa = p.get<std::string>("isa", "best");
  try {
    c.isa = isa == "best" ? best_isa() : isa_from_name(isa);
    if (!isa_supported(c.isa)) throw pal::Error("this CPU does not support {}", isa);
  } catch (const pal::Error& e) {
    throw pal::Error("{}: key 'isa': {} (best, scalar, sse2 or avx2)", p.where("isa"), e.what());
  }
  auto& in = c.litter.interest;
  in.sigma_cells = p.get<double>("litter.sigma_cells", in.sigma_cells);
  in.min_strength = p.get<double>("litter.min_strength", in.min_strength);
  in.max_radius_cells = p.get<int>("litter.max_radius_cells", in.max_radius_cells);
  in.min_intensity = p.get<double>("litter.min_intensity", in.min_intensity);
  in.max_intensity = p.get<double>("litter.max_intensity", in.max_intensity);
  c.litter.pale_ratio = p.get<double>("litter.pale_ratio", c.litter.pale_ratio);
  in.crossing_fraction = p.get<double>("litter.crossing_fraction", in.crossing_fraction);
  c.litter.min_carpet_around = p.get<double>("litter.min_carpet_around", c.litter.min_carpet_around);
  if (c.litter.min_carpet_around < 0 || c.litter.min_carpet_around > 1)
    throw pal::Error("{}: key 'litter.min_carpet_around': must be in [0, 1], got {}", p.where("litter.min_carpet_around"),
                     c.litter.min_carpet_around);
  if (in.crossing_fraction < 0 || in.crossing_fraction >= 1)
    throw pal::Error("{}: key 'litter.crossing_fraction': must be in [0, 1), got {}", p.where("litter.crossing_fraction"),
                     in.crossing_fraction);
  in.min_pale_pixels = p.get<int>("litter.min_pale_pixels", in.min_pale_pixels);
  c.litter.dark_ratio = p.get<double>("litter.dark_ratio", c.litter.dark_ratio);
  in.max_dark_pixels = p.get<int>("litter.max_dark_pixels", in.max_dark_pixels);
  if (c.litter.dark_ratio < 0 || c.litter.dark_ratio >= 1)
    throw pal::Error("{}: key 'litter.dark_ratio': must be in [0, 1), got {}", p.where("litter.dark_ratio"), c.litter.dark_ratio);
  if (in.max_dark_pixels < 0)
    throw pal::Error("{}: key 'litter.max_dark_pixels': must be >= 0, got {}", p.where("litter.max_dark_pixels"), in.max_dark_pixels);
  if (c.litter.pale_ratio < 0)
    throw pal::Error("{}: key 'litter.pale_ratio': must be >= 0, got {}", p.where("litter.pale_ratio"), c.litter.pale_ratio);
  if (in.min_pale_pixels < 1)
    throw pal::Error("{}: key 'litter.min_pale_pixels': must be >= 1, got {}", p.where("litter.min_pale_pixels"), in.min_pale_pixels);
  c.litter.max_range_m = p.get<double>("litter.max_range_m", c.litter.max_range_m);
  c.litter.max_candidates = p.get<int>("litter.max_candidates", c.litter.max_candidates);
  c.litter.flat_neutral = p.get<bool>("litter.flat_neutral", c.litter.flat_neutral);
  if (c.litter.max_candidates < 1 || c.litter.max_candidates > 100)
    throw pal::Error("{}: key 'litter.max_candidates': must be 1..100, got {}", p.where("litter.max_candidates"), c.litter.max_candidates);
  InterestOperator check(in);  // throws on a bad combination
  c.marker = TopMarker::from_params(p, "flo.marker");
  auto& n = c.flo.network;
  n.template_size = p.get<int>("flo.template_size", n.template_size);
  n.search_radius = p.get<int>("flo.search_radius", n.search_radius);
  n.max_search_radius = p.get<int>("flo.max_search_radius", n.max_search_radius);
  n.initial_velocity_px = p.get<double>("flo.initial_velocity_px", n.initial_velocity_px);
  n.patch_m = p.get<double>("flo.patch_m", n.patch_m);
  n.gate_sigmas = p.get<double>("flo.gate_sigmas", n.gate_sigmas);
  n.max_sad_per_pixel = p.get<double>("flo.max_sad_per_pixel", n.max_sad_per_pixel);
  n.confident_px = p.get<double>("flo.confident_px", n.confident_px);
  c.flo.lost_after_frames = p.get<int>("flo.lost_after_frames", c.flo.lost_after_frames);
  c.flo.max_rms_px = p.get<double>("flo.max_rms_px", c.flo.max_rms_px);
  c.flo.finder.max_guess_distance_m = p.get<double>("flo.max_guess_distance_m", c.flo.finder.max_guess_distance_m);
  c.flo.finder.body_max_std = p.get<double>("flo.body_max_std", c.flo.finder.body_max_std);
  c.flo.finder.pattern_max_range_m = p.get<double>("flo.pattern_max_range_m", c.flo.finder.pattern_max_range_m);
  c.flo.pattern_check_frames = p.get<int>("flo.pattern_check_frames", c.flo.pattern_check_frames);
  c.find_flo_anywhere = p.get<bool>("flo.find_anywhere", c.find_flo_anywhere);
  TemplateNetwork check_net(std::vector<Eigen::Vector2d>(10, Eigen::Vector2d::Zero()), n);  // throws on a bad network config
  return c;
}

Pipeline::Pipeline(const PipelineConfig& config) : config_(config), templates_(config.max_templates, config.isa) {
  if (!config_.calibration.empty()) {
    free_space_ = std::make_unique<FreeSpaceDetector>(FreeSpaceCalibration::load(config_.calibration), config_.isa);
    if (config_.threshold) free_space_->set_threshold(*config_.threshold);
  }
}

Pipeline::Pipeline(const PipelineConfig& config, const FreeSpaceCalibration& cal)
    : config_(config), templates_(config.max_templates, config.isa) {
  free_space_ = std::make_unique<FreeSpaceDetector>(cal, config_.isa);
  if (config_.threshold) free_space_->set_threshold(*config_.threshold);
}

void Pipeline::set_camera(const CameraModel& camera) {
  camera.validate("camera model");
  const bool changed = !camera_ || camera.fx != camera_->fx || camera.fy != camera_->fy || camera.cx != camera_->cx ||
                       camera.cy != camera_->cy || camera.k1 != camera_->k1 || camera.k2 != camera_->k2 ||
                       camera.height_m != camera_->height_m || camera.tilt_rad != camera_->tilt_rad ||
                       camera.forward_m != camera_->forward_m || camera.width != camera_->width || camera.height != camera_->height;
  if (!changed) return;
  camera_ = camera;
  if (flo_) {  // a new model: start again from the last request
    if (flo_->state() != TrackState::kOff && !pending_track_) pending_track_ = last_track_;
    flo_.reset();
  }
}

RequestOutcome Pipeline::on_template(const vision_template_t& req) {
  return templates_.handle(req, current_.empty() ? nullptr : &current_);
}

RequestOutcome Pipeline::on_track(const vision_track_t& req) {
  ++track_requests_;
  if (!req.on) {
    pending_track_.reset();
    last_track_.reset();
    if (flo_) flo_->stop();
    return {};
  }
  const bool anywhere = std::isnan(req.x) && std::isnan(req.y) && std::isnan(req.heading);
  if (!anywhere && !(std::isfinite(req.x) && std::isfinite(req.y) && std::isfinite(req.heading))) {
    ++bad_track_;
    return {RequestError::kBadWindow,
            fmt::format("client '{}': track request with pose ({}, {}, {}): give a finite pose, or all three NaN to look anywhere",
                        req.client, req.x, req.y, req.heading)};
  }
  pending_track_ = last_track_ = req;  // applied at the next frame (the camera model may not be there yet)
  return {};
}

FrameOutput Pipeline::on_frame(const image_t& img) {
  FrameOutput out;
  const double t0 = now_ms();
  if (img.width <= 0 || img.height <= 0 || img.size != static_cast<int32_t>(img.width) * img.height ||
      static_cast<int64_t>(img.data.size()) != static_cast<int64_t>(img.size)) {
    ++rejected_;
    out.error = fmt::format("frame {}: {}x{} with size {} and {} bytes of data: inconsistent", img.frame, img.width, img.height,
                            img.size, img.data.size());
    return out;
  }
  if (last_frame_number_ >= 0 && img.frame > last_frame_number_ + 1) dropped_ += img.frame - last_frame_number_ - 1;
  last_frame_number_ = img.frame;
  ++frames_;
  out.accepted = true;
  frame_copy_.assign(img.data.begin(), img.data.end());
  current_ = GrayView{frame_copy_.data(), img.width, img.height, img.width};

  double t = now_ms();
  out.results = templates_.match(current_, img.utime, img.frame);
  times_[static_cast<std::size_t>(Stage::kTemplates)].add(now_ms() - t);

  stage_free_space_and_litter(current_, img, out);
  // The marker's light from the whole frame, not the floor ahead: when Flo is near, its body
  // fills the floor band (at 0.75 m that gain lost Flo in three frames of four).
  const double gain =
      free_space_ ? std::max(mean_brightness(current_), 1.0) / free_space_->calibration().frame_brightness : 1.0;
  stage_flo(current_, img, gain, out);
  times_[static_cast<std::size_t>(Stage::kTotal)].add(now_ms() - t0);
  return out;
}

// Flat cells (a wall, a cabinet's face: too little texture to be carpet) are no litter, but
// their values (low: a flat patch matches the carpet's templates in its own way) made the
// interest operator's response positive over the rows below them, so that a pile within a
// few cells of the horizon or of furniture never closed its zero crossing (no pile seen
// beyond 2.2 m, nor a pile by a wall from further off). For the interest operator they
// take the median value of the textured cells, as if carpet; so does the cell under each
// (a wall's base, half wall and half carpet: its high values, a row across the image, kept
// a pile 0.62 m from the wall from being isolated: facing it at 1.5-2 m, 6 of 36 views found
// it, 22 with the base neutral, LitterAccuracy.PilesByAWallSeenUnderDimmedLights).
namespace {
cv::Mat1f neutral_flat_cells(const cv::Mat1f& values, const cv::Mat1b& flat) {
  std::vector<float> textured;
  for (int r = 0; r < values.rows; ++r)
    for (int c = 0; c < values.cols; ++c)
      if (!flat(r, c)) textured.push_back(values(r, c));
  if (textured.empty() || textured.size() == values.total()) return values;
  std::nth_element(textured.begin(), textured.begin() + static_cast<std::ptrdiff_t>(textured.size() / 2), textured.end());
  const float median = textured[textured.size() / 2];
  cv::Mat1f out = values.clone();
  for (int r = 0; r < values.rows; ++r)
    for (int c = 0; c < values.cols; ++c)
      if (flat(r, c) || (r > 0 && flat(r - 1, c))) out(r, c) = median;
  return out;
}

// Litter lies on the carpet: of the cells two and three cells away from an object in the
// eight directions (inside the grid), the fraction that is free floor. Flo's marker, pale on
// top of its body, was taken for a pile 2 m off: its flat sides count as carpet for the
// interest operator (flat_neutral), but they are no free floor.
double carpet_around(const cv::Mat1b& free, const GridGeometry& g, const Eigen::Vector2d& px) {
  const int c0 = static_cast<int>(std::lround((px.x() - g.x0) / g.dx)), r0 = static_cast<int>(std::lround((px.y() - g.y0) / g.dy));
  int cells = 0, carpet = 0;
  for (const auto& d : kEightDirections)
    for (int k = 2; k <= 3; ++k) {
      const int r = r0 + k * d[1], c = c0 + k * d[0];
      if (r < 0 || r >= free.rows || c < 0 || c >= free.cols) continue;
      ++cells;
      carpet += free(r, c) != 0;
    }
  return cells ? static_cast<double>(carpet) / cells : 0.0;
}
}  // namespace

void Pipeline::stage_free_space_and_litter(const GrayView& g, const image_t& img, FrameOutput& out) {
  if (!free_space_) return;
  const FreeSpaceCalibration& cal = free_space_->calibration();
  if (g.width != cal.image_width || g.height != cal.image_height) {
    out.error = fmt::format("frame {} is {}x{} but the free-space calibration is for {}x{}: no free space or litter", img.frame,
                            g.width, g.height, cal.image_width, cal.image_height);
    return;
  }
  double t = now_ms();
  FreeSpaceResult fs = free_space_->detect(g);
  cv::Mat1b flat = cv::Mat1b::zeros(fs.value.rows, fs.value.cols);
  if (config_.min_texture > 0) {
    // The carpet's texture follows the light, the camera's noise on a flat face does not.
    const double least = std::max(config_.min_texture * fs.gain, config_.noise_texture);
    const cv::Mat1f tex = cell_texture(g, free_space_->grid().geometry(), cal.grid.template_size);
    for (int r = 0; r < tex.rows; ++r)
      for (int c = 0; c < tex.cols; ++c)
        if (tex(r, c) < least) fs.free(r, c) = 0, flat(r, c) = 1;
  }
  free_space_t m;
  m.utime = img.utime;
  m.frame = img.frame;
  m.rows = static_cast<int16_t>(fs.value.rows);
  m.cols = static_cast<int16_t>(fs.value.cols);
  m.n = m.rows * m.cols;
  m.threshold = static_cast<float>(fs.threshold);
  for (int r = 0; r < fs.value.rows; ++r)
    for (int c = 0; c < fs.value.cols; ++c) {
      m.value.push_back(fs.value(r, c));
      m.is_free.push_back(fs.free(r, c) != 0);
    }
  out.free_space = std::move(m);
  times_[static_cast<std::size_t>(Stage::kFreeSpace)].add(now_ms() - t);

  t = now_ms();
  // "About the right colouring" at this frame's light: the intensity range follows the gain.
  InterestConfig ic = config_.litter.interest;
  ic.min_intensity *= fs.gain;
  ic.max_intensity = std::min(255.0, ic.max_intensity * fs.gain);
  // Litter's colours against this frame's carpet.
  ic.pale_level = config_.litter.pale_ratio * fs.floor_brightness;
  ic.dark_level = config_.litter.dark_ratio * fs.floor_brightness;
  InterestOperator op(ic);
  const auto points = op.find(config_.litter.flat_neutral ? neutral_flat_cells(fs.value, flat) : fs.value,
                              free_space_->grid().geometry(), g, camera_ ? &*camera_ : nullptr);
  litter_seen_t l;
  l.utime = img.utime;
  l.frame = img.frame;
  l.n = 0;
  const GridGeometry& geo = free_space_->grid().geometry();
  for (const InterestPoint& p : points) {
    if (l.n >= config_.litter.max_candidates) break;
    if (carpet_around(fs.free, geo, p.pixel) < config_.litter.min_carpet_around) continue;
    if (camera_ && (!p.floor || p.floor->norm() > config_.litter.max_range_m)) continue;
    l.u.push_back(static_cast<float>(p.pixel.x()));
    l.v.push_back(static_cast<float>(p.pixel.y()));
    l.floor_x.push_back(p.floor ? static_cast<float>(p.floor->x()) : NAN);
    l.floor_y.push_back(p.floor ? static_cast<float>(p.floor->y()) : NAN);
    l.strength.push_back(static_cast<float>(p.strength));
    ++l.n;
  }
  out.litter = std::move(l);
  times_[static_cast<std::size_t>(Stage::kLitter)].add(now_ms() - t);
}

void Pipeline::stage_flo(const GrayView& g, const image_t& img, double gain, FrameOutput& out) {
  if (!camera_) return;
  if (camera_->width != g.width || camera_->height != g.height) return;
  if (!flo_ && (pending_track_ || config_.find_flo_anywhere)) flo_ = std::make_unique<FloTrack>(*camera_, config_.marker, config_.flo, config_.isa);
  if (!flo_) return;
  if (pending_track_) {
    const vision_track_t& r = *pending_track_;
    if (std::isnan(r.x)) flo_->start_anywhere();
    else flo_->start({r.x, r.y, r.heading});
    pending_track_.reset();
  }
  if (flo_->state() == TrackState::kOff) {
    if (!config_.find_flo_anywhere) return;
    flo_->start_anywhere();
  }
  const double t = now_ms();
  const FloEstimate e = flo_->update(g, gain);
  flo_pose_t m{};
  m.utime = img.utime;
  m.frame = img.frame;
  m.visible = e.visible;
  m.n_tracked = static_cast<int8_t>(e.n_tracked);
  m.x = e.pose.x;
  m.y = e.pose.y;
  m.heading = e.pose.heading;
  m.heading_checked = e.heading_checked;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.cov[i * 3 + j] = e.cov(i, j);
  for (int i = 0; i < TopMarker::kPoints; ++i) {
    m.u[i] = static_cast<float>(e.points[static_cast<std::size_t>(i)].x());
    m.v[i] = static_cast<float>(e.points[static_cast<std::size_t>(i)].y());
  }
  out.flo = m;
  times_[static_cast<std::size_t>(Stage::kFlo)].add(now_ms() - t);
}

}  // namespace cleaning::vision
