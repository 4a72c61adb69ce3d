// SPH smoothing kernels in 2D (the SPH kernel slot, -sph_kernel): the cubic spline (Monaghan & Lattanzio
// 1985; the paper's, with h = 1.3 dx) and Wendland's C2 (Wendland 1995; Dehnen & Aly 2012 for its use in
// SPH), both with support 2h and normalised so that the integral of W over the plane is 1.
#pragma once
#include <Eigen/Dense>
#include <cmath>

namespace dcflow::sph {

enum class KernelType { CubicSpline = 0, WendlandC2 = 1 };

class Kernel {
public:
  Kernel(KernelType type, double h);
  double Support() const { return 2 * h_; }
  double H() const { return h_; }
  // Inline: they are called for every pair of every sum (out of line they took 15 % of a dam break's time).
  double W(double r) const {
    const double q = r / h_;
    if (q >= 2) return 0;
    if (type_ == KernelType::CubicSpline) {
      if (q < 1) return sigma_ * (1 - 1.5 * q * q + 0.75 * q * q * q);
      const double a = 2 - q;
      return sigma_ * 0.25 * a * a * a;
    }
    const double a = 1 - 0.5 * q;
    return sigma_ * a * a * a * a * (2 * q + 1);
  }
  double DWdr(double r) const {
    const double q = r / h_;
    if (q >= 2) return 0;
    if (type_ == KernelType::CubicSpline) {
      if (q < 1) return sigma_ / h_ * (-3 * q + 2.25 * q * q);
      const double a = 2 - q;
      return -sigma_ / h_ * 0.75 * a * a;
    }
    const double a = 1 - 0.5 * q;
    return -sigma_ / h_ * 5 * q * a * a * a;
  }
  // Gradient with respect to x_a of W(|x_a - x_b|), given x_ab = x_a - x_b: (x_ab / r) dW/dr.
  void Grad(double xab, double yab, double *gx, double *gy) const {
    const double r = std::sqrt(xab * xab + yab * yab);
    if (r <= 0 || r >= 2 * h_) {
      *gx = *gy = 0;
      return;
    }
    const double f = DWdr(r) / r;
    *gx = f * xab, *gy = f * yab;
  }

private:
  KernelType type_;
  double h_, sigma_;
};

// Kernel gradient correction (Bonet & Lok 1999): L_a = (sum_b V_b (x_b - x_a) (x) grad_a W_ab)^-1, so that
// sum_b V_b (f_b - f_a) L_a grad_a W_ab is exactly grad f for a linear f. Raw kernel sums on a lattice with
// h = 1.3 dx miss that by ~1 % (cubic spline) to ~3 % (Wendland C2): tests/unit/test_sph_kernel.cpp.
Eigen::Matrix2d GradientCorrection(const Kernel &k, double xa, double ya, const double *xb, const double *yb,
                                   const double *Vb, int n);

} // namespace dcflow::sph
