#pragma once
// Monaghan (1992) artificial viscosity, for approaching pairs only (v_ij . x_ij < 0):
//   mu_ij = h_ij v_ij . x_ij / (r_ij^2 + 0.01 h_ij^2)
//   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij     (c_ij, rho_ij: pair means)
// It enters the momentum equation as -m_j Pi_ij grad_i W_ij and the energy equation with half
// its work, m_j Pi_ij v_ij . grad_i W_ij / 2, on each particle. Receding pairs: Pi_ij = 0.
// Axisymmetric (ring masses): Pi_ij / (2 pi r_bar). The pair's signal speed,
// v_sig = c_i + c_j - 3 v_ij . x_ij / r_ij, bounds the time step (Monaghan 1997).
#include <algorithm>
#include <cmath>

#include "solver/pair/axisymmetric.hpp"
#include "solver/pair/isa.hpp"
#include "solver/pair/records.hpp"

namespace sphield::solver::pair {

/// Pi_ij of the pair (a, b) with h_ij, r_ij^2 and vdotx = v_ab . x_ab; for an approaching pair
/// also raises vsig_a and vsig_b to the pair's signal speed.
template <int D, bool Axi>
SPHIELD_PAIR_KERNEL double artificial_viscosity(double alpha, double beta, const ForceRecord<D>& a,
                                                const ForceRecord<D>& b, double hij, double r2,
                                                double vdotx, double& vsig_a, double& vsig_b) {
  if (!(vdotx < 0)) return 0.0;
  // The two divisions (by r^2 + 0.01 h^2 and by rho_bar) folded into one reciprocal.
  const double cij = 0.5 * (a.sound_speed + b.sound_speed);
  const double den = r2 + 0.01 * hij * hij, rho_sum = a.density + b.density;
  const double inv = 1.0 / (den * rho_sum);
  const double mu = hij * vdotx * rho_sum * inv;
  double visc = (-alpha * cij * mu + beta * mu * mu) * 2.0 * den * inv;
  if constexpr (Axi) visc /= two_pi * 0.5 * (std::abs(a.x[0]) + std::abs(b.x[0]));
  const double vsig = a.sound_speed + b.sound_speed - 3.0 * vdotx / std::sqrt(r2);
  vsig_a = std::max(vsig_a, vsig);
  vsig_b = std::max(vsig_b, vsig);
  return visc;
}

}  // namespace sphield::solver::pair
