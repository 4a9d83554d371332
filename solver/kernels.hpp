#pragma once
// SPH smoothing kernels (seed eqs 17-20): cubic B-spline (Monaghan & Lattanzio 1985) and
// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 normalisation), both with compact support
// r < 2h, normalised to unit integral in 1-D, 2-D and 3-D. The 2-D axisymmetric formulation
// uses the 2-D kernel in the (r, z) half plane with ring masses (see solver/simulation.hpp).
//   q = r / h,  W(r, h) = sigma_d / h^d * f(q),  dW/dr = sigma_d / h^(d+1) * f'(q)
#include <cmath>
#include <numbers>

#include "core/case.hpp"

namespace sphield::solver {

inline constexpr double kernel_support = 2.0;  // W = 0 for r >= 2h

class Kernel {
 public:
  Kernel(core::KernelKind kind, int dim)
      : kind_(kind), dim_(dim), sigma_(normalisation(kind, dim)) {}

  [[nodiscard]] core::KernelKind kind() const { return kind_; }
  [[nodiscard]] int dimension() const { return dim_; }
  [[nodiscard]] double sigma() const { return sigma_; }

  /// Shape f(q) without normalisation.
  [[nodiscard]] double shape(double q) const {
    if (q >= 2.0) return 0.0;
    if (kind_ == core::KernelKind::cubic_spline) return cubic_shape(q);
    if (dim_ == 1) {
      const double t = 1.0 - 0.5 * q;
      return t * t * t * (1.5 * q + 1.0);
    }
    return wendland_shape(q);
  }
  /// df/dq.
  [[nodiscard]] double shape_derivative(double q) const {
    if (q >= 2.0) return 0.0;
    if (kind_ == core::KernelKind::cubic_spline) return cubic_shape_derivative(q);
    if (dim_ == 1) {
      const double t = 1.0 - 0.5 * q;
      return -3.0 * q * t * t;  // d/dq[(1-q/2)^3 (1.5q+1)]
    }
    return wendland_shape_derivative(q);
  }
  // The shapes for 0 <= q < 2 (Wendland: its 2-D / 3-D form), branch-free: the pair passes
  // evaluate them in vectorised batches, bit for bit as shape() and shape_derivative().
  [[nodiscard]] static double cubic_shape(double q) {
    const double t = 2.0 - q;
    return q < 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q : 0.25 * t * t * t;
  }
  [[nodiscard]] static double cubic_shape_derivative(double q) {
    const double t = 2.0 - q;
    return q < 1.0 ? -3.0 * q + 2.25 * q * q : -0.75 * t * t;
  }
  [[nodiscard]] static double wendland_shape(double q) {
    const double t = 1.0 - 0.5 * q, t2 = t * t;
    return t2 * t2 * (2.0 * q + 1.0);
  }
  [[nodiscard]] static double wendland_shape_derivative(double q) {
    const double t = 1.0 - 0.5 * q;
    return -5.0 * q * t * t * t;
  }
  [[nodiscard]] double value(double r, double h) const {
    return sigma_ / std::pow(h, dim_) * shape(r / h);
  }
  [[nodiscard]] double derivative(double r, double h) const {
    return sigma_ / std::pow(h, dim_ + 1) * shape_derivative(r / h);
  }

  [[nodiscard]] static double normalisation(core::KernelKind kind, int dim) {
    using std::numbers::pi;
    if (kind == core::KernelKind::cubic_spline) {
      return dim == 1 ? 2.0 / 3.0 : dim == 2 ? 10.0 / (7.0 * pi) : 1.0 / pi;
    }
    return dim == 1 ? 5.0 / 8.0 : dim == 2 ? 7.0 / (4.0 * pi) : 21.0 / (16.0 * pi);
  }

 private:
  core::KernelKind kind_;
  int dim_;
  double sigma_;
};

}  // namespace sphield::solver
