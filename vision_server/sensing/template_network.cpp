#include "vision_server/sensing/template_network.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "pal/core/error.hpp"

namespace cleaning::vision {

Eigen::Vector2d apply_homography(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

namespace {

// Hartley normalisation: centroid at 0, mean distance sqrt(2).
Eigen::Matrix3d normaliser(const std::vector<Eigen::Vector2d>& p, const std::vector<double>& w) {
  Eigen::Vector2d c(0, 0);
  double sw = 0;
  for (std::size_t i = 0; i < p.size(); ++i) c += w[i] * p[i], sw += w[i];
  c /= sw;
  double d = 0;
  for (std::size_t i = 0; i < p.size(); ++i) d += w[i] * (p[i] - c).norm();
  d /= sw;
  const double s = d > 1e-12 ? std::sqrt(2.0) / d : 1.0;
  Eigen::Matrix3d t;
  t << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return t;
}

}  // namespace

bool fit_homography(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                    const std::vector<double>& weights, Eigen::Matrix3d& h) {
  std::vector<Eigen::Vector2d> a, b;
  std::vector<double> w;
  for (std::size_t i = 0; i < from.size(); ++i)
    if (weights[i] > 0) a.push_back(from[i]), b.push_back(to[i]), w.push_back(weights[i]);
  if (a.size() < 4) return false;
  const Eigen::Matrix3d ta = normaliser(a, w), tb = normaliser(b, w);
  Eigen::MatrixXd m(2 * a.size(), 9);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d p = apply_homography(ta, a[i]), q = apply_homography(tb, b[i]);
    const double s = std::sqrt(w[i]);
    const auto r = static_cast<Eigen::Index>(2 * i);
    m.row(r) << -p.x(), -p.y(), -1, 0, 0, 0, q.x() * p.x(), q.x() * p.y(), q.x();
    m.row(r + 1) << 0, 0, 0, -p.x(), -p.y(), -1, q.y() * p.x(), q.y() * p.y(), q.y();
    m.row(r) *= s;
    m.row(r + 1) *= s;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(8);
  Eigen::Matrix3d hn;
  hn << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
  h = tb.inverse() * hn * ta;
  if (!h.allFinite() || std::abs(h(2, 2)) < 1e-15) return false;
  h /= h(2, 2);
  return true;
}

TemplateNetwork::TemplateNetwork(std::vector<Eigen::Vector2d> model, const NetworkConfig& c, Isa isa)
    : model_(std::move(model)), config_(c), matcher_(isa) {
  if (model_.size() < 5) throw pal::Error("template network: needs at least 5 points, got {}", model_.size());
  if (c.template_size != 8 && c.template_size != 16)
    throw pal::Error("template network: template_size must be 8 or 16, got {}", c.template_size);
  if (c.search_radius < 1) throw pal::Error("template network: search_radius must be >= 1, got {}", c.search_radius);
  if (c.max_search_radius < c.search_radius)
    throw pal::Error("template network: max_search_radius ({}) must be >= search_radius ({})", c.max_search_radius,
                     c.search_radius);
  if (!(c.initial_velocity_px > 0))
    throw pal::Error("template network: initial_velocity_px must be > 0, got {}", c.initial_velocity_px);
  if (!(c.patch_m > 0)) throw pal::Error("template network: patch_m must be > 0, got {}", c.patch_m);
  filters_.resize(model_.size());
  captures_.resize(model_.size());
  pts_.resize(model_.size());
  ids_.assign(model_.size(), -1);
}

int TemplateNetwork::wanted_magnification(double scale) const {
  return std::clamp(static_cast<int>(std::lround(config_.patch_m * scale / config_.template_size)), 1, Template::kMaxMag);
}

void TemplateNetwork::local_affine(int i, const Eigen::Matrix3d& h, double& scale, double& rotation) const {
  const Eigen::Vector2d& m = model_[static_cast<std::size_t>(i)];
  const Eigen::Vector3d q = h * Eigen::Vector3d(m.x(), m.y(), 1);
  const double x = q.x() / q.z(), y = q.y() / q.z();
  Eigen::Matrix2d j;
  j << h(0, 0) - x * h(2, 0), h(0, 1) - x * h(2, 1), h(1, 0) - y * h(2, 0), h(1, 1) - y * h(2, 1);
  j /= q.z();
  scale = std::sqrt(std::abs(j.determinant()));
  rotation = std::atan2(j(1, 0), j(0, 0));
}

Eigen::Vector2d TemplateNetwork::footprint_centre_offset(int i) const {
  const Template& t = matcher_.templ(ids_[static_cast<std::size_t>(i)]);
  return {(t.span_x() - 1) / 2.0, (t.span_y() - 1) / 2.0};
}

void TemplateNetwork::capture(int i, const GrayView& frame, const Eigen::Vector2d& at) {
  const auto k = static_cast<std::size_t>(i);
  Eigen::Matrix3d h = homography();
  double scale, rotation;
  local_affine(i, h, scale, rotation);
  const int m = wanted_magnification(scale);
  const int span = (config_.template_size - 1) * m + 1;
  const int x = static_cast<int>(std::lround(at.x() - (span - 1) / 2.0));
  const int y = static_cast<int>(std::lround(at.y() - (span - 1) / 2.0));
  if (x < 0 || y < 0 || x + span > frame.width || y + span > frame.height) {
    if (ids_[k] < 0)
      throw pal::Error("template network: point {} at ({:.1f}, {:.1f}) is too close to the image border to capture", i,
                       at.x(), at.y());
    return;  // keep the old template until the point is well inside again
  }
  const Template t = Template::capture(frame, x, y, config_.template_size, m, m);
  Capture& c = captures_[k];
  c.base.assign(t.pixels(), t.pixels() + t.size() * t.size());
  double sum = 0;
  for (std::uint8_t p : c.base) sum += p;
  c.base_mean = sum / static_cast<double>(c.base.size());
  c.light = light_;
  c.offset = at - Eigen::Vector2d(x + (span - 1) / 2.0, y + (span - 1) / 2.0);
  c.scale = scale;
  c.rotation = rotation;
  if (ids_[k] < 0)
    ids_[k] = matcher_.add(t, Window::around(x, y, config_.search_radius, config_.search_radius));
  else
    matcher_.replace(ids_[k], t);
  matcher_.keep_surface(ids_[k], true);
  pts_[k].magnification = m;
  ++pts_[k].captures;
}

void TemplateNetwork::initialise(const GrayView& frame, const std::vector<Eigen::Vector2d>& image_points) {
  if (image_points.size() != model_.size())
    throw pal::Error("template network: initialise with {} points, the model has {}", image_points.size(), model_.size());
  for (std::size_t i = 0; i < model_.size(); ++i) {
    filters_[i].x << image_points[i], 0, 0;
    const double v2 = config_.initial_velocity_px * config_.initial_velocity_px;
    filters_[i].P = Eigen::Vector4d(1, 1, v2, v2).asDiagonal();
  }
  sync_points();
  light_ = pending_light_ = 1;
  for (int id : ids_)
    if (id >= 0) matcher_.remove(id);
  ids_.assign(model_.size(), -1);
  for (auto& p : pts_) p.captures = 0;
  for (std::size_t i = 0; i < model_.size(); ++i) capture(static_cast<int>(i), frame, image_points[i]);
  initialised_ = true;
}

void TemplateNetwork::kalman_update(Filter& f, const Eigen::Vector2d& z, const Eigen::Matrix2d& r) {
  const Eigen::Matrix2d s = f.P.topLeftCorner<2, 2>() + r;
  const Eigen::Matrix<double, 4, 2> k = f.P.leftCols<2>() * s.inverse();
  f.x += k * (z - f.x.head<2>());
  Eigen::Matrix4d ikh = Eigen::Matrix4d::Identity();
  ikh.leftCols<2>() -= k;
  f.P = ikh * f.P;
  f.P = 0.5 * (f.P + f.P.transpose());
}

void TemplateNetwork::sync_points() {
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    pts_[i].position = filters_[i].x.head<2>();
    pts_[i].velocity = filters_[i].x.tail<2>();
    pts_[i].cov = filters_[i].P.topLeftCorner<2, 2>();
  }
}

int TemplateNetwork::matched() const {
  int n = 0;
  for (const auto& p : pts_) n += p.matched;
  return n;
}

Eigen::Matrix3d TemplateNetwork::homography() const {
  std::vector<Eigen::Vector2d> to;
  std::vector<double> w;
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    to.push_back(filters_[i].x.head<2>());
    w.push_back(1.0 / std::max(1e-6, filters_[i].P.topLeftCorner<2, 2>().trace()));
  }
  Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
  fit_homography(model_, to, w, h);
  return h;
}

int TemplateNetwork::update(const GrayView& frame) {
  if (!initialised_) throw pal::Error("template network: update before initialise");
  const std::size_t n = model_.size();
  const int r = config_.search_radius;
  // 1. Predict (constant velocity, white acceleration noise).
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f.topRightCorner<2, 2>().setIdentity();
  const double q = config_.process_noise_px * config_.process_noise_px;
  Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
  qm.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() * q / 4;
  qm.topRightCorner<2, 2>() = Eigen::Matrix2d::Identity() * q / 2;
  qm.bottomLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() * q / 2;
  qm.bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() * q;
  for (Filter& fl : filters_) {
    fl.x = f * fl.x;
    fl.P = f * fl.P * f.transpose() + qm;
  }
  // 2. Lighting: templates follow the light level measured at the last frame's matches.
  if (std::abs(pending_light_ / light_ - 1.0) > 0.02) {
    light_ = pending_light_;
    for (std::size_t i = 0; i < n; ++i) {
      const Template& old = matcher_.templ(ids_[i]);
      std::vector<std::uint8_t> px(captures_[i].base.size());
      const double g = light_ / captures_[i].light;
      for (std::size_t k = 0; k < px.size(); ++k)
        px[k] = static_cast<std::uint8_t>(std::clamp(std::lround(captures_[i].base[k] * g), 0L, 255L));
      matcher_.replace(ids_[i], Template(old.size(), old.mag_x(), old.mag_y(), px));
    }
  }
  // 3. Search around the predictions, as far as the gate reaches in x and in y.
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d tl = filters_[i].x.head<2>() - captures_[i].offset - footprint_centre_offset(static_cast<int>(i));
    auto reach = [&](int k) {
      const double g = config_.gate_sigmas * std::sqrt(filters_[i].P(k, k));
      return std::clamp(static_cast<int>(std::ceil(g)), r, config_.max_search_radius);
    };
    matcher_.set_window(ids_[i], Window::around(static_cast<int>(std::lround(tl.x())), static_cast<int>(std::lround(tl.y())),
                                                reach(0), reach(1)));
  }
  matcher_.match(frame);
  // 4. Each filter takes its own match.
  std::vector<double> gains;
  for (std::size_t i = 0; i < n; ++i) {
    TrackedPoint& p = pts_[i];
    p.matched = false;
    const MatchResult& m = matcher_.result(ids_[i]);
    if (!m.valid) continue;
    const Surface& s = matcher_.surface(ids_[i]);
    const Window& w = s.window;
    if (m.x <= w.x || m.x >= w.x + w.width - 1 || m.y <= w.y || m.y >= w.y + w.height - 1) continue;  // minimum on the edge: may lie outside
    const Template& t = matcher_.templ(ids_[i]);
    const double npx = t.size() * t.size();
    p.sad_per_pixel = m.sad / npx;
    if (p.sad_per_pixel > config_.max_sad_per_pixel) continue;
    const double c0 = s.at(m.x, m.y);
    const double xm = s.at(m.x - 1, m.y), xp = s.at(m.x + 1, m.y), ym = s.at(m.x, m.y - 1), yp = s.at(m.x, m.y + 1);
    // Equiangular (V) fit: the right sub-pixel model for an L1 surface.
    auto vfit = [](double a, double b, double c) {
      const double den = 2.0 * (std::max(a, c) - b);
      return den > 0 ? std::clamp((a - c) / den, -0.5, 0.5) : 0.0;
    };
    const Eigen::Vector2d sub(vfit(xm, c0, xp), vfit(ym, c0, yp));
    // Covariance from the valley of the surface: the positions whose SAD is within the
    // noise of the minimum. A corner leaves one position, a straight side a line of
    // them along the side; a valley cut off by the window is wider than it looks.
    const double delta = config_.sad_noise * npx + 0.25 * c0;
    Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
    int count = 0;
    bool cut = false;
    for (int yy = w.y; yy < w.y + w.height; ++yy)
      for (int xx = w.x; xx < w.x + w.width; ++xx) {
        if (s.at(xx, yy) > c0 + delta) continue;
        const Eigen::Vector2d d(xx - m.x, yy - m.y);
        spread += d * d.transpose();
        ++count;
        cut |= xx == w.x || xx == w.x + w.width - 1 || yy == w.y || yy == w.y + w.height - 1;
      }
    const double floor2 = config_.match_floor_px * config_.match_floor_px;
    Eigen::Matrix2d rm = spread / count * (cut ? 4.0 : 1.0) + Eigen::Matrix2d::Identity() * floor2;
    const Eigen::Vector2d z = Eigen::Vector2d(m.x, m.y) + sub + footprint_centre_offset(static_cast<int>(i)) + captures_[i].offset;
    const Eigen::Vector2d nu = z - filters_[i].x.head<2>();
    const Eigen::Matrix2d sm = filters_[i].P.topLeftCorner<2, 2>() + rm;
    if (nu.dot(sm.inverse() * nu) > config_.gate_sigmas * config_.gate_sigmas) continue;
    p.matched = true;
    p.match = z;
    kalman_update(filters_[i], z, rm);
    // The light here: least-squares gain between the template as captured (at its
    // capture's light) and the pixels it matched, aligned, so the black/white mix cancels.
    double ib = 0, bb = 0;
    for (int j = 0; j < t.size(); ++j)
      for (int k = 0; k < t.size(); ++k) {
        const double b = captures_[i].base[static_cast<std::size_t>(j * t.size() + k)] / captures_[i].light;
        ib += b * frame.at(m.x + k * t.mag_x(), m.y + j * t.mag_y());
        bb += b * b;
      }
    if (bb > 0) gains.push_back(ib / bb);
  }
  if (gains.size() >= 3) {
    std::nth_element(gains.begin(), gains.begin() + static_cast<std::ptrdiff_t>(gains.size() / 2), gains.end());
    pending_light_ = gains[gains.size() / 2];
  }
  // 5. The network: each point from the other points and the shape model.
  std::vector<Eigen::Vector2d> pos(n);
  std::vector<double> wt(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[i] = filters_[i].x.head<2>();
    wt[i] = 1.0 / std::max(1e-6, filters_[i].P.topLeftCorner<2, 2>().trace());
  }
  std::vector<Eigen::Vector2d> pred(n);
  std::vector<double> pred_var(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> w = wt;
    w[i] = 0;
    Eigen::Matrix3d h;
    if (!fit_homography(model_, pos, w, h)) continue;
    pred[i] = apply_homography(h, model_[i]);
    double mean_var = 0;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) mean_var += filters_[j].P.topLeftCorner<2, 2>().trace() / 2;
    mean_var /= static_cast<double>(n - 1);
    pred_var[i] = config_.network_sigma_px * config_.network_sigma_px + mean_var / static_cast<double>(n - 1) * 4;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (pred_var[i] > 0) kalman_update(filters_[i], pred[i], Eigen::Matrix2d::Identity() * pred_var[i]);
  sync_points();
  // 6. Re-capture templates whose view of the marker has changed, where the estimate is good.
  const int good = matched();
  if (good >= static_cast<int>(n) - 3) {
    const Eigen::Matrix3d h = homography();
    for (std::size_t i = 0; i < n; ++i) {
      const TrackedPoint& p = pts_[i];
      if (!p.matched || (p.match - p.position).norm() > config_.refresh_max_innovation_px) continue;
      double scale, rotation;
      local_affine(static_cast<int>(i), h, scale, rotation);
      const double drot = std::remainder(rotation - captures_[i].rotation, 2 * M_PI);
      // Magnification changes with hysteresis, so it does not flip at a boundary.
      const double mag = config_.patch_m * scale / config_.template_size;
      const bool remagnify = wanted_magnification(scale) != p.magnification && std::abs(mag - p.magnification) > 0.75;
      if (std::abs(drot) > config_.refresh_rotation_rad || std::abs(scale / captures_[i].scale - 1) > config_.refresh_scale ||
          remagnify)
        capture(static_cast<int>(i), frame, p.position);
    }
  }
  return good;
}

}  // namespace cleaning::vision
