#pragma once
// Orthotropic elastic damaging composite with a shock EOS: the seed's section 2.2, eqs (9)-(16)
// (Lukyanov's carbon/epoxy model, as used by the seed for the intermediate shield).
//
// Axes. The material file gives the ply constants in the laminate frame: 1 = in-plane reference
// (fibre) direction, 2 = in-plane transverse, 3 = through-thickness (ply normal). A [laminate]
// stacking (unidirectional, cross-ply, quasi-isotropic) is homogenised into one equivalent
// orthotropic medium (the seed: "each layer/weave ... represented by an equivalent volume"),
// with uniform in-plane strain and uniform out-of-plane stress through the plies (Sun & Li 1988,
// J. Compos. Mater. 22:629; exact for the membrane terms of classical lamination theory).
// Each particle works in its local axes (a, b, c), which coincide with the simulation axes
// (x, y, z) at zero angle and are turned about z by theta = layup_angle + mp.material_axis_angle:
//   2-D planar / axisymmetric (plate normal y):  (a, b, c) = laminate (1, 3, 2), c = out of plane
//                                                 or hoop; the lay-up angle turns the section.
//   3-D (plate normal z):                         (a, b, c) = laminate (1, 2, 3); the lay-up
//                                                 angle is the ply angle about the normal.
// load_material() does not know the dimension: the model defaults to 2-D and the core calls
// set_dimension(3) for 3-D runs. Damage fields: damage_x, _y, _z = normal damage along a, b, c;
// damage_xy, _xz, _yz = shear damage of the ab, ac, bc planes. In 2-D the seed's three
// parameters are (omega_x, omega_y, omega_xy) = (damage_x, damage_y, damage_xy); damage_z
// degrades the out-of-plane (plane strain) or hoop stress.
// Voigt order everywhere: (11, 22, 33, 12, 13, 23), engineering shear strains.
// Files: voigt.hpp (Voigt algebra), laminate.hpp (ply elasticity, eq (9), and the laminate's
// homogenisation), composite_kinetics.hpp (eqs (12), (14), (15)), composite_damage.cpp (the
// model: eqs (9)-(11), (13), (14), (16)), composite_damage_reader.cpp (its material sections).
//
// Equations (seed numbering):
//  (9)  orthotropic elasticity, in rate (hypo-elastic) form in the co-rotating local axes:
//           d(sigma_hat)/dt = C0 : D - dQ/dt I,
//       sigma_hat = stress of the undamaged medium ("effective stress"), D = rate of deformation
//       in local axes. The axes turn with the spin W about z (theta += spin angle, exact in 2-D),
//       so this is an objective (co-rotational) rate.
//  Shock EOS split (after Anderson et al. 1994, Comput. Mech. 15:201, orthotropic EOS coupling):
//       the Mie-Grueneisen EOS (rho0 c0 s Gamma0) supplies the non-linear and thermal part of the
//       volumetric response,   Q(rho, e) = p_MG(rho, e) - K0 ln(rho/rho0),   K0 = rho0 c0^2,
//       which is added isotropically to the linear orthotropic response, so that
//       sigma_hat = C0 : eps - Q I. Anderson replaces the Voigt bulk term K_V eps_v of C0 by
//       p_MG; that changes the small-strain stiffness by (K0 - K_V) I(x)I, and for CFRP
//       K0 = 4.8 GPa (Hugoniot intercept c0 = 1763 m/s) is far from K_V (~20 GPa): E1, nu12
//       would no longer be those of the laminate. Subtracting the EOS's own linear part instead
//       keeps C0 exact at small strain and the Hugoniot's curvature and Grueneisen term at high
//       pressure. Once the particle has failed the stress is the EOS pressure alone, i.e. the
//       isotropic Hugoniot; this is the two-wave picture (anisotropic elastic precursor, then an
//       isotropic damaged state) Lukyanov (arXiv:0911.4488) describes for carbon/epoxy. Verified:
//       symmetric plate impact on CFRP-AS4-3501-6 gives the Hugoniot pressure within 0.6 %.
//  (10)-(11) damage tensor, stiffness degraded row by row, C_(ij)kl = C0_(ij)kl (1 - omega_(ij)):
//           sigma_ij = (1 - omega_ij) (sigma_hat + C0 : eps_omega)_ij - delta_ij omega_ii p_c
//       (no sum), p_c = max(p_MG, 0). In tension and shear the whole row is degraded: uniaxial
//       moduli fall as (1 - omega_i), Poisson's ratios nu_ij are unchanged. Under compression the
//       EOS pressure is kept: as omega_ii -> 1 the normal stress tends to -p_MG, the state of a
//       failed particle, so damage never softens the bulk (shock) response of crushed material,
//       and failure is continuous with full damage in compression.
//  (12) fracture dissipation with the Onsager matrix A (symmetric positive semi-definite, checked
//       at load), d_F = omega_dot^T A omega_dot, i.e. in 2-D
//           d_F = A1111 w_x^2 + 2 A1122 w_x w_y + A2222 w_y^2 + 2 A1212 w_xy^2,
//       and in 3-D the same with the 33, 1133, 2233, 1313, 2323 terms. d_F >= 0 by construction.
//  (14) constitutive relation: the damage-rate term of (14),
//           eps_omega_k = (A omega)_k d(omega_dot_k)/d(sigma_k),   (engineering Voigt, local axes)
//           d(omega_dot_k)/d(sigma_k) = +B_t/(1-omega_k) (tension active), -B_c/(1-omega_k)
//           (compression active), sign(tau) B_s/(1-omega_k) (shear active), 0 otherwise,
//       acts only while a damage component grows; the calibration keeps it <= 5 % of strength.
//  (15) damage kinetics per component k, with the effective stress s = sigma_hat_k
//       (= sigma_k/(1 - omega_k) of the seed, without the eq (14) term, which depends on
//       omega_dot):
//           omega_dot_k = B_t (s - sigma_t)_+ + B_c (-sigma_c - s)_+          normal components
//           omega_dot_k = B_s (|s| - S)_+                                     shear components
//       Damage only grows; it is capped at kMaxDamage.
//  (16) failure: D^C = int d_F / rho dt >= D*^C  (mp.specific_dissipation). A failed particle is
//       debris: no tension, no shear: S = 0, p = max(p_MG(rho, e), 0), failed = true.
//
// Integration (per call, over in.dt; stable for any dt): sigma_hat is strain driven, so eq (15)
// does not depend on omega: omega_dot is a quadrature of the effective-stress path, integrated
// exactly for a stress varying linearly over the step (the start value is the stored state, the
// end value the elastic update). No sub-steps are needed and no instability is possible; a
// component that would pass the cap within the step is stopped at kMaxDamage.
// State: the core stores only the nominal stress (p, S). sigma_hat is recovered from it at the
// start of each step, sigma_hat_k = (sigma_k + omega_k p_c)/(1-omega_k) - (C0 : eps_omega)_k,
// where the set of active components of eq (14) is the consistent one (fixed point, <= 4
// passes). p_MG and Q at the start of the step use mp.density and mp.specific_internal_energy,
// which this model writes at the end of every step (the core keeps MaterialPoint between steps).
// Sound speed for the CFL condition: sqrt((lambda_max(C0) + max(0, rho c_MG^2 - K0)) / rho), with
// lambda_max the largest eigenvalue of C0 in Mandel form, which bounds every longitudinal wave
// modulus n.C.n (fibre direction ~ 9 km/s for AS4/3501-6); c_MG after failure.
//
// Units SI: moduli and thresholds Pa, B 1/(Pa s), A Pa s, D J/kg, angles rad.
// Limits: no rate dependence beyond the kinetics (15) (the seed's model has none: the B's set the
// dynamic overshoot above sigma_t, see the calibration in materials/README.md); in 3-D the axes
// follow only the spin about z (the stress itself is rotated with the full spin); thermal
// expansion is in the Grueneisen term only; no delamination as a separate mode (the 3 and 13/23
// components carry it); the elastic energy stored in e adds Gamma0 rho0 e to Q (< 1 % of the
// fibre strength at failure).
#include <toml++/toml.h>

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <vector>

#include "solver/materials/composite_kinetics.hpp"
#include "solver/materials/laminate.hpp"
#include "solver/materials/material_point.hpp"
#include "solver/materials/mie_gruneisen.hpp"
#include "solver/materials/voigt.hpp"

namespace sphield::solver {

struct CompositeDamageParams {
  MieGruneisen eos;
  OrthotropicElasticity ply;  // ply constants (laminate axes)
  Stacking stacking = Stacking::unidirectional;
  Mat6 stiffness = Mat6::Zero();             // C0 of the equivalent medium, laminate axes (Pa)
  std::array<DamageKinetics, 6> kinetics{};  // per Voigt component, laminate axes
  Mat6 onsager = Mat6::Zero();               // A (Pa s), laminate axes
  double critical_dissipation = 0;           // D*^C (J/kg)
  double specific_heat = 0;                  // J/kg/K
  double thermal_conductivity = 0;           // W/m/K
  double reference_temperature = 293;        // K (T = T_ref + e/c)
  double layup_angle = 0;                    // rad, about z (see the axes above)
  int dimension = 2;                         // 2 (planar, axisymmetric) or 3
  LaminaStrengths strengths;  // ply strengths (calibration input, not used by update)
};

/// Reads [elastic], [laminate], [strength], [damage], [dissipation], [failure], [thermal] of a
/// material file (strict; errors name file, key and line). Checks C0 positive definite and the
/// Onsager matrix symmetric positive semi-definite.
[[nodiscard]] CompositeDamageParams read_composite_damage_params(const toml::table& root,
                                                                 const std::filesystem::path& file,
                                                                 const MieGruneisen& eos,
                                                                 double layup_angle_rad);

/// Damage components of a MaterialPoint in Voigt order of the local axes (x, y, z, xy, xz, yz).
[[nodiscard]] Vec6 damage_vector(const MaterialPoint& mp);
void set_damage_vector(MaterialPoint& mp, const Vec6& omega);

class CompositeDamageModel {
 public:
  explicit CompositeDamageModel(CompositeDamageParams p);
  /// 2 (planar, axisymmetric: plate normal y) or 3 (plate normal z); see the axes above.
  void set_dimension(int dimension);
  /// Advances the stress, damage tensor, material angle, D^C and the failed flag over in.dt;
  /// writes mp.density and mp.specific_internal_energy; returns the CFL wave speed.
  double update(const StepInput& in, MaterialPoint& mp, Dissipation* dissipation = nullptr) const;
  [[nodiscard]] const CompositeDamageParams& params() const { return params_; }
  [[nodiscard]] double reference_density() const { return params_.eos.reference_density; }
  [[nodiscard]] double thermal_conductivity() const { return params_.thermal_conductivity; }
  [[nodiscard]] double specific_heat() const { return params_.specific_heat; }

  /// C0, eq (15) constants and A in the particle's local axes (a, b, c) at zero angle.
  [[nodiscard]] const Mat6& local_stiffness() const { return stiffness_; }
  [[nodiscard]] const std::array<DamageKinetics, 6>& local_kinetics() const { return kinetics_; }
  [[nodiscard]] const Mat6& local_onsager() const { return onsager_; }
  /// Q(rho, e) = p_MG(rho, e) - K0 ln(rho/rho0): the EOS part added to the linear response.
  [[nodiscard]] double eos_excess(double rho, double e) const;
  /// Effective stress (local axes, Voigt) from the nominal one, inverting eq (11) and (14);
  /// pressure = p_MG of the same state.
  [[nodiscard]] Vec6 effective_stress(const Vec6& nominal, const Vec6& omega,
                                      double pressure) const;
  /// Nominal stress (local axes, Voigt) of eq (11) and (14) from the effective one.
  [[nodiscard]] Vec6 nominal_stress(const Vec6& effective, const Vec6& omega,
                                    double pressure) const;

 private:
  void build_local_axes();
  [[nodiscard]] Vec6 damage_strain(const Vec6& effective, const Vec6& omega) const;

  CompositeDamageParams params_;
  Mat6 stiffness_ = Mat6::Zero();
  std::array<DamageKinetics, 6> kinetics_{};
  Mat6 onsager_ = Mat6::Zero();
  double max_wave_modulus_ = 0;
  double bulk_modulus_eos_ = 0;
};

}  // namespace sphield::solver
