#include "vision_server/server/top_marker.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "pal/core/error.hpp"
#include "pal/core/params.hpp"

namespace cleaning::vision {

TopMarker TopMarker::from_params(pal::Params& p, const std::string& prefix) {
  TopMarker m;
  m.length_m = p.get<double>(prefix + ".length_m", m.length_m);
  m.width_m = p.get<double>(prefix + ".width_m", m.width_m);
  m.height_m = p.get<double>(prefix + ".height_m", m.height_m);
  if (!(m.length_m > 0.02) || !(m.width_m > 0.02) || !(m.height_m >= 0))
    throw pal::Error("{}: marker length_m {} and width_m {} must be > 0.02 m and height_m {} >= 0", p.where(prefix), m.length_m,
                     m.width_m, m.height_m);
  return m;
}

std::array<Eigen::Vector2d, TopMarker::kPoints> TopMarker::points() const {
  const double hx = length_m / 2, hy = width_m / 2;
  return {Eigen::Vector2d(hx, hy), {hx, -hy}, {-hx, -hy}, {-hx, hy}, {hx / 3, hy},
          {-hx / 3, hy},           {hx / 3, -hy}, {-hx / 3, -hy}, {hx, 0}, {-hx, 0}};
}

std::array<Eigen::Vector2d, 4> TopMarker::corners() const {
  const auto p = points();
  return {p[0], p[1], p[2], p[3]};
}

Eigen::Vector2d in_joh_frame(const PlanarPose& pose, const Eigen::Vector2d& q) {
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  return {pose.x + c * q.x() - s * q.y(), pose.y + s * q.x() + c * q.y()};
}

std::optional<Eigen::Vector2d> MarkerGeometry::project(const PlanarPose& pose, const Eigen::Vector2d& q) const {
  const Eigen::Vector2d j = in_joh_frame(pose, q);
  return camera_.project(Eigen::Vector3d(j.x(), j.y(), marker_.height_m));
}

std::array<std::optional<Eigen::Vector2d>, TopMarker::kPoints> MarkerGeometry::expected_points(const PlanarPose& pose) const {
  std::array<std::optional<Eigen::Vector2d>, TopMarker::kPoints> out;
  const auto pts = marker_.points();
  for (int i = 0; i < TopMarker::kPoints; ++i) out[static_cast<std::size_t>(i)] = project(pose, pts[static_cast<std::size_t>(i)]);
  return out;
}

std::optional<Eigen::Vector2d> MarkerGeometry::to_plane(const Eigen::Vector2d& px) const {
  const Eigen::Vector3d r = camera_.ray(px);
  const Eigen::Vector3d o = camera_.lens_position();
  const double dz = marker_.height_m - o.z();
  if (r.z() * dz <= 1e-9) return std::nullopt;  // the ray never reaches the plane
  const double t = dz / r.z();
  return Eigen::Vector2d(o.x() + t * r.x(), o.y() + t * r.y());
}

PlanarPose rigid_fit(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to, const std::vector<double>& w) {
  Eigen::Vector2d cf(0, 0), ct(0, 0);
  double sw = 0;
  for (std::size_t i = 0; i < from.size(); ++i) cf += w[i] * from[i], ct += w[i] * to[i], sw += w[i];
  cf /= sw;
  ct /= sw;
  double sdot = 0, scross = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector2d a = from[i] - cf, b = to[i] - ct;
    sdot += w[i] * a.dot(b);
    scross += w[i] * (a.x() * b.y() - a.y() * b.x());
  }
  const double th = std::atan2(scross, sdot);
  const double c = std::cos(th), s = std::sin(th);
  const Eigen::Vector2d t = ct - Eigen::Vector2d(c * cf.x() - s * cf.y(), s * cf.x() + c * cf.y());
  return {t.x(), t.y(), th};
}

MarkerPoseFit MarkerGeometry::fit(const std::vector<Eigen::Vector2d>& model, const std::vector<Eigen::Vector2d>& image,
                                  const std::vector<Eigen::Matrix2d>& covs, const std::vector<bool>& use) const {
  MarkerPoseFit out;
  std::vector<Eigen::Vector2d> from, to;
  std::vector<Eigen::Vector2d> img;
  std::vector<Eigen::Matrix2d> info;
  std::vector<double> w;
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (!use[i]) continue;
    const auto p = to_plane(image[i]);
    if (!p) continue;
    from.push_back(model[i]);
    to.push_back(*p);
    img.push_back(image[i]);
    info.push_back(covs[i].inverse());
    w.push_back(1.0 / std::max(1e-6, covs[i].trace()));
  }
  out.used = static_cast<int>(from.size());
  if (out.used < 3) return out;
  PlanarPose pose = rigid_fit(from, to, w);
  // Gauss-Newton on the weighted reprojection error (numerical Jacobian).
  auto residuals = [&](const PlanarPose& q, Eigen::VectorXd& r) {
    r.resize(static_cast<Eigen::Index>(2 * from.size()));
    for (std::size_t i = 0; i < from.size(); ++i) {
      const auto p = project(q, from[i]);
      if (!p) return false;
      r.segment<2>(static_cast<Eigen::Index>(2 * i)) = *p - img[i];
    }
    return true;
  };
  Eigen::Matrix3d jtwj = Eigen::Matrix3d::Identity();
  for (int it = 0; it < 8; ++it) {
    Eigen::VectorXd r0;
    if (!residuals(pose, r0)) return out;
    Eigen::MatrixXd j(r0.size(), 3);
    const double d[3] = {1e-4, 1e-4, 1e-4};
    for (int k = 0; k < 3; ++k) {
      PlanarPose a = pose, b = pose;
      double* pa = k == 0 ? &a.x : k == 1 ? &a.y : &a.heading;
      double* pb = k == 0 ? &b.x : k == 1 ? &b.y : &b.heading;
      *pa += d[k];
      *pb -= d[k];
      Eigen::VectorXd ra, rb;
      if (!residuals(a, ra) || !residuals(b, rb)) return out;
      j.col(k) = (ra - rb) / (2 * d[k]);
    }
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < from.size(); ++i) {
      const auto ji = j.middleRows<2>(static_cast<Eigen::Index>(2 * i));
      h += ji.transpose() * info[i] * ji;
      g += ji.transpose() * info[i] * r0.segment<2>(static_cast<Eigen::Index>(2 * i));
    }
    const Eigen::Vector3d step = -h.ldlt().solve(g);
    if (!step.allFinite()) return out;
    pose.x += step.x();
    pose.y += step.y();
    pose.heading += step.z();
    jtwj = h;
    if (step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-5) break;
  }
  Eigen::VectorXd r;
  if (!residuals(pose, r)) return out;
  out.rms_px = std::sqrt(r.squaredNorm() / static_cast<double>(from.size()));
  out.pose = pose;
  out.pose.heading = std::remainder(pose.heading, 2 * M_PI);
  out.cov = jtwj.inverse();
  out.valid = out.cov.allFinite();
  return out;
}

}  // namespace cleaning::vision
