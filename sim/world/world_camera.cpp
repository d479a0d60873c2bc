// The world as Joh's camera sees it: a carpet texture for the floor, the static
// furniture as prisms and columns (built once), and per frame the doors, people, the
// other robot (Flo with its marker on top) and the litter.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/world/actors.hpp"
#include "sim/world/world_impl.hpp"

namespace cleaning::sim {

namespace {
constexpr double kFloorPxPerM = 100.0;  // 1 cm texels: a 10 m lab fits in the L2 cache
constexpr double kWallChunk = 0.5;      // long walls are split so far-to-near painting works

std::vector<cv::Point2d> rectangle(double x, double y, double heading, double lx, double ly) {
  const double c = std::cos(heading), s = std::sin(heading), hx = lx / 2, hy = ly / 2;
  std::vector<cv::Point2d> out;
  for (auto [a, b] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
    out.emplace_back(x + c * a - s * b, y + s * a + c * b);
  return out;
}
}  // namespace

FloorTexture World::Impl::makeFloorTexture() const {
  FloorTexture f;
  f.x0 = scenario.xmin, f.y0 = scenario.ymin, f.px_per_m = kFloorPxPerM;
  const int w = static_cast<int>(std::ceil((scenario.xmax - scenario.xmin) * kFloorPxPerM));
  const int h = static_cast<int>(std::ceil((scenario.ymax - scenario.ymin) * kFloorPxPerM));
  cv::RNG rng(scenario.seed * 7919 + 17);
  // Carpet: fibres (fine noise), a woven grid, and a mottle at ~10 cm scale.
  cv::Mat fine(h, w, CV_32F), mottle_small(h / 20 + 2, w / 20 + 2, CV_32F), mottle;
  rng.fill(fine, cv::RNG::NORMAL, 0, 22);
  cv::GaussianBlur(fine, fine, cv::Size(3, 3), 0.8);
  rng.fill(mottle_small, cv::RNG::NORMAL, 0, 9);
  cv::resize(mottle_small, mottle, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);
  cv::Mat img(h, w, CV_32F);
  for (int r = 0; r < h; ++r) {
    float* p = img.ptr<float>(r);
    const float* a = fine.ptr<float>(r);
    const float* b = mottle.ptr<float>(r);
    for (int c = 0; c < w; ++c) {
      const float weave = ((r / 3 + c / 3) % 2 == 0) ? 6.f : -6.f;
      p[c] = 100.f + a[c] + b[c] + weave;
    }
  }
  img.convertTo(f.image, CV_8U);
  return f;
}

void World::Impl::buildStaticScene() {
  for (const auto& b : plan->boxes()) {
    if (b.kind == ObstacleKind::Wall) {
      const int n = std::max(1, static_cast<int>(std::ceil(b.size.x / kWallChunk)));
      const double c = std::cos(b.heading), s = std::sin(b.heading), len = b.size.x / n;
      for (int i = 0; i < n; ++i) {
        const double a = -b.size.x / 2 + (i + 0.5) * len;
        ScenePrism p;
        p.footprint = rectangle(b.center.x + c * a, b.center.y + s * a, b.heading, len, b.size.y);
        p.z0 = b.z0, p.z1 = b.z1, p.shade = b.shade;
        // Ends between chunks of one wall are inside it (sides 1 and 3 are the ends).
        if (i > 0) p.hidden_sides |= 1u << 3;
        if (i + 1 < n) p.hidden_sides |= 1u << 1;
        static_scene.prisms.push_back(std::move(p));
      }
      continue;
    }
    ScenePrism p;
    p.footprint = b.corners();
    p.z0 = b.z0, p.z1 = b.z1, p.shade = b.shade;
    static_scene.prisms.push_back(std::move(p));
  }
  for (const auto& c : plan->cylinders())
    static_scene.columns.push_back({c.center.x, c.center.y, c.radius, c.z0, c.z1, c.shade});
  static_scene_built = true;
}

CameraScene World::Impl::cameraScene(int self) const {
  CameraScene sc;
  for (size_t i = 0; i < scenario.doors.size(); ++i) {
    const DoorSpec& d = scenario.doors[i];
    const auto st = doorNow(i);
    ScenePrism p;
    p.footprint = rectangle(st.pose.x, st.pose.y, st.pose.theta, d.width, d.thickness);
    p.z0 = 0, p.z1 = d.height, p.shade = 140;
    sc.prisms.push_back(std::move(p));
  }
  for (size_t i = 0; i < scenario.people.size(); ++i) {
    const PersonSpec& person = scenario.people[i];
    const auto st = personNow(i);
    const double r = person.radius, hh = person.height;
    const double sx = -std::sin(st.pose.theta) * r * 0.45, sy = std::cos(st.pose.theta) * r * 0.45;
    sc.columns.push_back({st.pose.x + sx, st.pose.y + sy, r * 0.35, 0, hh * 0.5, 40});  // legs
    sc.columns.push_back({st.pose.x - sx, st.pose.y - sy, r * 0.35, 0, hh * 0.5, 40});
    sc.columns.push_back({st.pose.x, st.pose.y, r, hh * 0.5, hh * 0.86, 95});       // torso
    sc.columns.push_back({st.pose.x, st.pose.y, r * 0.45, hh * 0.88, hh, 175});    // head
  }
  for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
    if (i == self) continue;
    const RobotRt& r = robots[static_cast<size_t>(i)];
    const Pose2 p = pose(i);
    ScenePrism body;
    body.footprint = rectangle(p.x, p.y, p.theta, r.spec.length, r.spec.width);
    body.z0 = r.spec.ground_clearance, body.z1 = r.spec.ground_clearance + r.spec.body_height;
    body.shade = r.spec.kind == RobotKind::Flo ? 125 : 105;
    sc.prisms.push_back(body);
    if (r.spec.marker) {
      if (marker_texture.empty()) marker_texture = makeMarkerTexture(*r.spec.marker);
      const auto& mk = *r.spec.marker;
      const double c = std::cos(p.theta), s = std::sin(p.theta);
      auto at = [&](double a, double b) { return cv::Point2d(p.x + c * a - s * b, p.y + s * a + c * b); };
      ScenePrism plate;
      const double hx = mk.length_m / 2, hy = mk.width_m / 2;
      plate.footprint = {at(-hx, -hy), at(hx, -hy), at(hx, hy), at(-hx, hy)};
      plate.z0 = body.z1, plate.z1 = body.z1 + 0.002, plate.shade = 20;
      plate.top_texture = &marker_texture;
      plate.top_texture_corners = {at(-hx, hy), at(hx, hy), at(hx, -hy), at(-hx, -hy)};
      sc.prisms.push_back(std::move(plate));
    }
  }
  const double pr = scenario.litter.particle_radius_m;
  for (const auto& q : litter->particles())
    if (q.state == LitterState::Floor || q.state == LitterState::InPile) sc.dots.push_back({q.x, q.y, pr, 225});
  return sc;
}

void World::renderCamera(int robot, cv::Mat& image) {
  Impl& m = *impl_;
  RobotRt& r = m.robot(robot);
  if (!r.spec.camera) throw std::logic_error("robot '" + r.spec.name + "' has no camera");
  if (!m.static_scene_built) m.buildStaticScene();
  if (!r.renderer)
    r.renderer = std::make_unique<CameraRenderer>(*r.spec.camera, m.makeFloorTexture(),
                                                  m.scenario.seed * 31 + static_cast<uint64_t>(robot) + 1);
  const Pose2 p = m.pose(robot);
  const CameraScene dynamic = m.cameraScene(robot);
  r.renderer->render({&m.static_scene, &dynamic}, p.x, p.y, p.theta, brightnessAt(m.scenario.lighting, time()), image);
}

}  // namespace cleaning::sim
