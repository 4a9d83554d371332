#pragma once
// The ring radius of the axisymmetric (ring-mass) terms (solver/simulation.hpp): a particle's
// ring terms use r_eff = max(r, h0 / 4), which keeps particles driven onto the axis (reflected
// there) from producing unbounded sigma / (2 pi r rho^2), v_r / r or sigma_tt / (rho r).
#include <algorithm>
#include <numbers>

#include "solver/pair/isa.hpp"

namespace sphield::solver::pair {

inline constexpr double two_pi = 2.0 * std::numbers::pi;

/// r_eff = max(r, h0 / 4) for a particle at radius r with initial smoothing length h0.
SPHIELD_PAIR_KERNEL double ring_radius(double r, double h0) { return std::max(r, 0.25 * h0); }

}  // namespace sphield::solver::pair
