#pragma once
// The positive part of a symmetric tensor, sum over its eigenvalues l > 0 of l n n^T: the
// Gray-Monaghan-Swift artificial stress acts on it (R = -eps positive_part(sigma / rho^2)).
#include "solver/materials/material_point.hpp"

namespace sphield::solver {

/// dim 2: of the in-plane 2x2 block (closed form; the out-of-plane component does not enter the
/// 2-D pair sums, it comes out 0). dim 3: of the whole tensor (Eigen's direct 3x3 solver).
/// A compressed (negative semi-definite) tensor, most of an impact's particles, skips the
/// eigenvalues.
[[nodiscard]] Mat3 positive_part(const Mat3& s, int dim);

}  // namespace sphield::solver
