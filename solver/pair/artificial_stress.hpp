#pragma once
// Gray, Monaghan & Swift (2001) artificial stress against the tensile instability: each
// particle carries R_i = -eps positive_part(sigma_i / rho_i^2) (Simulation::update_materials;
// solver.artificial_stress_epsilon), and a pair adds
//   f_ij^n (R_i + R_j),  f_ij = W(r_ij) / W(dp),  n = 4
// to its stress sum P_i + P_j in the momentum equation (momentum_energy.hpp), with the energy
// partner -f^n (R_i + R_j) : v_ij (x) grad W / 2 on each side. f^n comes from kernel_factors().
#include "solver/pair/isa.hpp"

namespace sphield::solver::pair {

/// One component of the pair's artificial stress f^n (R_a + R_b).
SPHIELD_PAIR_KERNEL double artificial_stress(double fn, double r_a, double r_b) {
  return fn * (r_a + r_b);
}

}  // namespace sphield::solver::pair
