#include "sph/kernel.hpp"
#include <cmath>

namespace dcflow::sph {

Kernel::Kernel(KernelType type, double h) : type_(type), h_(h) {
  // 2D normalisations: 10 / (7 pi h^2) for the cubic spline, 7 / (4 pi h^2) for Wendland C2 on q = r/h < 2.
  sigma_ = type == KernelType::CubicSpline ? 10.0 / (7.0 * M_PI * h * h) : 7.0 / (4.0 * M_PI * h * h);
}

Eigen::Matrix2d GradientCorrection(const Kernel &k, double xa, double ya, const double *xb, const double *yb,
                                   const double *Vb, int n) {
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  for (int b = 0; b < n; ++b) {
    double gx, gy;
    k.Grad(xa - xb[b], ya - yb[b], &gx, &gy);
    const Eigen::Vector2d d(xb[b] - xa, yb[b] - ya), g(gx, gy);
    m += Vb[b] * g * d.transpose(); // (grad W) (x) (x_b - x_a): symmetric for a radial kernel
  }
  // A particle with too few neighbours (a free surface corner) keeps the raw gradient.
  return std::fabs(m.determinant()) > 1e-6 ? Eigen::Matrix2d(m.inverse()) : Eigen::Matrix2d::Identity();
}

} // namespace dcflow::sph
