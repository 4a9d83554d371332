#pragma once
// The velocity gradient (seed eq 21) and its Randles-Libersky (1996) normalisation.
//
//   L_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij                                    eq (21)
//   B_i = -sum_j V_j x_ij (x) grad_i W_ij,  L_i <- L_i B_i^-1 (gradient_correction)
//
// (The seed writes eq 21 with grad W_ij taken with respect to x_j, hence its minus sign.)
// Continuity and the smoothing-length rate follow from it per particle (drho/dt = -rho tr L,
// dh/dt = h div v / d: Simulation::update_materials), not from pair sums of their own.
// Axisymmetric runs add the hoop component L_tt = v_r / r_eff.
#include <Eigen/Core>
#include <Eigen/LU>

#include "solver/materials/material_point.hpp"
#include "solver/pair/axisymmetric.hpp"
#include "solver/pair/isa.hpp"
#include "solver/pair/kernel_factors.hpp"
#include "solver/pair/records.hpp"

namespace sphield::solver::pair {

/// Both halves of the pair (p, q), p < q, of eq (21) (and, with Correct, of B): p's terms into
/// sp, q's into sq. (v_q - v_p) f dx is the same seen from q (both factors change sign), so
/// V_q of it goes to p and V_p to q.
template <int D, bool Correct>
SPHIELD_PAIR_KERNEL void velocity_gradient_pair(const KinematicRecord<D>& a,
                                                const KinematicRecord<D>& b,
                                                const PairGeometry<D>& g, GradientSums<D>& sp,
                                                GradientSums<D>& sq) {
  const double vp = a.volume, vq = b.volume;
  for (int i = 0; i < D; ++i) {
    const double dv = (b.v[i] - a.v[i]) * g.f;
    for (int k = 0; k < D; ++k) {
      const double u = dv * g.dx[k];
      sp.L[i][k] += vq * u;  // eq (21)
      sq.L[i][k] += vp * u;
      if constexpr (Correct) {
        const double w = g.dx[i] * g.f * g.dx[k];
        sp.B[i][k] -= vq * w;
        sq.B[i][k] -= vp * w;
      }
    }
  }
}

/// A particle's velocity gradient from its completed sums (2-D and axisymmetric: the in-plane
/// block). With Correct, the Randles & Libersky (1996) normalisation L = L_raw B^-1, exact for
/// linear velocity fields on any particle arrangement (free surfaces, stretched lattices), and
/// C = B^-T, the corrected kernel gradient's factor (C grad W); where B is near-singular
/// (isolated debris particles) the raw estimate is kept and C = I.
template <int D, bool Correct>
SPHIELD_PAIR_KERNEL Mat3 velocity_gradient(const GradientSums<D>& s, Mat3* correction) {
  Mat3 Li = Mat3::Zero();
  if constexpr (Correct) {
    Eigen::Matrix<double, D, D> Lr, Bm;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) {
        Lr(a, b) = s.L[a][b];
        Bm(a, b) = s.B[a][b];
      }
    Mat3 C = Mat3::Identity();  // the corrected kernel gradient C grad (C = B^-T)
    if (Bm.determinant() > 0.2) {
      const Eigen::Matrix<double, D, D> Binv = Bm.inverse();
      Lr = (Lr * Binv).eval();
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) C(a, b) = Binv(b, a);
    }
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) Li(a, b) = Lr(a, b);
    if (correction) *correction = C;
  } else {
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) Li(a, b) = s.L[a][b];
  }
  return Li;
}

/// Axisymmetric hoop component L_tt = v_r / r_eff.
SPHIELD_PAIR_KERNEL double hoop_velocity_gradient(double v_r, double r, double h0) {
  return v_r / ring_radius(r, h0);
}

}  // namespace sphield::solver::pair
