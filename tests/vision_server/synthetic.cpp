#include "synthetic.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace cleaning::vision::synth {

CameraModel joh_camera() {
  CameraModel c;
  c.fx = c.fy = 300;
  c.cx = 159.5;
  c.cy = 119.5;
  c.k1 = -0.25;
  c.k2 = 0.05;
  c.height_m = 0.6;
  c.tilt_rad = 0.5;
  c.forward_m = 0.1;
  return c;
}


Floor make_carpet(double size_m, double texel_m, unsigned seed, double mean, double contrast) {
  Floor f;
  f.texel_m = texel_m;
  const int n = static_cast<int>(std::lround(size_m / texel_m));
  f.texture.create(n, n);
  cv::RNG rng(seed);
  rng.fill(f.texture, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(f.texture, f.texture, cv::Size(0, 0), 1.0);
  cv::Scalar m, sd;
  cv::meanStdDev(f.texture, m, sd);
  f.texture = (f.texture - m[0]) * (contrast / sd[0]) + mean;
  f.x0 = -size_m / 4;  // the robot sits a quarter in, looking along +x
  f.y0 = -size_m / 2;
  return f;
}

void draw_pile(Floor& f, const Eigen::Vector2d& at, double radius_m, double grey, unsigned seed) {
  cv::RNG rng(seed);
  const double cx = (at.x() - f.x0) / f.texel_m, cy = (at.y() - f.y0) / f.texel_m, r = radius_m / f.texel_m;
  for (int row = static_cast<int>(cy - r) - 1; row <= static_cast<int>(cy + r) + 1; ++row)
    for (int col = static_cast<int>(cx - r) - 1; col <= static_cast<int>(cx + r) + 1; ++col) {
      if (row < 0 || col < 0 || row >= f.texture.rows || col >= f.texture.cols) continue;
      if (std::hypot(col - cx, row - cy) <= r) f.texture(row, col) = static_cast<float>(grey + rng.gaussian(25));
    }
}

Renderer::Renderer(const CameraModel& camera, int supersample) : camera_(camera), ss_(supersample) {
  rays_.reserve(static_cast<std::size_t>(camera.width * camera.height * ss_ * ss_));
  for (int y = 0; y < camera.height * ss_; ++y)
    for (int x = 0; x < camera.width * ss_; ++x) {
      const Eigen::Vector2d px((x + 0.5) / ss_ - 0.5, (y + 0.5) / ss_ - 0.5);
      rays_.push_back(camera.ray(px).cast<float>());
    }
}

cv::Mat1f Renderer::floor(const Floor& f, const Eigen::Vector2d& offset) const {
  const int w = camera_.width * ss_, h = camera_.height * ss_;
  cv::Mat1f mx(h, w), my(h, w);
  const Eigen::Vector3f c = camera_.lens_position().cast<float>();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f& d = rays_[static_cast<std::size_t>(y * w + x)];
      if (d.z() > -1e-4f) {
        mx(y, x) = my(y, x) = -1;  // above the horizon: no floor
        continue;
      }
      const float t = -c.z() / d.z();
      const float fx = c.x() + t * d.x() + static_cast<float>(offset.x()), fy = c.y() + t * d.y() + static_cast<float>(offset.y());
      mx(y, x) = static_cast<float>((fx - f.x0) / f.texel_m);
      my(y, x) = static_cast<float>((fy - f.y0) / f.texel_m);
    }
  cv::Mat1f big, out;
  cv::remap(f.texture, big, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90));
  cv::resize(big, out, cv::Size(camera_.width, camera_.height), 0, 0, cv::INTER_AREA);
  return out;
}

void Renderer::marker(cv::Mat1f& img, const MarkerModel& m, double x, double y, double heading, double margin) const {
  const int w = camera_.width * ss_, h = camera_.height * ss_;
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d r_rm = yaw * m.flo_from_marker_rotation();
  const Eigen::Vector3d p0 = yaw * m.flo_from_marker_translation() + Eigen::Vector3d(x, y, 0);
  const Eigen::Vector3d n = r_rm.col(2), c = camera_.lens_position();
  // Sub-pixels the board covers are replaced; averaging back down blends the edges.
  cv::Mat1f big;
  cv::resize(img, big, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
  for (int yy = 0; yy < h; ++yy)
    for (int xx = 0; xx < w; ++xx) {
      const Eigen::Vector3d d = rays_[static_cast<std::size_t>(yy * w + xx)].cast<double>();
      const double den = d.dot(n);
      if (std::abs(den) < 1e-9) continue;
      const double t = (p0 - c).dot(n) / den;
      if (t <= 0) continue;
      const Eigen::Vector3d uv = r_rm.transpose() * (c + t * d - p0);
      const double hw = m.width_m / 2, hh = m.height_m / 2;
      if (std::abs(uv.x()) > hw + margin || std::abs(uv.y()) > hh + margin) continue;
      big(yy, xx) = (std::abs(uv.x()) < hw && std::abs(uv.y()) < hh) ? 30.f : 220.f;
    }
  cv::resize(big, img, img.size(), 0, 0, cv::INTER_AREA);
}

cv::Mat1b Renderer::finish(const cv::Mat1f& img, const Shot& shot) const {
  cv::Mat1f out = img.clone(), soft;
  cv::GaussianBlur(img, soft, cv::Size(0, 0), 1.5);
  cv::RNG rng(shot.seed);
  const double rmax = std::hypot(camera_.width / 2.0, camera_.height / 2.0);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const double r = std::hypot(x - camera_.cx, y - camera_.cy) / rmax;
      const double b = shot.edge_blur * r * r;
      const double lens = (1 - b) * out(y, x) + b * soft(y, x);
      const double v = lens * shot.gain * (1.0 - shot.vignetting * r * r) + rng.gaussian(shot.noise);
      out(y, x) = static_cast<float>(v);
    }
  cv::Mat1b b;
  out.convertTo(b, CV_8U);  // saturates to 0..255
  return b;
}

}  // namespace cleaning::vision::synth
