// Kernel normalisation (eq 18) and gradient consistency of the particle approximation (eq 20-21).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "solver/kernels.hpp"

using sphield::core::KernelKind;
using sphield::solver::Kernel;

namespace {

// Integral of W over R^d by radial quadrature (midpoint rule, 20000 intervals on [0, 2h]).
double radial_integral(const Kernel& k, double h) {
  const int n = 20000;
  const double dr = 2.0 * h / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    const double shell = k.dimension() == 1   ? 2.0
                         : k.dimension() == 2 ? 2 * std::numbers::pi * r
                                              : 4 * std::numbers::pi * r * r;
    sum += k.value(r, h) * shell * dr;
  }
  return sum;
}

}  // namespace

TEST_CASE("kernels integrate to one in 1-D, 2-D and 3-D", "[unit][kernel]") {
  for (auto kind : {KernelKind::cubic_spline, KernelKind::wendland_c2}) {
    for (int d = 1; d <= 3; ++d) {
      const Kernel k(kind, d);
      // Midpoint quadrature error ~ 1e-9 at this resolution; 1e-6 leaves margin.
      CHECK(radial_integral(k, 0.37) == Approx(1.0).epsilon(1e-6));
      CHECK(k.value(2.0 * 0.37, 0.37) == 0.0);
      CHECK(k.value(0.1, 0.37) > 0.0);
    }
  }
}

TEST_CASE("kernel derivative matches a finite difference of the kernel", "[unit][kernel]") {
  for (auto kind : {KernelKind::cubic_spline, KernelKind::wendland_c2}) {
    for (int d = 1; d <= 3; ++d) {
      const Kernel k(kind, d);
      for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
        const double h = 0.8, r = q * h, eps = 1e-6;
        const double fd = (k.value(r + eps, h) - k.value(r - eps, h)) / (2 * eps);
        // Central difference error O(eps^2 W''') ~ 1e-11; relative 1e-6 is safe.
        CHECK(k.derivative(r, h) == Approx(fd).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("particle sums reproduce constants and linear gradients on lattices", "[unit][kernel]") {
  // On a regular lattice of spacing dx with h = 1.3 dx: sum_j V_j W_ij ~ 1 and
  // sum_j V_j (x_j - x_i) (x) grad_i W_ij ~ I (first-order consistency of eq 21).
  for (auto kind : {KernelKind::cubic_spline, KernelKind::wendland_c2}) {
    for (int d = 1; d <= 3; ++d) {
      const Kernel k(kind, d);
      const double dx = 1.0, h = 1.3 * dx;
      const double vol = std::pow(dx, d);
      double sum = 0, grad_xx = 0, grad_xy = 0;
      const int m = 4;
      for (int i = -m; i <= m; ++i)
        for (int j = (d >= 2 ? -m : 0); j <= (d >= 2 ? m : 0); ++j)
          for (int l = (d == 3 ? -m : 0); l <= (d == 3 ? m : 0); ++l) {
            const double x = i * dx, y = j * dx, z = l * dx;
            const double r = std::sqrt(x * x + y * y + z * z);
            sum += vol * k.value(r, h);
            if (r > 0) {
              const double f =
                  k.derivative(r, h) / r;  // grad_i W with x_i = 0: -x_j f... sign below
              grad_xx += vol * x * (-x * f);
              grad_xy += vol * x * (-y * f);
            }
          }
      // Lattice sums of smooth kernels at h = 1.3 dx are accurate to a few 1e-3 (cubic spline)
      // and ~1e-2 (Wendland C2, known for its larger zeroth-order error); 3 % bounds both.
      CHECK(sum == Approx(1.0).epsilon(0.03));
      CHECK(grad_xx == Approx(1.0).epsilon(0.03));
      CHECK(std::abs(grad_xy) < 1e-12);
    }
  }
}

TEST_CASE("axisymmetric ring sums reproduce the ring density", "[unit][kernel]") {
  // Ring masses m_j = 2 pi r_j rho dA with the 2-D kernel give rho~ = 2 pi r rho (generalised
  // density of the axisymmetric formulation) away from the axis.
  const Kernel k(KernelKind::wendland_c2, 2);
  const double dx = 1e-3, h = 1.3 * dx, rho = 2700;
  const double ri = 20.5 * dx, zi = 0;
  double eta = 0;
  for (int i = 0; i < 60; ++i)
    for (int j = -10; j <= 10; ++j) {
      const double r = (i + 0.5) * dx, z = j * dx;
      const double m = 2 * std::numbers::pi * r * rho * dx * dx;
      eta += m * k.value(std::hypot(r - ri, z - zi), h);
    }
  // Same lattice-sum accuracy as above (~1 %), bounded at 3 %.
  CHECK(eta == Approx(2 * std::numbers::pi * ri * rho).epsilon(0.03));
}
