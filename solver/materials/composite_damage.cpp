// The composite damage model, seed eqs (9)-(16) (see composite_damage.hpp): the effective stress
// of the undamaged medium, its objective rate update, the damage kinetics over a step, the
// nominal stress of the damaged medium and the failure criterion.
#include "solver/materials/composite_damage.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace sphield::solver {

Vec6 damage_vector(const MaterialPoint& mp) {
  Vec6 w;
  w << mp.damage_x, mp.damage_y, mp.damage_z, mp.damage_xy, mp.damage_xz, mp.damage_yz;
  return w;
}

void set_damage_vector(MaterialPoint& mp, const Vec6& w) {
  mp.damage_x = w(0);
  mp.damage_y = w(1);
  mp.damage_z = w(2);
  mp.damage_xy = w(3);
  mp.damage_xz = w(4);
  mp.damage_yz = w(5);
}

// ---------------------------------------------------------------------------------------------
// The model

CompositeDamageModel::CompositeDamageModel(CompositeDamageParams p) : params_(std::move(p)) {
  if (!positive_definite(params_.stiffness))
    throw std::invalid_argument("composite_damage: C0 is not positive definite");
  const Mat6& A = params_.onsager;
  if (!A.isApprox(A.transpose(), 1e-12) ||
      min_eigenvalue(A) < -1e-12 * std::max(A.cwiseAbs().maxCoeff(), 1e-300)) {
    throw std::invalid_argument(
        "composite_damage: the Onsager matrix A is not symmetric positive semi-definite");
  }
  for (const auto& k : params_.kinetics) {
    if (k.tensile_threshold < 0 || k.compressive_threshold < 0 || k.tensile_rate < 0 ||
        k.compressive_rate < 0) {
      throw std::invalid_argument("composite_damage: damage thresholds and rates must be >= 0");
    }
  }
  if (!(params_.critical_dissipation > 0))
    throw std::invalid_argument("composite_damage: critical dissipation must be > 0");
  if (!(params_.eos.reference_density > 0) || !(params_.eos.sound_speed > 0)) {
    throw std::invalid_argument("composite_damage: EOS needs rho0 > 0 and c0 > 0");
  }
  bulk_modulus_eos_ =
      params_.eos.reference_density * params_.eos.sound_speed * params_.eos.sound_speed;
  build_local_axes();
}

void CompositeDamageModel::set_dimension(int dimension) {
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("composite_damage: dimension must be 2 or 3");
  params_.dimension = dimension;
  build_local_axes();
}

void CompositeDamageModel::build_local_axes() {
  // local Voigt component -> laminate Voigt component
  const std::array<int, 6> perm = params_.dimension == 3 ? std::array<int, 6>{0, 1, 2, 3, 4, 5}
                                                         : std::array<int, 6>{0, 2, 1, 4, 3, 5};
  for (int i = 0; i < 6; ++i) {
    const auto pi = static_cast<std::size_t>(perm[static_cast<std::size_t>(i)]);
    kinetics_[static_cast<std::size_t>(i)] = params_.kinetics[pi];
    for (int j = 0; j < 6; ++j) {
      const int pj = perm[static_cast<std::size_t>(j)];
      stiffness_(i, j) = params_.stiffness(static_cast<int>(pi), pj);
      onsager_(i, j) = params_.onsager(static_cast<int>(pi), pj);
    }
  }
  for (int k = 3; k < 6; ++k) kinetics_[static_cast<std::size_t>(k)].shear = true;
  for (int k = 0; k < 3; ++k) kinetics_[static_cast<std::size_t>(k)].shear = false;
  Eigen::SelfAdjointEigenSolver<Mat6> es(mandel(stiffness_));
  max_wave_modulus_ = es.eigenvalues().maxCoeff();
}

double CompositeDamageModel::eos_excess(double rho, double e) const {
  const double rho0 = params_.eos.reference_density;
  return params_.eos.evaluate(rho, e).pressure - bulk_modulus_eos_ * std::log(rho / rho0);
}

// eq (14): the damage-rate strain eps_omega_k = (A omega)_k d(omega_dot_k)/d(sigma_k).
Vec6 CompositeDamageModel::damage_strain(const Vec6& effective, const Vec6& omega) const {
  const Vec6 a_omega = onsager_ * omega;
  Vec6 g;
  for (int k = 0; k < 6; ++k) {
    g(k) = damage_rate_sensitivity(kinetics_[static_cast<std::size_t>(k)], effective(k), omega(k)) *
           a_omega(k);
  }
  return g;
}

// eq (10): sigma = C(omega) : eps with the damaged stiffness of
// eq (11): C_(ij)kl = C0_(ij)kl (1 - omega_(ij)), row by row (and eq (14)'s C0 : eps_omega).
Vec6 CompositeDamageModel::nominal_stress(const Vec6& effective, const Vec6& omega,
                                          double pressure) const {
  const Vec6 total = effective + stiffness_ * damage_strain(effective, omega);
  Vec6 nominal = (Vec6::Ones() - omega).cwiseProduct(total);
  // Under compression the EOS pressure is not degraded: sigma_kk -> -p as omega_kk -> 1.
  const double pc = std::max(pressure, 0.0);
  for (int k = 0; k < 3; ++k) nominal(k) -= omega(k) * pc;
  return nominal;
}

// eq (13): sigma_hat = rho dF/d eps^e, the stress of the undamaged medium, recovered from the
// nominal one by inverting eqs (11) and (14).
Vec6 CompositeDamageModel::effective_stress(const Vec6& nominal, const Vec6& omega,
                                            double pressure) const {
  Vec6 shifted = nominal;
  const double pc = std::max(pressure, 0.0);
  for (int k = 0; k < 3; ++k) shifted(k) += omega(k) * pc;
  const Vec6 base = shifted.cwiseQuotient(Vec6::Ones() - omega);
  if (onsager_.isZero(0.0)) return base;
  // The eq (14) term depends on sigma_hat only through which components are active: iterate to
  // the consistent set.
  Vec6 eff = base;
  Vec6 strain = damage_strain(eff, omega);
  for (int pass = 0; pass < 4; ++pass) {
    eff = base - stiffness_ * strain;
    const Vec6 next = damage_strain(eff, omega);
    if (next == strain) break;
    strain = next;
  }
  return eff;
}

double CompositeDamageModel::update(const StepInput& in, MaterialPoint& mp,
                                    Dissipation* dissipation) const {
  const auto& p = params_;
  const double rho1 = in.density;
  const double e1 = in.specific_internal_energy;
  const double rho0_step = mp.density > 0 ? mp.density : rho1;
  const double e0_step = mp.specific_internal_energy;
  const auto eos1 = p.eos.evaluate(rho1, e1);
  const double p0_eos = p.eos.evaluate(rho0_step, e0_step).pressure;
  const double dt = in.dt;
  double d_f = 0;

  if (!mp.failed) {
    const Mat3 I = Mat3::Identity();
    const Mat3& L = in.velocity_gradient;
    const Mat3 D = 0.5 * (L + L.transpose());
    const Mat3 W = 0.5 * (L - L.transpose());

    // Start of step: nominal stress in the local axes -> effective stress.
    const double theta0 = p.layup_angle + mp.material_axis_angle;
    const Mat3 R0 = rotation_about_z(theta0);
    const Mat3 sigma0 = mp.deviatoric_stress - mp.pressure * I;
    const Vec6 omega0 = damage_vector(mp);
    const Vec6 eff0 =
        effective_stress(to_voigt_stress(R0.transpose() * sigma0 * R0), omega0, p0_eos);

    // Objective rotation: Hughes-Winget increment of the spin; the axes follow its z part.
    const Mat3 Q = (I - 0.5 * dt * W).inverse() * (I + 0.5 * dt * W);
    const double dtheta = std::atan2(Q(1, 0), Q(0, 0));
    const Mat3 R1 = rotation_about_z(theta0 + dtheta);
    const Mat3 eff_sim = Q * (R0 * from_voigt_stress(eff0) * R0.transpose()) * Q.transpose();
    const Vec6 eff_start = to_voigt_stress(R1.transpose() * eff_sim * R1);

    // eq (9) in rate form, d(sigma_hat)/dt = C0 : D, plus the EOS excess.
    const Mat3 Rh = rotation_about_z(theta0 + 0.5 * dtheta);
    const Vec6 deps = dt * to_voigt_strain(Rh.transpose() * D * Rh);
    const double k0 = bulk_modulus_eos_, rho_ref = p.eos.reference_density;
    const double dq = (eos1.pressure - k0 * std::log(rho1 / rho_ref)) -
                      (p0_eos - k0 * std::log(rho0_step / rho_ref));
    Vec6 eff1 = eff_start + stiffness_ * deps;
    eff1.head<3>().array() -= dq;

    // eq (15), exact for the linear effective-stress path over the step.
    Vec6 omega1 = omega0;
    for (int k = 0; k < 6; ++k) {
      const double dw =
          damage_increment(kinetics_[static_cast<std::size_t>(k)], eff_start(k), eff1(k), dt);
      omega1(k) = std::min(omega0(k) + dw, kMaxDamage);
    }
    // eq (12): the step's fracture dissipation d_F, summed into D^C.
    if (dt > 0) {
      const Vec6 omega_dot = (omega1 - omega0) / dt;
      d_f = fracture_dissipation(onsager_, omega_dot);
      mp.specific_dissipation += d_f * dt / rho1;
    }
    set_damage_vector(mp, omega1);
    mp.material_axis_angle += dtheta;
    if (mp.specific_dissipation >= p.critical_dissipation) {  // eq (16): D^C reaches D*^C
      mp.failed = true;
    } else {
      // The nominal stress of eqs (11) and (14), back in the simulation frame.
      const Mat3 sigma1 =
          R1 * from_voigt_stress(nominal_stress(eff1, omega1, eos1.pressure)) * R1.transpose();
      mp.pressure = -sigma1.trace() / 3.0;
      Mat3 S = sigma1 + mp.pressure * I;
      S = 0.5 * (S + S.transpose()).eval();
      S -= (S.trace() / 3.0) * I;
      mp.deviatoric_stress = S;
    }
  }
  if (mp.failed) {
    mp.deviatoric_stress.setZero();
    mp.pressure = std::max(eos1.pressure, 0.0);
  }
  mp.density = rho1;
  mp.specific_internal_energy = e1;
  if (p.specific_heat > 0)
    mp.temperature = p.reference_temperature + std::max(e1, 0.0) / p.specific_heat;
  if (dissipation) dissipation->fracture = d_f;

  const double rho = std::max(rho1, 1e-12);
  if (mp.failed) return eos1.sound_speed;
  const double extra = std::max(0.0, rho * eos1.sound_speed * eos1.sound_speed - bulk_modulus_eos_);
  return std::sqrt((max_wave_modulus_ + extra) / rho);
}

}  // namespace sphield::solver
