#pragma once
// The momentum equation (seed eq 22) and its exact energy partner, per pair; with P = sigma~ /
// rho~^2 (tension positive; axisymmetric: the ring-mass generalised stress) and grad =
// grad_i W_ij:
//
//   dv_i/dt = sum_j m_j (P_i + P_j - Pi_ij I + f_ij^n (R_i + R_j)) . grad            eq (22)
//   de_i/dt = -sum_j m_j (P_i - Pi_ij I / 2 + f_ij^n (R_i + R_j) / 2) : (v_ij (x) grad)
//
// Pi_ij: artificial_viscosity.hpp; f^n (R_i + R_j): artificial_stress.hpp. Both halves of a
// pair are equal and opposite (m_i dv_i + m_j dv_j = 0) and the energy rates are the exact
// partner of the forces (kinetic + internal energy change only by time-integration error).
//
// force_correction: the virtual-power partner of the corrected velocity gradient
// L_i = sum_j V_j v_ji (x) C_i grad_ij, F_i = sum_j V_i V_j (sigma_i C_i + sigma_j C_j) grad_ij
// (still antisymmetric, so momentum is conserved), and de_i = sigma_i : L_i / rho_i over the
// same pairs. Per unit mass of i, with V sigma = m P rho~: m_j (P_i C_i rho~_i / rho~_j +
// P_j C_j rho~_j / rho~_i) grad. The particle's own stress then acts only through the strain it
// was computed from; the plain (P_i + P_j) form adds P_i sum_j m_j grad, which at a free
// surface is O(h / H) of a bent plate's stiffness. Artificial stress and viscosity keep the
// plain form.
//
// Axisymmetric runs add the hoop terms per particle: a_r += -sigma_tt / (rho r_eff),
// de/dt += sigma_tt v_r / (rho r_eff). They cancel the ring geometry of the pair sum, whose P_i
// part is sigma_i / (2 pi r_i rho_i^2) sum_j m_j grad W_ij with ring masses m_j = 2 pi r_j
// rho_j A_j: (sigma_i / (rho_i r_i)) sum_j A_j r_j grad W_ij, which is sigma_i / (rho_i r_i)
// e_r (plus the free-surface term) only if the images across the axis, at r_j < 0, count with
// their signed ring mass. Their stored mass is the source's, 2 pi |r_j| rho A_j, so particle i's
// pair with an image across the axis takes i's own term with own_sign = -1 (the image's P_j
// term, m_j sigma_j / (2 pi |r_j| rho_j^2) = A_j sigma_j / rho_j, does not depend on the sign).
// Only the radial equation takes the sign: in the axial one sum_j A_j |r_j| d_z W_ij vanishes
// for a uniform field either way, and the unsigned form keeps the axial momentum exactly (the
// pairs (i, image of j) and (j, image of i) cancel). With +1 a uniform stress moved the rows
// next to the axis (a block compressed 5 %: 18, 33 and 9 m/s in the first three rows after 10
// steps; with the sign 1.5, 0.5 and 2.7 m/s), and in a 7 km/s sphere-on-plate impact the
// projectile's axis row came out of the release with no radial speed and flew as one rod along
// the axis (its whole length within 0.5 mm of the axis at the rear wall) while the next row
// spread at 270 m/s.
#include "solver/materials/material_point.hpp"
#include "solver/pair/artificial_stress.hpp"
#include "solver/pair/axisymmetric.hpp"
#include "solver/pair/isa.hpp"
#include "solver/pair/records.hpp"

namespace sphield::solver::pair {

/// The relative kinematics of the pair (p, q): x_pq, v_pq, grad_p W = f x_pq, r^2, v_pq . x_pq.
template <int D>
struct PairKinematics {
  double dx[D];
  double dv[D];
  double grad[D];
  double r2;
  double vdotx;
};

template <int D>
SPHIELD_PAIR_KERNEL PairKinematics<D> pair_kinematics(const ForceRecord<D>& a,
                                                      const ForceRecord<D>& b, double f) {
  PairKinematics<D> k;
  k.r2 = 0;
  k.vdotx = 0;
  for (int d = 0; d < D; ++d) {
    k.dx[d] = a.x[d] - b.x[d];
    k.dv[d] = a.v[d] - b.v[d];
    k.r2 += k.dx[d] * k.dx[d];
    k.vdotx += k.dv[d] * k.dx[d];
  }
  for (int d = 0; d < D; ++d) k.grad[d] = f * k.dx[d];
  return k;
}

/// Both halves of eq (22) and the energy partner for the pair (p, q) of one body: p's terms
/// into sp, q's into sq. visc = Pi_pq, visc_work = Pi_pq v_pq . grad / 2 (per unit mass of the
/// partner), fn the artificial stress factor.
/// own_sign = -1 for a pair (p, q) whose q is p's partner's image across the axis of an
/// axisymmetric run (see the header: the ring mass of p's own term is signed there, in the
/// radial equation); q's half is then a ghost's and discarded.
template <int D>
SPHIELD_PAIR_KERNEL void momentum_energy_pair(const ForceRecord<D>& a, const ForceRecord<D>& b,
                                              const PairKinematics<D>& k, double fn, double visc,
                                              double visc_work, ForceSums<D>& sp, ForceSums<D>& sq,
                                              double own_sign = 1.0) {
  constexpr auto sym = sym_index<D>;
  const double* grad = k.grad;
  const double* dv = k.dv;
  // Artificial stress only where one of the two carries it (most of an elastic plate: none).
  const bool with_r = (a.has_artificial_stress | b.has_artificial_stress) != 0;
  double r_work = 0;  // fn (R_p + R_q) : v_pq (x) grad
  double s[D];
  double pp_work = 0, pq_work = 0;  // P_p : v_pq (x) grad, P_q : v_pq (x) grad
  double own_radial = 0;            // (P_p . grad)_r, across the axis only
  for (int i = 0; i < D; ++i) {
    double t = -visc * grad[i];
    for (int m = 0; m < D; ++m) {
      const int c = sym(i, m);
      const double own = i == 0 ? own_sign * a.P[c] : a.P[c];  // the radial row: signed
      double S = own + b.P[c];                                 // eq (22)
      if (i == 0 && own_sign < 0) own_radial += a.P[c] * grad[m];
      if (with_r) {
        const double rs = artificial_stress(fn, a.R[c], b.R[c]);
        S += rs;
        r_work += rs * dv[i] * grad[m];
      }
      t += S * grad[m];
      const double vg = dv[i] * grad[m];
      pp_work += a.P[c] * vg;
      pq_work += b.P[c] * vg;
    }
    s[i] = t;
  }
  for (int i = 0; i < D; ++i) {
    sp.acc[i] += b.mass * s[i];
    sq.acc[i] -= a.mass * s[i];
  }
  // Energy: exact partner of the momentum equation, -P_p : m_q v_pq (x) grad (q: mirror); across
  // the axis the signed radial term changes p's force by -2 m_q (P_p . grad)_r, whose work on
  // v_p,r the internal energy takes back, so kinetic + internal energy stay exact.
  pp_work -= 2.0 * own_radial * a.v[0];
  sp.de += b.mass * (visc_work - 0.5 * r_work - pp_work);
  sq.de += a.mass * (visc_work - 0.5 * r_work - pq_work);
}

/// The force_correction form of momentum_energy_pair: Cp, Cq the particles' correction
/// matrices C = B^-T (velocity_gradient.hpp), vol_p, vol_q their volumes m / rho~.
template <int D>
SPHIELD_PAIR_KERNEL void corrected_momentum_energy_pair(
    const ForceRecord<D>& a, const ForceRecord<D>& b, const PairKinematics<D>& k, double fn,
    double visc, double visc_work, const Mat3& Cp, const Mat3& Cq, double vol_p, double vol_q,
    ForceSums<D>& sp, ForceSums<D>& sq) {
  constexpr auto sym = sym_index<D>;
  const double* grad = k.grad;
  const double* dv = k.dv;
  const double mp = a.mass, mq = b.mass;
  const bool with_r = (a.has_artificial_stress | b.has_artificial_stress) != 0;
  double r_work = 0;                                 // fn (R_p + R_q) : v_pq (x) grad
  const double ratio = (mp * vol_q) / (vol_p * mq);  // rho~_p / rho~_q
  double gp[D], gq[D];
  for (int i = 0; i < D; ++i) {
    gp[i] = 0;
    gq[i] = 0;
    for (int m = 0; m < D; ++m) {
      gp[i] += Cp(i, m) * grad[m];
      gq[i] += Cq(i, m) * grad[m];
    }
  }
  // p: weights m_q rho~_p / rho~_q on P_p C_p, m_q rho~_q / rho~_p on P_q C_q; q: the mirror.
  const double wpp = mq * ratio, wpq = mq / ratio, wqq = mp / ratio, wqp = mp * ratio;
  double pp_work = 0, pq_work = 0;  // P_p : v_pq (x) C_p grad, P_q : v_pq (x) C_q grad
  for (int i = 0; i < D; ++i) {
    double s = 0, t = 0;
    for (int m = 0; m < D; ++m) {
      const int c = sym(i, m);
      s += a.P[c] * gp[m];
      t += b.P[c] * gq[m];
      pp_work += a.P[c] * dv[i] * gp[m];
      pq_work += b.P[c] * dv[i] * gq[m];
    }
    double r_force = 0;
    if (with_r)
      for (int m = 0; m < D; ++m) {
        const double rs = artificial_stress(fn, a.R[sym(i, m)], b.R[sym(i, m)]);
        r_force += rs * grad[m];
        r_work += rs * dv[i] * grad[m];
      }
    sp.acc[i] += wpp * s + wpq * t + mq * (r_force - visc * grad[i]);  // eq (22), corrected
    sq.acc[i] -= wqq * t + wqp * s + mp * (r_force - visc * grad[i]);
  }
  // de: sigma_p : L_p / rho_p over the pair (the mirror for q), viscosity and R work.
  sp.de += mq * (visc_work - 0.5 * r_work) - wpp * pp_work;
  sq.de += mp * (visc_work - 0.5 * r_work) - wqq * pq_work;
}

/// Axisymmetric hoop terms of a particle with hoop stress sigma_tt (tension positive) at
/// radius r: a_r += -sigma_tt / (rho r_eff), de/dt += sigma_tt v_r / (rho r_eff).
SPHIELD_PAIR_KERNEL void hoop_terms(double sigma_tt, double density, double r, double h0,
                                    double v_r, double& a_r, double& de) {
  const double r_eff = ring_radius(r, h0);
  a_r += -sigma_tt / (density * r_eff);
  de += sigma_tt * v_r / (density * r_eff);
}

}  // namespace sphield::solver::pair
