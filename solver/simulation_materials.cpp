// Simulation's per-particle material update (solver/simulation.hpp): continuity, h, the
// deformation gradient, the material model's stress and state, and the stress terms the pair
// sums read.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include "solver/detail/positive_part.hpp"
#include "solver/simulation.hpp"

namespace sphield::solver {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr int xx = 0, yy = 1, zz = 2, xy = 3, xz = 4, yz = 5;

}  // namespace

void Simulation::update_materials(double dt) {
  const auto n = static_cast<std::int64_t>(n_);
  const double art_eps = case_.solver.artificial_stress_epsilon;
  const bool art_stress = case_.solver.artificial_stress;
  const bool vary_h = case_.solver.variable_smoothing_length;
  const bool shock_heating = case_.solver.shock_heating;
  const bool molten_spall = case_.solver.molten_spall;
  // Dynamic chunks: resting particles (simulation_resting.cpp) skip the model and cost little.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const Mat3& L = L_[i];
    const auto b = static_cast<std::size_t>(body_[i]);
    // A particle of a resting body (simulation_resting.cpp): L = 0, and the update would leave
    // its density, h, F and material state as they are; its sound speed is its body's at rest.
    const bool rest = !body_resting_.empty() && body_resting_[b] != 0;
    if (dt > 0 && !rest) {
      // Density floor rho_init (h0 / h_max)^d = rho_init / 2^d: below it a particle's volume
      // m / rho exceeds what its kernel (h <= 2 h0) can cover, and as a neighbour it would weigh
      // V_j (v_j - v_i) grad W far too much - expanded debris (rho ~ rho0 / 100) re-compressed on
      // the rear wall drove its neighbours' density through exp(-dt tr L) to overflow.
      rho_[i] = std::max(rho_[i] * std::exp(-dt * L.trace()), density_floor_factor_ * rho_init_[i]);
      if (vary_h) {
        // h ~ (m / rho)^(1/d): dh/dt = +h div v / d (grows where the material expands).
        const double div_plane = dim_ == 3 ? L.trace() : L(0, 0) + L(1, 1);
        h_[i] = std::clamp(h_[i] * std::exp(dt * div_plane / dim_), 0.5 * h0_[i], 2.0 * h0_[i]);
      }
    }
    if (!F_.empty() && dt > 0 && !rest) {
      // Deformation gradient since the start, F' = L F, by the midpoint (Cayley) rule.
      const Mat3 half = 0.5 * dt * L;
      F_[i] = (Mat3::Identity() - half).inverse() * ((Mat3::Identity() + half) * F_[i]);
    }
    MaterialPoint& mp = state_[i];
    if (rest) {
      cs_[i] = body_rest_sound_speed_[b];
    } else {
      StepInput in;
      in.velocity_gradient = L;
      in.dt = dt;
      in.density = rho_[i];
      in.specific_internal_energy = e_[i] + 0.5 * dt * de_[i];  // predicted e^{n+1}
      in.conduction_heating = thermal_ ? cond_[i] : 0.0;
      // solver.shock_heating: the artificial viscosity's heating of e (the shock's entropy; the
      // rest of de is the stress work the material model accounts for itself) raises its
      // temperature.
      in.shock_heating = shock_heating ? visc_heat_[i] : 0.0;
      in.molten_spall = molten_spall;
      // The material's thermal dissipation d_T = kappa |grad T|^2 / T (eq 8) takes its own
      // kappa: solver.heat_conduction's factor on kappa enters through this product.
      in.temperature_gradient_sq = thermal_ ? case_.solver.heat_conduction * grad_t2_[i] : 0.0;
      const auto& mat = body_material_[b];
      cs_[i] = std::visit([&](const auto& model) { return model.update(in, mp); }, mat.model);
    }
    p_[i] = mp.pressure;
    failed_[i] = mp.failed ? 1 : 0;
    temp_[i] = mp.temperature;
    // Generalised stress / density^2 for the pair sums.
    // Axisymmetric: ring quantities use r_eff = max(r, h0/4), which keeps particles driven onto
    // the axis (reflected there) from producing unbounded sigma/(2 pi r rho^2).
    const double r_eff = axi_ ? std::max(x_[0][i], 0.25 * h0_[i]) : 1.0;
    double gen_rho = rho_[i];
    if (axi_) gen_rho *= two_pi * r_eff;
    vol_[i] = m_[i] / gen_rho;  // eq (20): the weight m_j / rho_j of particle j in the sums
    Mat3 sigma = mp.deviatoric_stress - mp.pressure * Mat3::Identity();
    double scale = 1.0 / (rho_[i] * rho_[i]);
    if (axi_) scale /= two_pi * r_eff;
    const Mat3 P = sigma * scale;
    P_[xx][i] = P(0, 0);
    P_[yy][i] = P(1, 1);
    P_[zz][i] = P(2, 2);
    P_[xy][i] = P(0, 1);
    P_[xz][i] = P(0, 2);
    P_[yz][i] = P(1, 2);
    if (art_stress) {
      const Mat3 R = -art_eps * positive_part(P, dim_);
      R_[xx][i] = R(0, 0);
      R_[yy][i] = R(1, 1);
      R_[zz][i] = R(2, 2);
      R_[xy][i] = R(0, 1);
      R_[xz][i] = R(0, 2);
      R_[yz][i] = R(1, 2);
    }
  }
}

}  // namespace sphield::solver
