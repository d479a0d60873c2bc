#include "vision_server/sensing/polynomial2d.hpp"

#include <Eigen/Dense>

#include "pal/core/error.hpp"

namespace cleaning::vision {

Polynomial2D::Polynomial2D(int degree, int image_width, int image_height, std::vector<double> coefficients)
    : degree_(degree), w_(image_width), h_(image_height), c_(std::move(coefficients)) {
  if (degree < 0 || degree > 8) throw pal::Error("polynomial: degree must be 0..8, got {}", degree);
  if (static_cast<int>(c_.size()) != terms(degree))
    throw pal::Error("polynomial: degree {} needs {} coefficients, got {}", degree, terms(degree), c_.size());
  if (w_ <= 0 || h_ <= 0) throw pal::Error("polynomial: image size must be positive, got {}x{}", w_, h_);
}

void Polynomial2D::basis(int degree, double u, double v, double* out) {
  int k = 0;
  for (int total = 0; total <= degree; ++total)
    for (int b = 0; b <= total; ++b) {
      double t = 1.0;
      for (int i = 0; i < total - b; ++i) t *= u;
      for (int i = 0; i < b; ++i) t *= v;
      out[k++] = t;
    }
}

double Polynomial2D::operator()(double x, double y) const {
  const double u = 2.0 * x / w_ - 1.0, v = 2.0 * y / h_ - 1.0;
  double b[45];
  basis(degree_, u, v, b);
  double s = 0;
  for (std::size_t k = 0; k < c_.size(); ++k) s += c_[k] * b[k];
  return s;
}

Polynomial2D Polynomial2D::fit(int degree, int image_width, int image_height, const std::vector<cv::Point2d>& at,
                               const std::vector<double>& values) {
  const int n = terms(degree);
  if (at.size() != values.size()) throw pal::Error("polynomial fit: {} positions but {} values", at.size(), values.size());
  if (static_cast<int>(at.size()) < n)
    throw pal::Error("polynomial fit: degree {} needs at least {} points, got {}", degree, n, at.size());
  Eigen::MatrixXd a(at.size(), n);
  Eigen::VectorXd y(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    double b[45];
    basis(degree, 2.0 * at[i].x / image_width - 1.0, 2.0 * at[i].y / image_height - 1.0, b);
    for (int k = 0; k < n; ++k) a(static_cast<Eigen::Index>(i), k) = b[k];
    y(static_cast<Eigen::Index>(i)) = values[i];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(y);
  return Polynomial2D(degree, image_width, image_height, std::vector<double>(c.data(), c.data() + n));
}

}  // namespace cleaning::vision
