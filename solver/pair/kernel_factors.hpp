#pragma once
// The kernel factors of a pair (i, j): the smoothing kernel W (solver/kernels.hpp, seed eqs
// 17-19) at h_ij = (h_i + h_j) / 2 and r_ij = |x_i - x_j|, as the pair terms use it:
//   grad_i W_ij = f x_ij,  f = W'(r_ij, h_ij) / r_ij   (x_ij = x_i - x_j),
// zero outside the compact support r_ij >= 2 h_ij, and the Gray-Monaghan-Swift artificial
// stress factor f^n = (W(r_ij) / W(dp))^4 (dp: the initial particle spacing).
#include <cmath>
#include <cstdint>

#include "solver/kernels.hpp"
#include "solver/pair/isa.hpp"
#include "solver/pair/records.hpp"

namespace sphield::solver::pair {

/// A pair inside the kernel support: separation x_p - x_q, its square, h_pq and the factors.
template <int D>
struct PairGeometry {
  double dx[D];
  double r2;
  double hij;
  double f;   // grad_p W_pq = f dx
  double fn;  // artificial stress factor (W / W(dp))^4; 0 where not asked for
};

/// The kernel factors of the pair (a, b): false outside the kernel support (and for r = 0).
/// inv_q0 = 1 / shape(1 / smoothing_length_factor), the kernel shape at the initial spacing.
template <int D>
SPHIELD_PAIR_KERNEL bool kernel_factors(const Kernel& kernel, double inv_q0, bool artificial_stress,
                                        const KinematicRecord<D>& a, const KinematicRecord<D>& b,
                                        PairGeometry<D>& g) {
  g.r2 = 0;
  for (int d = 0; d < D; ++d) {
    g.dx[d] = a.x[d] - b.x[d];
    g.r2 += g.dx[d] * g.dx[d];
  }
  g.hij = 0.5 * (a.h + b.h);
  // eq (17): W = 0 for |x_ij| >= k h with k = 2 (compact support).
  if (g.r2 >= 4.0 * g.hij * g.hij || g.r2 == 0.0) return false;
  // 1/h and 1/r from one division.
  const double r = std::sqrt(g.r2);
  const double inv_hr = 1.0 / (g.hij * r);
  const double inv_h = r * inv_hr, q = r * inv_h;
  double hpow = inv_h;
  for (int d = 0; d < D; ++d) hpow *= inv_h;
  // grad = f dx; eq (18): sigma_d normalises W to unit integral (Kernel::normalisation).
  g.f = kernel.sigma() * hpow * kernel.shape_derivative(q) * (g.hij * inv_hr);
  g.fn = 0;
  if (artificial_stress) {
    const double w = kernel.shape(q) * inv_q0;
    const double w2 = w * w;
    g.fn = w2 * w2;
  }
  return true;
}

/// The kernel factors of a run of candidates cand[0, m) (partners of `me` in rec), branch-free
/// so that the loop vectorises (the AVX2 build evaluates four candidates per instruction): f
/// and h_ij for those inside the support, f = 0 marking the rest, and fn. The same operations
/// as kernel_factors() (the kernel's branch-free shapes, Wendland's 2-D / 3-D form), so the
/// factors are the same to the bit.
template <int D, bool Wendland>
SPHIELD_PAIR_KERNEL void kernel_factor_batch(double sigma, double inv_q0,
                                             const KinematicRecord<D>& me,
                                             const KinematicRecord<D>* rec,
                                             const std::uint32_t* cand, std::uint32_t m, double* bf,
                                             double* bh, double* bfn) {
#pragma omp simd
  for (std::uint32_t t = 0; t < m; ++t) {
    const KinematicRecord<D>& b = rec[cand[t]];
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      const double dd = me.x[d] - b.x[d];
      r2 += dd * dd;
    }
    const double hij = 0.5 * (me.h + b.h);
    // eq (17) as kernel_factors (a NaN distance stays in, and is caught by the health check).
    const bool inside = !(r2 >= 4.0 * hij * hij) & (r2 != 0.0);
    const double r = std::sqrt(inside ? r2 : hij * hij);
    const double inv_hr = 1.0 / (hij * r);
    const double inv_h = r * inv_hr, q = r * inv_h;
    double hpow = inv_h;
    for (int d = 0; d < D; ++d) hpow *= inv_h;
    const double dshape =
        Wendland ? Kernel::wendland_shape_derivative(q) : Kernel::cubic_shape_derivative(q);
    const double shape = Wendland ? Kernel::wendland_shape(q) : Kernel::cubic_shape(q);
    const double w = shape * inv_q0, w2 = w * w;
    bf[t] = inside ? sigma * hpow * dshape * (hij * inv_hr) : 0.0;
    bh[t] = hij;
    bfn[t] = w2 * w2;  // artificial stress factor (unused without it)
  }
}

}  // namespace sphield::solver::pair
