#pragma once
// Damage kinetics and fracture dissipation of the composite model (composite_damage.hpp): the
// seed's eq (15) per damage component, the damage-rate sensitivity of eq (14) and the
// dissipation d_F of eq (12) with the Onsager matrix A. Voigt order (11, 22, 33, 12, 13, 23).
#include "solver/materials/voigt.hpp"

namespace sphield::solver {

/// Largest damage a component reaches (the row keeps a thousandth of its stiffness, so the
/// effective stress stays recoverable from the nominal one).
inline constexpr double kMaxDamage = 0.999;

/// Eq (15) for one damage component.
struct DamageKinetics {
  double tensile_threshold = 0;      // sigma_t (Pa); shear components: S
  double compressive_threshold = 0;  // sigma_c (Pa); unused for shear
  double tensile_rate = 0;           // B_t (1/(Pa s)); shear: B_s
  double compressive_rate = 0;       // B_c (1/(Pa s)); unused for shear
  bool shear = false;
};

/// omega_dot of eq (15) at effective stress s (Pa).
[[nodiscard]] double damage_rate(const DamageKinetics& k, double s);
/// Exact integral of eq (15) over dt for an effective stress varying linearly from s0 to s1.
[[nodiscard]] double damage_increment(const DamageKinetics& k, double s0, double s1, double dt);
/// d(omega_dot)/d(sigma) of eq (14) at effective stress s and damage omega (0 when inactive).
[[nodiscard]] double damage_rate_sensitivity(const DamageKinetics& k, double s, double omega);
/// d_F = omega_dot^T A omega_dot, eq (12) (W/m^3).
[[nodiscard]] double fracture_dissipation(const Mat6& onsager, const Vec6& omega_dot);
/// Onsager matrix from the seed's tensor components (Pa s): normal couplings and the shear
/// terms, d_F = sum A_iijj w_i w_j + 2 A1212 w12^2 + 2 A1313 w13^2 + 2 A2323 w23^2.
[[nodiscard]] Mat6 onsager_matrix(double a1111, double a2222, double a3333, double a1122,
                                  double a1133, double a2233, double a1212, double a1313,
                                  double a2323);

}  // namespace sphield::solver
