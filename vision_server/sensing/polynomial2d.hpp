#pragma once
// A 2-D polynomial sum c_k u^a v^b (a + b <= degree) over image positions normalised to
// [-1, 1] across the image: the model of the lens's effect on the carpet's correlation
// values (the paper's Figure 3), fitted by least squares.
#include <vector>

#include <opencv2/core.hpp>

namespace cleaning::vision {

class Polynomial2D {
 public:
  Polynomial2D() = default;
  Polynomial2D(int degree, int image_width, int image_height, std::vector<double> coefficients);

  // Least-squares fit to values at image positions. Throws pal::Error if there are
  // fewer points than terms.
  static Polynomial2D fit(int degree, int image_width, int image_height, const std::vector<cv::Point2d>& at,
                          const std::vector<double>& values);
  static int terms(int degree) { return (degree + 1) * (degree + 2) / 2; }

  double operator()(double x, double y) const;
  int degree() const { return degree_; }
  int image_width() const { return w_; }
  int image_height() const { return h_; }
  const std::vector<double>& coefficients() const { return c_; }

 private:
  static void basis(int degree, double u, double v, double* out);
  int degree_ = 0;
  int w_ = 1, h_ = 1;
  std::vector<double> c_{1.0};
};

}  // namespace cleaning::vision
