#pragma once
// The temperature gradient and heat conduction between particles (the metals' eq 6 needs
// |grad T|^2 and the conductive heating -div q, q = -kappa grad T (eq 7);
// solver.heat_conduction).
//
//   grad T_i = sum_j V_j (T_j - T_i) grad_i W_ij        (the particle approximation, eq (20),
//                                                        of a gradient)
//   (de/dt)_i = sum_j m_j / (rho_i rho_j) k_ij (T_i - T_j) f_ij r_ij^2 / (r_ij^2 + 0.01 h_ij^2)
//
// with k_ij = 4 k_i k_j / (k_i + k_j) (Cleary & Monaghan 1999). The conduction term is
// antisymmetric in the pair (m_i de_i + m_j de_j = 0): it conserves energy, and heat flows
// from the hotter particle to the colder (f < 0). Axisymmetric: the ring-mass form
// m / (rho~_i rho~_j) 2 pi r_bar (rho~ = 2 pi r rho).
#include <cmath>

#include "solver/pair/axisymmetric.hpp"
#include "solver/pair/isa.hpp"
#include "solver/pair/kernel_factors.hpp"
#include "solver/pair/records.hpp"

namespace sphield::solver::pair {

/// What the conduction term reads from one particle.
struct ThermalPoint {
  double temperature;   // K
  double conductivity;  // W/(m K); 0: no conduction through this particle
  double density;       // kg/m^3
  double mass;          // kg
};

/// Both halves of the pair (p, q), p < q, of the temperature gradient (eq 20) and, where
/// both conduct, of the conduction heating (per unit mass): p's into sp, q's into sq.
template <int D, bool Axi>
SPHIELD_PAIR_KERNEL void heat_conduction_pair(const KinematicRecord<D>& a,
                                              const KinematicRecord<D>& b, const PairGeometry<D>& g,
                                              const ThermalPoint& tp, const ThermalPoint& tq,
                                              GradientSums<D>& sp, GradientSums<D>& sq) {
  const double vp = a.volume, vq = b.volume;
  const double dt = (tq.temperature - tp.temperature) * g.f;
  for (int d = 0; d < D; ++d) {
    sp.temperature_gradient[d] += vq * dt * g.dx[d];  // eq (20)
    sq.temperature_gradient[d] += vp * dt * g.dx[d];
  }
  const double kp = tp.conductivity, kq = tq.conductivity;
  if (kp > 0 && kq > 0) {
    // eq (7): -div q with q = -kappa grad T, in the pairwise (Cleary-Monaghan) form.
    const double kij = 4.0 * kp * kq / (kp + kq);
    double w = kij * (tp.temperature - tq.temperature) * g.f * g.r2 /
               ((g.r2 + 0.01 * g.hij * g.hij) * tp.density * tq.density);
    if constexpr (Axi) {
      const double rp = std::abs(a.x[0]), rq = std::abs(b.x[0]);
      w *= 0.5 * (rp + rq) / (two_pi * rp * rq);
    }
    sp.conduction += tq.mass * w;
    sq.conduction -= tp.mass * w;
  }
}

}  // namespace sphield::solver::pair
