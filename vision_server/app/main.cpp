// `vision_server`: the MEP-style tracking vision server (paper section 2.2). Frames from
// CAMERA_<ROBOT> go through the pipeline in the message callback, so in lockstep a frame
// the sim sent before a tick is processed, and its results published, before that tick
// is acknowledged (LCM delivers the frame first; the tick's callback comes after).
//   vision_server                          serve clients (config/vision_server.yaml)
//   vision_server --calibrate OUT.yaml     collect bare-carpet frames, fit the lens
//                                          polynomial, write OUT.yaml, exit
#include <cctype>
#include <filesystem>
#include <memory>

#include <spdlog/spdlog.h>

#include "cleaning/camera_model_t.hpp"
#include "cleaning/image_t.hpp"
#include "cleaning/vision_template_t.hpp"
#include "cleaning/vision_track_t.hpp"
#include "pal/unit/unit.hpp"
#include "vision_server/server/calibrator.hpp"
#include "vision_server/server/pipeline.hpp"

namespace {

using namespace cleaning;
using namespace cleaning::vision;

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// A relative path in the config is relative to the config file's folder.
std::string resolve(const pal::Params& p, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  const std::filesystem::path src(p.source());
  const std::filesystem::path base = std::filesystem::exists(src) ? src.parent_path() : std::filesystem::path(pal::config_dir());
  return (base / path).string();
}

CameraModel from_msg(const camera_model_t& m) {
  CameraModel c;
  c.width = m.width;
  c.height = m.height;
  c.fx = m.fx, c.fy = m.fy, c.cx = m.cx, c.cy = m.cy, c.k1 = m.k1, c.k2 = m.k2;
  c.height_m = m.height_m;
  c.tilt_rad = m.tilt_rad;
  c.forward_m = m.forward_m;
  return c;
}

CalibratorConfig calibrator_config(pal::Params& p) {
  CalibratorConfig c;
  c.grid.cols = p.get<int>("calibration.cols", c.grid.cols);
  c.grid.rows = p.get<int>("calibration.rows", c.grid.rows);
  c.grid.template_size = p.get<int>("calibration.template_size", c.grid.template_size);
  c.grid.magnification = p.get<int>("calibration.magnification", c.grid.magnification);
  c.grid.search_radius = p.get<int>("calibration.search_radius", c.grid.search_radius);
  c.grid.carpet_templates = p.get<int>("calibration.carpet_templates", c.grid.carpet_templates);
  c.frames = p.get<int>("calibration.frames", c.frames);
  c.every = p.get<int>("calibration.every", c.every);
  c.degree = p.get<int>("calibration.degree", c.degree);
  c.sigmas = p.get<double>("calibration.sigmas", c.sigmas);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  pal::UnitMain m("vision_server", "vision_server: the MEP-style tracking vision server");
  std::string calibrate_out;
  m.app().add_option("--calibrate", calibrate_out,
                     "calibration mode: collect frames of bare carpet, fit the lens polynomial, write this YAML and exit");

  std::unique_ptr<Pipeline> pipeline;
  std::unique_ptr<Calibrator> calibrator;
  int64_t free_space_msgs = 0, litter_msgs = 0, flo_msgs = 0, flo_visible = 0, camera_models = 0, bad_models = 0;
  int64_t last_error_frame = -1;
  std::vector<FrameOutput> deferred;                        // lockstep: for the next tick
  std::function<void(const FrameOutput&)> publish_output;   // outlives the setup

  return m.run(argc, argv, [&](pal::Unit& u) {
    auto& p = u.params();
    const std::string robot = p.get<std::string>("robot", "joh");
    const std::string R = upper(robot);
    PipelineConfig cfg = PipelineConfig::from_params(p);
    const CalibratorConfig cal_cfg = calibrator_config(p);
    const bool calibrating = !calibrate_out.empty();
    cfg.calibration = calibrating ? "" : resolve(p, cfg.calibration);
    pipeline = std::make_unique<Pipeline>(cfg);
    if (calibrating)
      spdlog::info("calibration mode: {} frames of bare carpet (every {}.) from CAMERA_{}, lens polynomial of degree {}, to {}",
                   cal_cfg.frames, cal_cfg.every, R, cal_cfg.degree, calibrate_out);
    else if (pipeline->calibrated())
      spdlog::info("free space: calibration {} (threshold {:.3f})", cfg.calibration, pipeline->free_space()->calibration().threshold);
    else
      spdlog::warn("free space: no calibration (key free_space.calibration): no free space and no litter");

    auto& lcm = u.lcm();
    lcm.subscribe<camera_model_t>("CAMERA_MODEL_" + R, [&](const camera_model_t& msg, const std::string& ch, int64_t) {
      try {
        pipeline->set_camera(from_msg(msg));
        ++camera_models;
      } catch (const std::exception& e) {
        ++bad_models;
        spdlog::error("{}: {}", ch, e.what());
      }
    });
    lcm.subscribe<vision_template_t>("VISION_TEMPLATE", [&](const vision_template_t& r, const std::string&, int64_t) {
      const RequestOutcome o = pipeline->on_template(r);
      if (!o.ok()) spdlog::error("VISION_TEMPLATE refused ({}): {}", request_error_name(o.error), o.message);
    }, 1000);
    lcm.subscribe<vision_track_t>("VISION_TRACK", [&](const vision_track_t& r, const std::string&, int64_t) {
      const RequestOutcome o = pipeline->on_track(r);
      if (!o.ok()) spdlog::error("VISION_TRACK refused: {}", o.message);
      else spdlog::info("VISION_TRACK from '{}': {}", r.client,
                        r.on ? fmt::format("track Flo from ({:.2f}, {:.2f}, {:.2f} rad)", r.x, r.y, r.heading) : "stop");
    }, 100);
    // (Everything local to this function is captured by value: the callbacks outlive it.)
    // A small queue: when processing falls behind, LCM drops the oldest frames (counted
    // as dropped from the gaps in the frame numbers) rather than lagging ever more.
    publish_output = [&](const FrameOutput& out) {
      auto& bus = u.lcm();
      for (const auto& r : out.results) bus.publish("VISION_RESULTS_" + upper(r.client), r);
      if (out.free_space) bus.publish("VISION_FREE_SPACE", *out.free_space), ++free_space_msgs;
      if (out.litter) bus.publish("VISION_LITTER", *out.litter), ++litter_msgs;
      if (out.flo) {
        bus.publish("VISION_FLO", *out.flo);
        ++flo_msgs;
        flo_visible += out.flo->visible;
      }
    };
    lcm.subscribe<image_t>("CAMERA_" + R, [&, unit = &u, calibrating, cal_cfg, isa = cfg.isa](const image_t& img, const std::string& ch, int64_t) {
      if (calibrating) {
        if (calibrator && calibrator->done()) return;
        if (img.width <= 0 || img.height <= 0 || img.size != img.width * img.height ||
            static_cast<int64_t>(img.data.size()) != img.size) {
          spdlog::error("{}: frame {} is inconsistent; skipped", ch, img.frame);
          return;
        }
        if (!calibrator) calibrator = std::make_unique<Calibrator>(cal_cfg, img.width, img.height, isa);
        const GrayView g{img.data.data(), img.width, img.height, img.width};
        if (calibrator->add(g)) {
          const FreeSpaceCalibration c = calibrator->finish();
          c.save(calibrate_out);
          spdlog::info("calibration written to {}: spread of bare carpet {:.3f} raw, {:.3f} weighted; threshold {:.3f}",
                       calibrate_out, c.spread_raw, c.spread_normalised, c.threshold);
          unit->stop();
        }
        return;
      }
      FrameOutput out = pipeline->on_frame(img);
      if (!out.error.empty() && img.frame != last_error_frame && (pipeline->rejected_frames() < 10 || img.frame % 300 == 0)) {
        spdlog::error("{}: {}", ch, out.error);
        last_error_frame = img.frame;
      }
      // In lockstep the results go out from the handler of the tick the sim sent the frame
      // just before, ahead of its acknowledgement. Published from here they would reach the
      // relay before or after that tick's clock, as this frame happened to take more or less
      // time than the sim's next publish, and a run would not repeat.
      if (unit->lockstep()) deferred.push_back(std::move(out));
      else publish_output(out);
    }, 2);
    if (u.lockstep()) {
      u.on_tick([&](int64_t, int64_t) {
        for (const auto& o : deferred) publish_output(o);
        deferred.clear();
      });
    }

    auto& h = u.health();
    auto c = [&h](const std::string& name, std::function<double()> f) { h.add_counter(name, std::move(f)); };
    c("frames", [&] { return static_cast<double>(pipeline->frames()); });
    c("dropped_frames", [&] { return static_cast<double>(pipeline->dropped_frames()); });
    c("rejected_frames", [&] { return static_cast<double>(pipeline->rejected_frames()); });
    c("templates", [&] { return static_cast<double>(pipeline->templates().size()); });
    c("clients", [&] { return static_cast<double>(pipeline->templates().clients()); });
    c("requests", [&] { return static_cast<double>(pipeline->templates().requests()); });
    c("bad_requests", [&] { return static_cast<double>(pipeline->templates().total_errors() + pipeline->bad_track_requests()); });
    for (int e = 1; e < static_cast<int>(RequestError::kCount); ++e) {
      const auto err = static_cast<RequestError>(e);
      c(std::string("bad_") + request_error_name(err), [&, err] { return static_cast<double>(pipeline->templates().errors(err)); });
    }
    c("bad_track_requests", [&] { return static_cast<double>(pipeline->bad_track_requests()); });
    c("camera_models", [&] { return static_cast<double>(camera_models); });
    c("bad_camera_models", [&] { return static_cast<double>(bad_models); });
    c("calibrated", [&] { return pipeline->calibrated() ? 1.0 : 0.0; });
    c("free_space_msgs", [&] { return static_cast<double>(free_space_msgs); });
    c("litter_msgs", [&] { return static_cast<double>(litter_msgs); });
    c("flo_msgs", [&] { return static_cast<double>(flo_msgs); });
    c("flo_visible", [&] { return static_cast<double>(flo_visible); });
    c("flo_state", [&] { return static_cast<double>(static_cast<int>(pipeline->flo_state())); });
    c("calibration_frames", [&] { return calibrator ? static_cast<double>(calibrator->collected()) : 0.0; });
    for (int s = 0; s < static_cast<int>(Stage::kCount); ++s) {
      const auto st = static_cast<Stage>(s);
      c(std::string("time_") + stage_name(st) + "_ms", [&, st] { return pipeline->time(st).mean_ms; });
      c(std::string("time_") + stage_name(st) + "_max_ms", [&, st] { return pipeline->time(st).max_ms; });
    }
    u.health().add_drops([&] { return pipeline->dropped_frames(); });
    u.health().set_state(calibrating ? "calibrating" : (pipeline->calibrated() ? "running" : "degraded"),
                         calibrating ? "collecting bare-carpet frames" : (pipeline->calibrated() ? "" : "no free-space calibration"));
    u.on_stop([&, calibrating, frames = cal_cfg.frames] {
      if (calibrating && !(calibrator && calibrator->done()))
        spdlog::warn("calibration: stopped after {} of {} frames; nothing written", calibrator ? calibrator->collected() : 0,
                     frames);
      spdlog::info("vision_server: {} frames ({} dropped, {} rejected), {} templates, {} bad requests", pipeline->frames(),
                   pipeline->dropped_frames(), pipeline->rejected_frames(), pipeline->templates().size(),
                   pipeline->templates().total_errors() + pipeline->bad_track_requests());
    });
  });
}
