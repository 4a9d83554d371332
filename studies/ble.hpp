#pragma once
// Empirical ballistic limit equations (BLEs): the critical projectile diameter d_c at which the
// rear wall of a shield fails (perforation or detached spall of the rear wall), as a function of
// the projectile density, its speed V and its angle θ from the shield normal (V_n = V cos θ).
// Used for the starting bracket of the bisection on diameter and drawn beside simulated curves.
//
// Interface in SI (m, kg/m^3, m/s, Pa, rad; areal densities in kg/m^2). The equations are
// published in cm, g/cm^3, km/s and ksi; the conversions happen inside (1 ksi = 1000 lbf/in^2 =
// 6.894757 MPa, the exact value; published tables round it to 6.895 MPa).
// Worked numbers (computed from the published equations) are the tests' reference values:
// tests/studies/test_ble.cpp.
//
// Published BLEs classify only about three quarters of real tests correctly (73 % on the
// pyBLOSSUM Whipple database): a simulation is judged against test data, not
// against the equation.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace sphield::studies {

/// Ballistic regime of a BLE at one (V, θ): the low-velocity (ballistic, projectile intact),
/// intermediate (fragmentation / partial melt, interpolated) and hypervelocity (melt /
/// vaporisation) branches.
enum class BleRegime { ballistic, intermediate, hypervelocity };
[[nodiscard]] std::string_view to_string(BleRegime regime);

// ---------------------------------------------------------------------------------------------
// Christiansen Whipple BLE (Christiansen 1993, Int. J. Impact Eng. 14:145, eqs 9-12;
// NASA/TM-2009-214785 eqs 4-23 to 4-26). Units of the formulas: cm, g/cm^3, km/s, ksi.
//   tb bumper thickness, tw rear-wall thickness, S standoff (rear face of the bumper to the front
//   face of the rear wall), ρp projectile and ρb bumper density, σ rear-wall yield stress.
//   V_n <= 3:  d_c = [ (tw (σ/40)^0.5 + tb) / (0.6 (cos θ)^(5/3) ρp^0.5 V^(2/3)) ]^(18/19)
//   V_n >= 7:  d_c = 3.918 tw^(2/3) ρp^(-1/3) ρb^(-1/9) (V cos θ)^(-2/3) S^(1/3) (σ/70)^(1/3)
//   3 < V_n < 7 (linear in V_n between the two, as published):
//     d_c = [ (tw (σ/40)^0.5 + tb) / (1.248 ρp^0.5 cos θ) ]^(18/19) (1.75 - V_n/4)
//         + 1.071 tw^(2/3) ρp^(-1/3) ρb^(-1/9) S^(1/3) (σ/70)^(1/3) (V_n/4 - 0.75)
//   θ > 65°: d_c(θ) = d_c(65°) (the equations are not valid for grazing impact).
// The published intermediate constants 1.248 = 0.6·3^(2/3) and 1.071 = 3.918·7^(-2/3) are
// rounded (1.24805 and 1.07069 exactly), so d_c jumps by 3.6e-5 (relative) at V_n = 3 and by
// 2.9e-4 at V_n = 7; the tests' worked numbers use the published constants (they reproduce
// Christiansen's table to the last printed digit), and so does this code.
// Secondary transcriptions that print (cos θ)^(5/6) and ρp^(-1/9) for 5/3 and ρb are wrong.
struct WhippleShield {
  double bumper_thickness_m = 0;
  double bumper_density_kg_m3 = 0;
  double standoff_m = 0;  // rear of bumper to front of rear wall
  double rear_wall_thickness_m = 0;
  double rear_wall_yield_pa = 0;  // σ, e.g. 57 ksi for 2219-T87
};

/// Whipple critical diameter (m). Throws std::invalid_argument for non-positive inputs or
/// |θ| >= 90°.
[[nodiscard]] double whipple_critical_diameter(const WhippleShield& shield,
                                               double projectile_density_kg_m3, double velocity_m_s,
                                               double angle_rad);
[[nodiscard]] BleRegime whipple_regime(double velocity_m_s, double angle_rad);

/// Christiansen 1993 sizing (design) equations 7-8, for a shield that just stops a projectile
/// of diameter d at V_n >= 7 km/s:
///   tb = c_b d ρp/ρb  (c_b = 0.25 for S/d < 30, 0.20 otherwise)
///   tw = 0.16 d^0.5 (ρp ρb)^(1/6) M^(1/3) V_n S^(-0.5) (70/σ)^0.5,  M projectile mass (g)
/// Inverse check (computed): d 1 cm, ρ 2.7, S 10 cm, V_n 7, σ 70 ksi -> tb 0.2500 cm,
/// tw 0.5535 cm, and whipple_critical_diameter() of that shield is 1.0001 cm.
struct WhippleSizing {
  double bumper_thickness_m = 0;
  double rear_wall_thickness_m = 0;
};
[[nodiscard]] WhippleSizing whipple_sizing(double projectile_diameter_m,
                                           double projectile_density_kg_m3,
                                           double bumper_density_kg_m3, double standoff_m,
                                           double normal_velocity_m_s, double rear_wall_yield_pa);

// ---------------------------------------------------------------------------------------------
// Stuffed Whipple (Nextel/Kevlar) BLE (NASA/TM-2009-214785 eqs 4-48 to 4-50). Units as above,
// m_b in g/cm^2.
//   V >= 6.5 (cos θ)^(-0.75):
//     d_c = K_H (tw ρw)^(1/3) ρp^(-1/3) V^(-1/3) (cos θ)^(-0.5) S^(2/3) (σ/40)^(1/6)
//   V <= 2.6 (cos θ)^(-0.5):
//     d_c = 2.35 V^(-2/3) (cos θ)^(-4/3) ρp^(-0.5) (tw (σ/40)^0.5 + 0.37 m_b)
//   between: linear interpolation in V between the two boundary velocities. No 65° cutoff.
//   K_H = 0.6 for a blanket (Nextel + Kevlar) of 25-35 % of the shield mass, 0.45 for 10-15 %.
//   m_b = areal density of bumper + Nextel + Kevlar + MLI.
// Worked numbers (computed; they match pyBLOSSUM's reference sheet): bumper 0.2 cm 2219-T87
// (ρ 2.851), Nextel 0.4039 + Kevlar 0.4039 g/cm^2, S 11.43 cm, wall 0.48 cm 2219-T87 (360 MPa),
// ρp 2.8, K_H 0.6: d_c(1, 3, 5, 7, 10 km/s; 0°) = 1.48622, 0.84319, 1.12900, 1.31058, 1.16367 cm.
struct StuffedWhippleShield {
  double areal_density_kg_m2 = 0;  // m_b: bumper + blanket + MLI
  double standoff_m = 0;           // S: rear of the bumper to front of the rear wall
  double rear_wall_thickness_m = 0;
  double rear_wall_density_kg_m3 = 0;
  double rear_wall_yield_pa = 0;
  double k_h = 0.6;  // 0.6 (blanket 25-35 % of shield mass) or 0.45 (10-15 %)
};
[[nodiscard]] double stuffed_whipple_critical_diameter(const StuffedWhippleShield& shield,
                                                       double projectile_density_kg_m3,
                                                       double velocity_m_s, double angle_rad);
[[nodiscard]] BleRegime stuffed_whipple_regime(double velocity_m_s, double angle_rad);

// ---------------------------------------------------------------------------------------------
// ESA triple-wall BLE (NASA/TM-2009-214785 eq 4-51, IADC coefficients). Units as above.
//   d_c = [ (tw + K2 tb^μ ρb^ϑ2) / (K1 ρp^β V^γ (cos θ)^ξ ρw^κ S^δ ρb^ϑ1) ]^(1/λ)
//   V_n < 3: K1 = 0.312 (40/σ)^0.5, K2 = 1.667 K1, λ 1.056, β 0.5, γ 2/3, κ 0, δ 0, ξ 5/3,
//            ϑ1 0, ϑ2 0, μ 1
//   V_n > 7: K1 = 0.107 (70/σ)^0.5, K2 0, λ 1.5, β 0.5, γ 1, κ 0, δ -0.5, ξ 1, ϑ1 0.167,
//            ϑ2 0, μ 0
//   3 <= V_n <= 7: linear interpolation in V_n between the two at V_n = 3 and V_n = 7.
//   tb is all bumpers together; ρb their (mean) density; S the overall standoff from the rear of
//   the first bumper to the front of the rear wall.
struct TripleWallShield {
  double bumper_thickness_m = 0;  // sum of all bumpers
  double bumper_density_kg_m3 = 0;
  double standoff_m = 0;
  double rear_wall_thickness_m = 0;
  double rear_wall_density_kg_m3 = 0;  // enters with κ = 0 (kept for the record)
  double rear_wall_yield_pa = 0;
};
[[nodiscard]] double triple_wall_critical_diameter(const TripleWallShield& shield,
                                                   double projectile_density_kg_m3,
                                                   double velocity_m_s, double angle_rad);
[[nodiscard]] BleRegime triple_wall_regime(double velocity_m_s, double angle_rad);

// ---------------------------------------------------------------------------------------------
/// One of the three, chosen by a study ("whipple" | "stuffed_whipple" | "triple_wall").
using BleModel = std::variant<WhippleShield, StuffedWhippleShield, TripleWallShield>;
[[nodiscard]] std::string ble_name(const BleModel& model);
[[nodiscard]] double critical_diameter(const BleModel& model, double projectile_density_kg_m3,
                                       double velocity_m_s, double angle_rad);
[[nodiscard]] BleRegime regime(const BleModel& model, double velocity_m_s, double angle_rad);
/// Source and validity text of a model, for reports and study.json.
[[nodiscard]] std::string ble_source(const BleModel& model);

/// One input of a model as it is evaluated (study.json's ble.parameters): the struct field's
/// name, its value in SI, the unit of that value and what it is.
struct BleParameter {
  std::string name;  // "bumper_thickness", "rear_wall_yield", "k_h", ...
  double value = 0;  // SI
  std::string unit;  // "m", "kg/m^3", "kg/m^2", "Pa", "1"
  std::string description;
};
/// Every parameter of the model's struct, in declaration order (the projectile density is the
/// study's and is not among them).
[[nodiscard]] std::vector<BleParameter> ble_parameters(const BleModel& model);

/// Where a model is defined as this library evaluates it (the functions above throw outside)
/// and where its regimes meet. The boundaries are in normal velocity V cos θ (whipple,
/// triple_wall) or in impact velocity V with an angle factor (stuffed_whipple); at θ = 0 both
/// are V. regime_boundaries() gives them in V at one angle.
struct BleValidity {
  std::string velocity_measure;            // "normal_velocity" | "velocity"
  double min_velocity_m_s = 0;             // exclusive: V > 0
  double max_angle_deg = 90;               // exclusive: |θ| < 90°
  std::optional<double> angle_cutoff_deg;  // whipple: 65, above it d_c(65°) is used
  double ballistic_max_m_s = 0;            // the ballistic branch up to here, at θ = 0
  double hypervelocity_min_m_s = 0;        // the hypervelocity branch from here, at θ = 0
  std::string boundaries;                  // the boundaries as formulas of θ (km/s)
};
[[nodiscard]] BleValidity ble_validity(const BleModel& model);

/// The regime boundaries at angle θ as impact velocities V (m/s): the ballistic branch ends at
/// .first, the hypervelocity branch starts at .second, interpolation between. Throws
/// std::invalid_argument for |θ| >= 90°.
[[nodiscard]] std::pair<double, double> regime_boundaries(const BleModel& model, double angle_rad);

/// Unit conversions at the equations' boundary.
inline constexpr double pa_per_ksi = 6.894757293168361e6;

}  // namespace sphield::studies
