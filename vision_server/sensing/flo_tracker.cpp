#include "vision_server/sensing/flo_tracker.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "pal/core/error.hpp"

namespace cleaning::vision {
namespace {

std::vector<Eigen::Vector2d> model_points(const MarkerModel& m) {
  const auto p = m.points();
  return {p.begin(), p.end()};
}

Eigen::Matrix3d yaw(double h) {
  Eigen::Matrix3d r;
  r << std::cos(h), -std::sin(h), 0, std::sin(h), std::cos(h), 0, 0, 0, 1;
  return r;
}

}  // namespace

FloTracker::FloTracker(const CameraModel& camera, const MarkerModel& marker, const NetworkConfig& config, Isa isa)
    : camera_(camera), marker_(marker), network_(model_points(marker), config, isa) {
  camera_.validate("flo tracker camera");
  marker_.validate("flo tracker marker");
}

std::array<std::optional<Eigen::Vector2d>, MarkerModel::kPoints> FloTracker::expected_points(double x, double y,
                                                                                            double heading) const {
  std::array<std::optional<Eigen::Vector2d>, MarkerModel::kPoints> out;
  const auto pts = marker_.points();
  for (int i = 0; i < MarkerModel::kPoints; ++i)
    out[static_cast<std::size_t>(i)] =
        camera_.project(yaw(heading) * marker_.point_in_flo(pts[static_cast<std::size_t>(i)]) + Eigen::Vector3d(x, y, 0));
  return out;
}

void FloTracker::initialise(const GrayView& frame, double x, double y, double heading) {
  std::vector<Eigen::Vector2d> img;
  const auto e = expected_points(x, y, heading);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!e[i] || e[i]->x() < 0 || e[i]->y() < 0 || e[i]->x() >= frame.width || e[i]->y() >= frame.height)
      throw pal::Error("flo tracker: marker point {} is not in the image for Flo at ({:.2f}, {:.2f}, {:.2f} rad)", i, x, y,
                       heading);
    img.push_back(*e[i]);
  }
  network_.initialise(frame, img);
}

void FloTracker::initialise(const GrayView& frame, const std::vector<Eigen::Vector2d>& image_points) {
  network_.initialise(frame, image_points);
}

bool FloTracker::solve(const std::vector<Eigen::Vector2d>& pts, const std::vector<bool>& use, Eigen::Vector3d& xyh,
                       double* rms) const {
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  const auto model = marker_.points();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (use[i]) {
      obj.emplace_back(model[i].x(), model[i].y(), 0.0);
      img.emplace_back(pts[i].x(), pts[i].y());
    }
  if (obj.size() < 4) return false;
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(obj, img, camera_.camera_matrix(), camera_.distortion(), rvec, tvec, false, cv::SOLVEPNP_IPPE))
    return false;
  cv::Mat rm;
  cv::Rodrigues(rvec, rm);
  Eigen::Matrix3d r_cm;
  Eigen::Vector3d t_cm;
  cv::cv2eigen(rm, r_cm);
  cv::cv2eigen(tvec, t_cm);
  // Marker -> camera -> robot, then Flo = marker composed with the mounting's inverse.
  const Eigen::Matrix3d r_rc = camera_.robot_from_camera();
  const Eigen::Matrix3d r_rm = r_rc * r_cm;
  const Eigen::Vector3d t_rm = r_rc * t_cm + camera_.lens_position();
  const Eigen::Matrix3d r_rf = r_rm * marker_.flo_from_marker_rotation().transpose();
  const Eigen::Vector3d t_rf = t_rm - r_rf * marker_.flo_from_marker_translation();
  xyh = {t_rf.x(), t_rf.y(), std::atan2(r_rf(1, 0), r_rf(0, 0))};
  if (rms) {
    std::vector<cv::Point2d> back;
    cv::projectPoints(obj, rvec, tvec, camera_.camera_matrix(), camera_.distortion(), back);
    double s = 0;
    for (std::size_t i = 0; i < back.size(); ++i) s += std::pow(cv::norm(back[i] - img[i]), 2);
    *rms = std::sqrt(s / static_cast<double>(back.size()));
  }
  return xyh.allFinite();
}

FloPose FloTracker::pose_from_points(const std::vector<Eigen::Vector2d>& pts, const std::vector<Eigen::Matrix2d>& covs,
                                     const std::vector<bool>& use) const {
  FloPose p;
  for (bool u : use) p.n_used += u;
  Eigen::Vector3d xyh;
  if (!solve(pts, use, xyh, &p.reprojection_rms_px)) return p;
  p.valid = true;
  p.x = xyh.x();
  p.y = xyh.y();
  p.heading = xyh.z();
  // Covariance: numerical Jacobian of the pose in the image points, times their covariances.
  const double d = 0.25;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!use[i]) continue;
    Eigen::Matrix<double, 3, 2> j;
    for (int k = 0; k < 2; ++k) {
      std::vector<Eigen::Vector2d> a = pts, b = pts;
      a[i](k) += d;
      b[i](k) -= d;
      Eigen::Vector3d pa, pb;
      if (!solve(a, use, pa, nullptr) || !solve(b, use, pb, nullptr)) return p;
      Eigen::Vector3d diff = pa - pb;
      diff.z() = std::remainder(diff.z(), 2 * M_PI);
      j.col(k) = diff / (2 * d);
    }
    p.cov += j * covs[i] * j.transpose();
  }
  return p;
}

FloPose FloTracker::update(const GrayView& frame) {
  const int matched = network_.update(frame);
  std::vector<Eigen::Vector2d> pts;
  std::vector<Eigen::Matrix2d> covs;
  std::vector<bool> use;
  const double lim = network_.config().confident_px;
  for (const TrackedPoint& t : network_.points()) {
    pts.push_back(t.position);
    covs.push_back(t.cov);
    use.push_back(t.matched && t.cov.trace() / 2 < lim * lim);  // found in this frame (flo_track.cpp)
  }
  FloPose p = pose_from_points(pts, covs, use);
  p.n_matched = matched;
  return p;
}

}  // namespace cleaning::vision
