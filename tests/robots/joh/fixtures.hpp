#pragma once
// What Joh's unit tests share: its config as the repository has it, and vision and radio
// messages made to order (a free-space grid, litter at a floor point, Flo seen, Flo's pile
// and odometry payloads).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cleaning/flo_pose_t.hpp"
#include "cleaning/free_space_t.hpp"
#include "cleaning/litter_seen_t.hpp"
#include "pal/core/error.hpp"
#include "pal/core/params.hpp"
#include "robots/joh/config.hpp"

namespace joh::testing {

inline std::string source(const std::string& rel) { return std::string(CLEANING_SOURCE_DIR) + "/" + rel; }

// A free-space result of Joh's grid size at `utime`, every cell free (tests block some).
inline cleaning::free_space_t all_free(const JohConfig& c, int64_t utime) {
  cleaning::free_space_t m{};
  m.utime = utime;
  m.rows = static_cast<int16_t>(c.grid_rows);
  m.cols = static_cast<int16_t>(c.grid_cols);
  m.n = m.rows * m.cols;
  m.value.assign(static_cast<std::size_t>(m.n), 0.5f);
  m.is_free.assign(static_cast<std::size_t>(m.n), true);
  return m;
}

// config/joh.yaml's text, for a test to change one value in.
inline std::string joh_yaml_text() {
  std::ifstream f(source("config/joh.yaml"));
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// `find` (once in the text, from `after` on) replaced by `bad`: loading that fails with an
// error that names `key` and the file's line.
inline void expect_named_error(std::string text, const std::string& find, const std::string& bad, const std::string& key,
                               const std::string& after = "") {
  const auto from = text.find(after);
  ASSERT_NE(from, std::string::npos) << after;
  const auto at = text.find(find, from);
  ASSERT_NE(at, std::string::npos) << find;
  text.replace(at, find.size(), bad);
  pal::Params p = pal::Params::parse(text, "joh.yaml");
  try {
    JohConfig::load(p);
    ADD_FAILURE() << "no error for " << bad;
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("joh.yaml:"), std::string::npos) << e.what();
  }
}

inline JohConfig config() {
  pal::Params p = pal::Params::load(source("config/joh.yaml"));
  JohConfig c = JohConfig::load(p);
  p.node("motor_bus");
  p.get<double>("lockstep_settle_timeout_s", 0.0);
  p.finish();  // every key of the file is read
  return c;
}

// The repository's config with `change` made to it (a fixture's variant).
template <class F>
JohConfig config_with(F change) {
  JohConfig c = config();
  change(c);
  return c;
}

inline cleaning::litter_seen_t litter_at(const JohConfig& c, int64_t utime, double x, double y, float strength = 1.0f) {
  cleaning::litter_seen_t m{};
  m.utime = utime;
  const auto px = c.camera.floor_to_image({x, y});
  EXPECT_TRUE(px.has_value());
  m.n = 1;
  m.u = {static_cast<float>(px->x())};
  m.v = {static_cast<float>(px->y())};
  m.floor_x = {static_cast<float>(x)};
  m.floor_y = {static_cast<float>(y)};
  m.strength = {strength};
  return m;
}

inline cleaning::flo_pose_t flo_seen(int64_t utime, double x, double y, double h) {
  cleaning::flo_pose_t m{};
  m.utime = utime;
  m.visible = true;
  m.n_tracked = 10;
  m.x = x, m.y = y, m.heading = h;
  return m;
}

inline std::vector<unsigned char> float_bytes(float a, float b2, float c) {
  std::vector<unsigned char> b;
  for (float f : {a, b2, c}) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<unsigned char>(u >> (8 * i)));
  }
  return b;
}
inline std::vector<unsigned char> pile_bytes(float x, float y) { return float_bytes(x, y, 0.0f); }
// Flo's "flo_odo": its odometry pose.
inline std::vector<unsigned char> odo_bytes(double x, double y, double theta) {
  return float_bytes(static_cast<float>(x), static_cast<float>(y), static_cast<float>(theta));
}

}  // namespace joh::testing
