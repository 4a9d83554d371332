#pragma once
// Contact between bodies: a pair of particles of different bodies exchanges only compressive
// pressure (no tension, no shear), so separating bodies do not stick, plus the artificial
// viscosity. Each particle carries its contact pressure term -max(p, 0) / rho^2 (axisymmetric:
// / (2 pi r_eff), the ring-mass form); the pair's force on p is
//   dv_p/dt = m_q (-Pi_pq + c_p + c_q) grad_p W_pq,
// equal and opposite on q, and each side does the work of its own pressure:
//   de_p/dt = m_q (Pi_pq v_pq . grad / 2 - c_p v_pq . grad).
#include <algorithm>

#include "solver/pair/isa.hpp"
#include "solver/pair/momentum_energy.hpp"
#include "solver/pair/records.hpp"

namespace sphield::solver::pair {

/// A particle's contact pressure term -max(p, 0) ring_scale / rho^2 (ring_scale: 1, or
/// axisymmetric 1 / (2 pi r_eff) with r_eff = ring_radius(|r|, h0), the same for the particle
/// and its mirror ghost).
SPHIELD_PAIR_KERNEL double contact_pressure(double pressure, double density, double ring_scale) {
  const double pc = -std::max(pressure, 0.0);
  return pc * ring_scale / (density * density);
}

/// Both halves of the contact pair (p, q) of different bodies: p's terms into sp, q's into sq.
/// visc = Pi_pq, visc_work = Pi_pq v_pq . grad / 2.
template <int D>
SPHIELD_PAIR_KERNEL void contact_pair(const ForceRecord<D>& a, const ForceRecord<D>& b,
                                      const PairKinematics<D>& k, double visc, double visc_work,
                                      ForceSums<D>& sp, ForceSums<D>& sq, double own_sign = 1.0) {
  const double* grad = k.grad;
  // own_sign: -1 across the axis of an axisymmetric run, in the radial equation only
  // (momentum_energy.hpp).
  double own_work = 0;  // p's own pressure term : v_pq (x) grad
  double dvg = 0;
  for (int d = 0; d < D; ++d) {
    const double own = d == 0 ? own_sign * a.contact_pressure : a.contact_pressure;
    const double c = own + b.contact_pressure;
    sp.acc[d] += b.mass * (-visc * grad[d] + c * grad[d]);
    sq.acc[d] += a.mass * (visc * grad[d] - c * grad[d]);
    dvg += k.dv[d] * grad[d];
    own_work += a.contact_pressure * k.dv[d] * grad[d];
  }
  // Across the axis the signed radial term's change of force does work on v_p,r alone, which
  // the internal energy takes back (kinetic + internal energy exact, momentum_energy.hpp).
  if (own_sign < 0) own_work -= 2.0 * a.contact_pressure * grad[0] * a.v[0];
  sp.de += b.mass * (visc_work - own_work);
  sq.de += a.mass * (visc_work - b.contact_pressure * dvg);
}

}  // namespace sphield::solver::pair
