// flo_collision_survey: Flo alone in the standard lab, in-process (world_loop.hpp), from
// twenty start poses spread over the open floor, each for the same simulated time: how often
// its body or tyres touch anything, what, where on the body and in which CM. One start pose
// is one trajectory of a chaotic system; a rule that mends one collision moves the others,
// and only many starts tell whether it mended more than it moved.
//   build/bin/flo_collision_survey [--duration 300] [--config my-flo.yaml] [--json out.json] [--events] [--only k]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tests/robots/flo/world_loop.hpp"

namespace {

// x, y (m), heading (deg): Flo's start in config/scenarios/lab.yaml first.
constexpr std::array<std::array<double, 3>, 20> kStarts{{
    {0.6, 1.5, 90}, {3.0, 3.0, 0},   {7.0, 3.0, 90},   {2.5, 5.0, 180}, {8.0, 6.0, 270},
    {4.0, 6.0, 45}, {6.5, 1.5, 135}, {1.5, 5.5, 300},  {9.0, 2.5, 200}, {6.0, 6.8, 10},
    {1.0, 1.0, 30}, {2.0, 4.5, 250}, {3.5, 2.5, 160},  {4.5, 5.6, 80},  {6.0, 3.0, 300},
    {7.0, 4.5, 20}, {8.5, 2.5, 110}, {9.0, 6.0, 190},  {3.0, 6.0, 350}, {5.5, 1.2, 60},
}};

bool moving_thing(const std::string& other) { return other.rfind("person", 0) == 0 || other.rfind("robot", 0) == 0; }

// "chair leg at lab.yaml:40: key ..." -> "chair leg"
std::string kind_of(const std::string& other) { return other.substr(0, other.find(" at ")); }

// Where on the body, in Flo's frame: the front face, the rear, or a side.
std::string zone(double fx, double fy) {
  if (fx > 0.15) return std::abs(fy) > 0.12 ? (fy > 0 ? "front-left corner" : "front-right corner") : "front";
  if (fx < -0.15) return "rear";
  return fy > 0 ? "left side" : "right side";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flo_collision_survey: Flo's collisions in the lab from twenty start poses, in-process"};
  double duration = 300;
  std::string config = flo::test::source("config/flo.yaml"), json;
  app.add_option("--duration", duration, "simulated seconds from each start")->check(CLI::PositiveNumber);
  app.add_option("--config", config, "Flo's configuration (a copy of config/flo.yaml with a rule changed)")
      ->check(CLI::ExistingFile);
  app.add_option("--json", json, "write the figures here too");
  bool events = false;
  int only = -1;
  app.add_option("--only", only, "run only this start (0-19, in the order of kStarts), e.g. with FLO_TRACE=1 or FLO_DEBUG_T")
      ->check(CLI::Range(0, static_cast<int>(kStarts.size()) - 1));
  app.add_flag("--events", events, "print each touch of furniture or a wall: when, what, where on the body, the CM, Flo's pose");
  CLI11_PARSE(app, argc, argv);

  const flo::FloConfig cfg = flo::test::load_config(config);
  int total_static = 0, total_moving = 0, trapped = 0, runs = 0;
  std::map<std::string, int> by_kind, by_zone, by_cm, by_all;
  std::string rows;
  for (std::size_t k = 0; k < kStarts.size(); ++k) {
    if (only >= 0 && static_cast<int>(k) != only) continue;
    const auto& st = kStarts[k];
    ++runs;
    auto sc = cleaning::sim::loadScenario(flo::test::source("config/scenarios/lab.yaml"));
    for (auto& r : sc.robots)
      if (r.name == "flo") r.pose = {st[0], st[1], st[2] * M_PI / 180};
    flo::test::WorldLoop loop(sc, cfg);
    std::size_t seen = 0;
    int n_static = 0, n_moving = 0;
    std::string first = "-";
    // Tick by tick, so that each collision is told with the CM that was driving.
    const int ticks = static_cast<int>(std::lround(duration / 0.01));
    for (int i = 0; i < ticks; ++i) {
      loop.tick();
      const auto& ev = loop.world().collisions();
      for (; seen < ev.size(); ++seen) {
        const auto& e = ev[seen];
        if (e.robot != "flo") continue;
        if (moving_thing(e.other)) {
          ++n_moving;
          continue;
        }
        ++n_static;
        const double c = std::cos(e.pose.theta), s = std::sin(e.pose.theta), dx = e.x - e.pose.x, dy = e.y - e.pose.y;
        const std::string cm = loop.brain().active().empty() ? "(none)" : loop.brain().active();
        const std::string where = zone(c * dx + s * dy, -s * dx + c * dy);
        ++by_kind[kind_of(e.other)];
        ++by_zone[where];
        ++by_cm[cm];
        ++by_all[kind_of(e.other) + " / " + where + " / " + cm];
        if (events)
          std::printf("  touch %.2f s: %s / %s / %s at (%.3f, %.3f, %.0f deg)\n", e.t, e.other.c_str(), where.c_str(),
                      cm.c_str(), e.pose.x, e.pose.y, e.pose.theta * 180 / M_PI);
        if (first == "-") first = std::to_string(static_cast<int>(e.t)) + " s " + kind_of(e.other);
      }
    }
    total_static += n_static;
    total_moving += n_moving;
    trapped += n_static > 5;
    std::printf("start (%.1f, %.1f, %3.0f deg): %2d against furniture and walls (first: %s), %d against people or "
                "robots; wall RMS %.4f m\n",
                st[0], st[1], st[2], n_static, first.c_str(), n_moving, loop.meter().summary().wall_rms);
    rows += std::string(rows.empty() ? "" : ", ") + "{\"start\": [" + std::to_string(st[0]) + ", " + std::to_string(st[1]) +
            ", " + std::to_string(st[2]) + "], \"static\": " + std::to_string(n_static) +
            ", \"moving\": " + std::to_string(n_moving) + "}";
  }
  std::printf("%d starts x %.0f s: %d against furniture and walls (%d starts with more than 5), %d against people or "
              "robots\n",
              runs, duration, total_static, trapped, total_moving);
  auto print = [](const char* what, const std::map<std::string, int>& m) {
    std::printf("  by %s:", what);
    for (const auto& [k, v] : m) std::printf(" %s %d;", k.c_str(), v);
    std::printf("\n");
  };
  print("what", by_kind);
  print("place on the body", by_zone);
  print("CM", by_cm);
  std::vector<std::pair<int, std::string>> worst;
  for (const auto& [k, v] : by_all) worst.emplace_back(v, k);
  std::sort(worst.rbegin(), worst.rend());
  std::printf("  most often (what / place / CM):");
  for (std::size_t i = 0; i < worst.size() && i < 8; ++i) std::printf(" %s %d;", worst[i].second.c_str(), worst[i].first);
  std::printf("\n");
  if (!json.empty()) {
    std::ofstream out(json);
    out << "{\"duration_s\": " << duration << ", \"static\": " << total_static << ", \"moving\": " << total_moving
        << ", \"starts_over_5\": " << trapped << ", \"runs\": [" << rows << "]}\n";
    if (!out) {
      std::fprintf(stderr, "flo_collision_survey: cannot write %s\n", json.c_str());
      return 1;
    }
  }
  return 0;
}
