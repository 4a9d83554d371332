#pragma once
// 1-D flyer-plate spall test with the metal_damage model (seed eqs 1-8), for calibrating the
// damage constants against measured spall strengths.
//
// Method: a Lagrangian finite-difference hydrocode in uniaxial strain (von Neumann-Richtmyer
// staggered grid, leapfrog, linear + quadratic artificial viscosity q). Each cell calls
// MetalDamageModel::update with L = diag(du/dx, 0, 0), exactly as the SPH core does, so the
// constitutive response is the library's. Energy: de = (sigma_xx - q) D_xx dt / rho with
// sigma_xx = -p + S_xx. Flyer and target are separate meshes joined by a no-tension contact
// (the interface opens when the contact stress would be tensile).
//
// Outputs: the target's free-surface velocity history u_fs(t), the spall strength from its
// pull-back sigma_spall = 0.5 rho0 c0 (u_max - u_min) (c0: the EOS's bulk sound speed, the
// acoustic pull-back formula of the plate-impact tests), the peak pressure p and longitudinal
// stress -sigma_xx at a gauge at the target's mid-plane, the release strain rate at the spall plane
// and the damage state.
#include <string>
#include <vector>

#include "solver/materials/metal_damage.hpp"

namespace sphield::calibration {

struct FlyerPlateSetup {
  solver::MetalDamageParams material;
  double flyer_thickness = 2e-3;   // m
  double target_thickness = 4e-3;  // m
  double impact_velocity = 300.0;  // m/s
  double cell_size = 10e-6;        // m
  double end_time = 0;             // s; 0 = 1.6 x (target + flyer transit times at c0) + margin
  double cfl = 0.4;
  double q_linear = 0.2, q_quadratic = 1.5;  // artificial viscosity coefficients
};

struct FlyerPlateResult {
  std::vector<double> time, free_surface_velocity;   // s, m/s
  std::vector<double> gauge_pressure, gauge_stress;  // Pa, p and -sigma_xx at the gauge
  double peak_pressure = 0;  // Pa, mean pressure p at the gauge (target mid-plane)
  double peak_stress = 0;    // Pa, longitudinal stress -sigma_xx at the gauge
  double max_free_surface_velocity = 0, pullback_minimum = 0;  // m/s
  double spall_strength = 0;           // Pa, 0.5 rho0 c0 (u_max - u_min); 0 if no pull-back seen
  double strain_rate = 0;              // 1/s, (du_fs/dt)/(2 c0) over the pull-back
  double max_tension = 0;              // Pa, largest -p reached anywhere (after the impact)
  double max_volume_damage = 0;        // omega at the spall plane
  double spall_plane = 0;              // m, distance of the most damaged cell from the impact face
  double spall_plane_dissipation = 0;  // J/kg, D at the spall plane
  double bulk_dissipation = 0;         // J/kg, largest D at least 0.5 mm away from the spall plane
  double fracture_heat_ratio =
      0;  // int Lambda1 omega_dot^2 dt / int sigma omega_dot dt, spall plane
  int failed_cells = 0;
  double energy_error = 0;  // relative change of kinetic + internal energy
};

[[nodiscard]] FlyerPlateResult simulate_flyer_plate(const FlyerPlateSetup& setup);

/// Pull-back analysis of a free-surface velocity history sampled uniformly in time: fills
/// max_free_surface_velocity, pullback_minimum, spall_strength and strain_rate of r. The spall
/// signal is where the velocity, after falling by more than 5 % of its peak, first stops falling
/// for 30 ns; spall_strength stays 0 without one or when the release ends below 10 % of the peak.
void analyse_pullback(const std::vector<double>& time, const std::vector<double>& velocity,
                      double rho0, double c0, FlyerPlateResult& r);

}  // namespace sphield::calibration
