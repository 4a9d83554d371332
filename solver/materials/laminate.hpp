#pragma once
// Orthotropic elasticity of a ply and the homogenisation of a laminate into one equivalent
// orthotropic medium (composite_damage.hpp): the seed's eq (9) extended to 3-D, and equal-
// thickness plies at given angles about the plate normal (axis 3) averaged with uniform
// in-plane strain and uniform out-of-plane stress (Sun & Li 1988, J. Compos. Mater. 22:629;
// exact for the membrane terms of classical lamination theory).
#include <vector>

#include "solver/materials/voigt.hpp"

namespace sphield::solver {

/// Ply (or equivalent-medium) engineering constants in laminate axes (Pa, -).
/// nu_ij = -eps_j / eps_i under uniaxial stress sigma_i (so nu_ij / E_i = nu_ji / E_j).
struct OrthotropicElasticity {
  double young_1 = 0, young_2 = 0, young_3 = 0;
  double shear_12 = 0, shear_13 = 0, shear_23 = 0;
  double poisson_12 = 0, poisson_13 = 0, poisson_23 = 0;
};

/// Compliance S (eps = S sigma, Voigt, engineering shear), eq (9) extended to 3-D.
[[nodiscard]] Mat6 orthotropic_compliance(const OrthotropicElasticity& e);
/// C0 = S^-1; throws std::invalid_argument if the constants are not positive definite.
[[nodiscard]] Mat6 orthotropic_stiffness(const OrthotropicElasticity& e);
/// Equivalent stiffness of equal-thickness plies at the given angles about axis 3
/// (uniform in-plane strain, uniform out-of-plane stress; Sun & Li 1988).
[[nodiscard]] Mat6 laminate_stiffness(const Mat6& ply, const std::vector<double>& ply_angles_rad);

enum class Stacking { unidirectional, cross_ply, quasi_isotropic };
/// Ply angles of a stacking (rad): {0}, {0, 90 deg}, {0, 45, -45, 90 deg}.
[[nodiscard]] std::vector<double> ply_angles(Stacking s);

/// Quasi-static strengths of the ply (Pa), reference data for the calibration tool.
struct LaminaStrengths {
  double tensile_1 = 0, compressive_1 = 0;  // Xt, Xc
  double tensile_2 = 0, compressive_2 = 0;  // Yt, Yc
  double tensile_3 = 0, compressive_3 = 0;  // Zt, Zc
  double shear_12 = 0, shear_13 = 0, shear_23 = 0;
};

}  // namespace sphield::solver
