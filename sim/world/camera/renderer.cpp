#include "sim/world/camera/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace cleaning::sim {

namespace {
constexpr double kNear = 0.03;  // metres; faces are clipped to stay in front of the lens
constexpr int kShift = 4;       // sub-pixel bits for polygon filling
constexpr double kShiftScale = 1 << kShift;
constexpr float kNoFloor = 1e5f;  // floor offset (m) for pixels above the horizon: off any texture

// Vertical faces are lit by a fixed oblique light so that neighbouring faces differ.
double lambert(const cv::Point2d& outward_normal) {
  const double n = std::sqrt(outward_normal.x * outward_normal.x + outward_normal.y * outward_normal.y);
  if (n <= 0) return 1.0;
  return 0.78 + 0.22 * ((outward_normal.x * 0.6 + outward_normal.y * 0.8) / n);
}

uint8_t shaded(uint8_t base, double f) { return static_cast<uint8_t>(std::clamp(base * f, 0.0, 255.0)); }
}  // namespace

struct CameraRenderer::Face {
  std::vector<cv::Vec3d> pts;  // world, convex, any winding
  uint8_t shade = 128;
  double dist = 0;
  const cv::Mat* texture = nullptr;  // pts[0..3] match texture corners when set
};

CameraRenderer::CameraRenderer(const CameraModel& model, FloorTexture floor, uint64_t noise_seed)
    : model_(model), floor_(std::move(floor)), rng_(noise_seed ? noise_seed : 1) {
  const int w = model_.width, h = model_.height;
  // Where the distortion polynomial stops being useful: continue it linearly from there.
  auto rd = [&](double r) { return r * (1 + model_.k1 * r * r + model_.k2 * r * r * r * r); };
  auto slope = [&](double r) { return 1 + 3 * model_.k1 * r * r + 5 * model_.k2 * r * r * r * r; };
  r_lin_ = 0.05;
  while (r_lin_ < 1.5 && slope(r_lin_ + 0.05) > 0.3) r_lin_ += 0.05;
  rd_lin_ = rd(r_lin_);
  slope_lin_ = std::max(0.3, slope(r_lin_));

  floor_a_.create(h, w, CV_32F);
  floor_b_.create(h, w, CV_32F);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const auto f = model_.pixelToFloor(u, v);
      const bool ok = f && f->norm() < 100;  // farther is no texture anyway
      floor_a_.at<float>(v, u) = ok ? static_cast<float>(f->x()) : kNoFloor;
      floor_b_.at<float>(v, u) = ok ? static_cast<float>(f->y()) : kNoFloor;
    }
  frame_.create(h, w, CV_8U);

  gain_.resize(static_cast<size_t>(w) * h);
  const double rmax2 = model_.cx * model_.cx + model_.cy * model_.cy;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double r2 = ((u - model_.cx) * (u - model_.cx) + (v - model_.cy) * (v - model_.cy)) / rmax2;
      gain_[static_cast<size_t>(v) * w + u] = static_cast<uint16_t>(std::lround(256.0 * (1.0 - model_.vignetting * r2)));
    }
  noise_.resize(gain_.size() + 8192);
  for (auto& n : noise_)
    n = static_cast<int8_t>(std::clamp(std::lround(rng_.gaussian(model_.noise_sd)), -127L, 127L));
}

cv::Point2d CameraRenderer::project(const cv::Vec3d& pc) const {
  const double xn = pc[0] / pc[2], yn = pc[1] / pc[2];
  const double r2 = xn * xn + yn * yn;
  double f;
  if (r2 <= r_lin_ * r_lin_) {
    f = 1 + model_.k1 * r2 + model_.k2 * r2 * r2;
  } else {
    const double r = std::sqrt(r2);
    f = (rd_lin_ + slope_lin_ * (r - r_lin_)) / r;
  }
  return {model_.fx * xn * f + model_.cx, model_.fy * yn * f + model_.cy};
}

void CameraRenderer::drawFloor(double x, double y, double theta) {
  // Texture coordinates are an affine function of the fixed per-pixel floor offsets:
  // two vectorised multiply-adds and one remap.
  const double c = std::cos(theta) * floor_.px_per_m, s = std::sin(theta) * floor_.px_per_m;
  const double ox = (x - floor_.x0) * floor_.px_per_m, oy = (y - floor_.y0) * floor_.px_per_m;
  floor_u_.create(floor_a_.size(), CV_32F);
  floor_v_.create(floor_a_.size(), CV_32F);
  const float* a = floor_a_.ptr<float>(0);
  const float* b = floor_b_.ptr<float>(0);
  float* u = floor_u_.ptr<float>(0);
  float* v = floor_v_.ptr<float>(0);
  const float fc = static_cast<float>(c), fs = static_cast<float>(s);
  const float fox = static_cast<float>(ox), foy = static_cast<float>(oy);
  const size_t n = floor_a_.total();
  for (size_t i = 0; i < n; ++i) {  // vectorised (-O3)
    u[i] = fox + fc * a[i] - fs * b[i];
    v[i] = foy + fs * a[i] + fc * b[i];
  }
  cv::remap(floor_.image, frame_, floor_u_, floor_v_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(140));
}

void CameraRenderer::collectPrism(const ScenePrism& p, const cv::Matx33d& R_wc, const cv::Vec3d& C,
                                  std::vector<Face>& faces) const {
  const size_t n = p.footprint.size();
  if (n < 3) return;
  bool any_front = false;  // cull prisms wholly behind the lens
  for (const auto& q : p.footprint)
    for (double z : {p.z0, p.z1}) any_front = any_front || (R_wc * (cv::Vec3d(q.x, q.y, z) - C))[2] > kNear;
  if (!any_front) return;
  cv::Point2d centroid(0, 0);
  for (const auto& q : p.footprint) centroid += q;
  centroid *= 1.0 / static_cast<double>(n);
  const cv::Point2d cam(C[0], C[1]);
  for (size_t i = 0; i < n; ++i) {
    if (i < 32 && (p.hidden_sides >> i) & 1u) continue;
    const cv::Point2d a = p.footprint[i], b = p.footprint[(i + 1) % n];
    const cv::Point2d normal(b.y - a.y, a.x - b.x);  // outward for counter-clockwise
    const cv::Point2d mid = (a + b) * 0.5;
    if ((cam - mid).dot(normal) <= 0) continue;    // faces away from the camera
    Face f;
    f.pts = {{a.x, a.y, p.z0}, {b.x, b.y, p.z0}, {b.x, b.y, p.z1}, {a.x, a.y, p.z1}};
    f.shade = shaded(p.shade, lambert(normal));
    f.dist = cv::norm(cv::Vec3d(mid.x, mid.y, 0.5 * (p.z0 + p.z1)) - C);
    faces.push_back(std::move(f));
  }
  const bool top = C[2] > p.z1, bottom = C[2] < p.z0;
  if (top || bottom) {
    Face f;
    const double z = top ? p.z1 : p.z0;
    if (top && p.top_texture) {
      for (const auto& q : p.top_texture_corners) f.pts.push_back({q.x, q.y, z});
      f.texture = p.top_texture;
    } else {
      for (const auto& q : p.footprint) f.pts.push_back({q.x, q.y, z});
    }
    f.shade = top ? p.shade : shaded(p.shade, 0.6);
    f.dist = cv::norm(cv::Vec3d(centroid.x, centroid.y, z) - C);
    faces.push_back(std::move(f));
  }
}

void CameraRenderer::drawFace(const Face& f, const cv::Matx33d& R_wc, const cv::Vec3d& C) {
  // Camera frame, then clip against the near plane (Sutherland-Hodgman, one plane).
  std::vector<cv::Vec3d> in;
  in.reserve(f.pts.size());
  bool all_front = true;
  for (const auto& p : f.pts) {
    in.push_back(R_wc * (p - C));
    all_front = all_front && in.back()[2] > kNear;
  }
  std::vector<cv::Vec3d> clipped;
  if (all_front) {
    clipped = std::move(in);
  } else {
    for (size_t i = 0; i < in.size(); ++i) {
      const cv::Vec3d& a = in[i];
      const cv::Vec3d& b = in[(i + 1) % in.size()];
      const bool ain = a[2] > kNear, bin = b[2] > kNear;
      if (ain) clipped.push_back(a);
      if (ain != bin) clipped.push_back(a + (b - a) * ((kNear - a[2]) / (b[2] - a[2])));
    }
  }
  if (clipped.size() < 3) return;
  const int w = frame_.cols, h = frame_.rows;
  if (f.texture && all_front && f.pts.size() == 4) {
    std::array<cv::Point2f, 4> dst, src;
    const float tw = static_cast<float>(f.texture->cols), th = static_cast<float>(f.texture->rows);
    src = {cv::Point2f(0, 0), cv::Point2f(tw, 0), cv::Point2f(tw, th), cv::Point2f(0, th)};
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d q = project(clipped[static_cast<size_t>(i)]);
      dst[static_cast<size_t>(i)] = cv::Point2f(static_cast<float>(q.x), static_cast<float>(q.y));
      x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    x0 = std::max(x0, -1.0), y0 = std::max(y0, -1.0);
    x1 = std::min(x1, static_cast<double>(w)), y1 = std::min(y1, static_cast<double>(h));
    if (x1 <= x0 || y1 <= y0) return;
    const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0))),
                                  cv::Point(static_cast<int>(std::ceil(x1)) + 1, static_cast<int>(std::ceil(y1)) + 1)) &
                         cv::Rect(0, 0, w, h);
    if (roi.area() <= 0) return;
    for (auto& d : dst) d -= cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    // A small face: a homography of its distorted corners is close enough to the lens.
    const cv::Mat T = cv::getPerspectiveTransform(src.data(), dst.data());
    cv::Mat target = frame_(roi);
    cv::warpPerspective(*f.texture, target, T, roi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    return;
  }
  // Straight edges bend under the lens: split each edge by its length in the image.
  std::vector<cv::Point> poly;
  poly.reserve(clipped.size() * 4);
  std::vector<cv::Point2d> ends(clipped.size());
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (size_t i = 0; i < clipped.size(); ++i) {
    ends[i] = project(clipped[i]);
    x0 = std::min(x0, ends[i].x), x1 = std::max(x1, ends[i].x), y0 = std::min(y0, ends[i].y), y1 = std::max(y1, ends[i].y);
  }
  const double m = 0.25 * std::max(w, h);  // edges bow by less than this under the lens
  if (x1 < -m || y1 < -m || x0 > w + m || y0 > h + m) return;
  auto add = [&](cv::Point2d q) {
    q *= kShiftScale;
    poly.emplace_back(static_cast<int>(std::clamp(q.x, -1e8, 1e8)), static_cast<int>(std::clamp(q.y, -1e8, 1e8)));
  };
  for (size_t i = 0; i < clipped.size(); ++i) {
    const size_t j = (i + 1) % clipped.size();
    add(ends[i]);
    const double len = cv::norm(ends[j] - ends[i]);
    const int pieces = std::clamp(static_cast<int>(len / 24.0), 1, 8);
    for (int k = 1; k < pieces; ++k) add(project(clipped[i] + (clipped[j] - clipped[i]) * (double(k) / pieces)));
  }
  const cv::Point* pts = poly.data();
  const int npts = static_cast<int>(poly.size());
  cv::fillPoly(frame_, &pts, &npts, 1, cv::Scalar(f.shade), cv::LINE_8, kShift);
}

void CameraRenderer::drawDot(double u, double v, double r, uint8_t shade) {
  const int w = frame_.cols, h = frame_.rows;
  if (r < 0.7) {  // smaller than a pixel: blend by covered area
    const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
    if (iu < 0 || iv < 0 || iu >= w || iv >= h) return;
    uint8_t& px = frame_.at<uint8_t>(iv, iu);
    const double a = std::min(1.0, M_PI * r * r);
    px = static_cast<uint8_t>(px * (1 - a) + shade * a);
    return;
  }
  const int v0 = std::max(0, static_cast<int>(std::floor(v - r))), v1 = std::min(h - 1, static_cast<int>(std::ceil(v + r)));
  const int u0 = std::max(0, static_cast<int>(std::floor(u - r))), u1 = std::min(w - 1, static_cast<int>(std::ceil(u + r)));
  const double r2 = r * r;
  for (int iv = v0; iv <= v1; ++iv) {
    uint8_t* row = frame_.ptr<uint8_t>(iv);
    for (int iu = u0; iu <= u1; ++iu)
      if ((iu - u) * (iu - u) + (iv - v) * (iv - v) <= r2) row[iu] = shade;
  }
}

void CameraRenderer::render(const std::vector<const CameraScene*>& parts, double x, double y, double theta,
                            double brightness, cv::Mat& out) {
  const double c = std::cos(theta), s = std::sin(theta);
  const Eigen::Matrix3d R_rc = model_.robotToCameraRotation();  // robot -> camera
  const Eigen::Vector3d lens = model_.lensInRobot();
  cv::Matx33d R_wc;  // world -> camera = R_rc * R_rw
  const Eigen::Matrix3d R_rw = (Eigen::Matrix3d() << c, s, 0, -s, c, 0, 0, 0, 1).finished();
  const Eigen::Matrix3d m = R_rc * R_rw;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R_wc(i, j) = m(i, j);
  const cv::Vec3d C(x + c * lens.x() - s * lens.y(), y + s * lens.x() + c * lens.y(), lens.z());

  drawFloor(x, y, theta);

  const int w = model_.width, h = model_.height;
  for (const CameraScene* scene : parts)
    for (const auto& d : scene->dots) {
      const cv::Vec3d pc = R_wc * (cv::Vec3d(d.x, d.y, 0) - C);
      if (pc[2] <= kNear) continue;
      const cv::Point2d q = project(pc);
      if (q.x < -4 || q.y < -4 || q.x > w + 4 || q.y > h + 4) continue;
      drawDot(q.x, q.y, model_.fx * d.radius / pc[2], d.shade);
    }

  std::vector<Face> faces;
  for (const CameraScene* scene : parts) {
    for (const auto& p : scene->prisms) collectPrism(p, R_wc, C, faces);
    for (const auto& col : scene->columns) {
      const cv::Vec3d pc = R_wc * (cv::Vec3d(col.x, col.y, 0.5 * (col.z0 + col.z1)) - C);
      if (pc[2] < -col.radius - (col.z1 - col.z0)) continue;  // wholly behind the camera
      const cv::Point2d d(col.x - C[0], col.y - C[1]);
      const double n = std::sqrt(d.x * d.x + d.y * d.y);
      if (n < 1e-6) continue;
      const cv::Point2d perp(-d.y / n * col.radius, d.x / n * col.radius);
      Face f;
      f.pts = {{col.x + perp.x, col.y + perp.y, col.z0}, {col.x - perp.x, col.y - perp.y, col.z0},
               {col.x - perp.x, col.y - perp.y, col.z1}, {col.x + perp.x, col.y + perp.y, col.z1}};
      f.shade = col.shade;
      f.dist = std::max(0.0, n - col.radius);
      faces.push_back(std::move(f));
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.dist > b.dist; });
  for (const auto& f : faces) drawFace(f, R_wc, C);

  // Vignetting and brightness in 8.8 fixed point, then noise: integer arithmetic only.
  out.create(h, w, CV_8U);
  const int off = rng_.uniform(0, 8192);
  const uint8_t* src = frame_.ptr<uint8_t>(0);
  uint8_t* dst = out.ptr<uint8_t>(0);
  const int b = static_cast<int>(std::lround(std::clamp(brightness, 0.0, 8.0) * 256));
  const int8_t* noise = noise_.data() + off;
  const uint16_t* gain = gain_.data();
  const size_t n = gain_.size();
  for (size_t i = 0; i < n; ++i) {  // written so that the compiler vectorises it
    const int v = ((static_cast<int>(src[i]) * ((static_cast<int>(gain[i]) * b) >> 8) + 128) >> 8) + noise[i];
    dst[i] = static_cast<uint8_t>(std::min(255, std::max(0, v)));
  }
}

}  // namespace cleaning::sim
