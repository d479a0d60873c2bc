// `vision_sim_calibrate OUT.yaml`: the free-space calibration from the sim's camera on
// bare carpet (a room too large for a wall to be in view), with the vision server's
// calibration settings from its config. scripts/calibrate-vision runs it.
#include <algorithm>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "pal/core/params.hpp"
#include "tests/vision_server/accuracy/sim_scenes.hpp"

int main(int argc, char** argv) {
  CLI::App app("vision_sim_calibrate: free-space calibration from sim images of bare carpet");
  std::string out, config = std::string(CLEANING_SOURCE_DIR) + "/config/vision_server.yaml";
  uint64_t seed = 7;
  int degree = -1;
  app.add_option("out", out, "calibration YAML to write")->required();
  app.add_option("--config", config, "vision_server config (its calibration section)")->capture_default_str();
  app.add_option("--seed", seed, "the carpet's seed")->capture_default_str();
  app.add_option("--degree", degree, "lens polynomial degree (default: the config's)");
  CLI11_PARSE(app, argc, argv);
  try {
    pal::Params p = pal::Params::load(config);
    using cleaning::vision::CalibratorConfig;
    CalibratorConfig c;
    c.grid.cols = p.get<int>("calibration.cols", c.grid.cols);
    c.grid.rows = p.get<int>("calibration.rows", c.grid.rows);
    c.grid.template_size = p.get<int>("calibration.template_size", c.grid.template_size);
    c.grid.magnification = p.get<int>("calibration.magnification", c.grid.magnification);
    c.grid.search_radius = p.get<int>("calibration.search_radius", c.grid.search_radius);
    c.grid.carpet_templates = p.get<int>("calibration.carpet_templates", c.grid.carpet_templates);
    c.frames = p.get<int>("calibration.frames", c.frames);
    c.every = p.get<int>("calibration.every", c.every);
    c.degree = degree >= 0 ? degree : p.get<int>("calibration.degree", c.degree);
    c.sigmas = p.get<double>("calibration.sigmas", c.sigmas);
    std::vector<float> tex;
    const auto cal = cleaning::vision::simscene::calibrate_in_sim(cleaning::vision::simscene::bare_carpet_room(seed), c, &tex);
    std::sort(tex.begin(), tex.end());
    cal.save(out);
    std::printf("bare-carpet cell texture (grey levels): min %.2f, 0.1%% %.2f, 1%% %.2f, median %.2f\n", tex.front(),
                tex[tex.size() / 1000], tex[tex.size() / 100], tex[tex.size() / 2]);
    std::printf("%s: %d frames, lens degree %d, spread of bare carpet %.3f raw -> %.3f weighted, threshold %.3f\n", out.c_str(),
                c.frames, c.degree, cal.spread_raw, cal.spread_normalised, cal.threshold);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vision_sim_calibrate: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
