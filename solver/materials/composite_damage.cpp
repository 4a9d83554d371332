#include "solver/materials/composite_damage.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/toml_reader.hpp"

namespace sphield::solver {
namespace {

constexpr std::array<int, 6> kVoigtI{0, 1, 2, 0, 0, 1};
constexpr std::array<int, 6> kVoigtJ{0, 1, 2, 1, 2, 2};

/// Engineering-Voigt strain vector -> symmetric tensor.
Mat3 from_voigt_strain(const Vec6& v) {
  Mat3 e;
  e << v(0), 0.5 * v(3), 0.5 * v(4), 0.5 * v(3), v(1), 0.5 * v(5), 0.5 * v(4), 0.5 * v(5), v(2);
  return e;
}

/// int_0^1 (a + (b - a) t - c)_+ dt: exact for a linear path.
double positive_part_integral(double a, double b, double c) {
  const double fa = a - c, fb = b - c;
  if (fa >= 0 && fb >= 0) return 0.5 * (fa + fb);
  if (fa <= 0 && fb <= 0) return 0.0;
  const double m = std::max(fa, fb);
  return m * m / (2.0 * std::abs(fb - fa));
}

/// Mandel weights: Voigt (engineering strain) stiffness -> symmetric Mandel matrix.
Mat6 mandel(const Mat6& C) {
  Vec6 w;
  w << 1, 1, 1, std::sqrt(2.0), std::sqrt(2.0), std::sqrt(2.0);
  return w.asDiagonal() * C * w.asDiagonal();
}

bool positive_definite(const Mat6& C) {
  const Mat6 m = mandel(C);
  if (!m.isApprox(m.transpose(), 1e-9)) return false;
  Eigen::SelfAdjointEigenSolver<Mat6> es(0.5 * (m + m.transpose()));
  return es.eigenvalues().minCoeff() > 0;
}

double min_eigenvalue(const Mat6& A) {
  Eigen::SelfAdjointEigenSolver<Mat6> es(0.5 * (A + A.transpose()));
  return es.eigenvalues().minCoeff();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Elasticity

Mat6 orthotropic_compliance(const OrthotropicElasticity& e) {
  Mat6 S = Mat6::Zero();
  S(0, 0) = 1.0 / e.young_1;
  S(1, 1) = 1.0 / e.young_2;
  S(2, 2) = 1.0 / e.young_3;
  S(0, 1) = S(1, 0) = -e.poisson_12 / e.young_1;
  S(0, 2) = S(2, 0) = -e.poisson_13 / e.young_1;
  S(1, 2) = S(2, 1) = -e.poisson_23 / e.young_2;
  S(3, 3) = 1.0 / e.shear_12;
  S(4, 4) = 1.0 / e.shear_13;
  S(5, 5) = 1.0 / e.shear_23;
  return S;
}

Mat6 orthotropic_stiffness(const OrthotropicElasticity& e) {
  const double moduli[] = {e.young_1, e.young_2, e.young_3, e.shear_12, e.shear_13, e.shear_23};
  for (double m : moduli) {
    if (!(m > 0)) throw std::invalid_argument("orthotropic elasticity: every modulus must be > 0");
  }
  const Mat6 S = orthotropic_compliance(e);
  if (!positive_definite(S)) {
    throw std::invalid_argument(
        "orthotropic elasticity: the compliance is not positive definite (Poisson's ratios too "
        "large "
        "for the moduli: need nu_ij^2 < E_i/E_j and det > 0)");
  }
  Mat6 C = S.inverse();
  return 0.5 * (C + C.transpose());
}

Vec6 to_voigt_stress(const Mat3& s) {
  Vec6 v;
  for (int k = 0; k < 6; ++k) v(k) = 0.5 * (s(kVoigtI[k], kVoigtJ[k]) + s(kVoigtJ[k], kVoigtI[k]));
  return v;
}

Mat3 from_voigt_stress(const Vec6& v) {
  Mat3 s;
  s << v(0), v(3), v(4), v(3), v(1), v(5), v(4), v(5), v(2);
  return s;
}

Vec6 to_voigt_strain(const Mat3& e) {
  Vec6 v;
  for (int k = 0; k < 6; ++k) {
    const double sym = 0.5 * (e(kVoigtI[k], kVoigtJ[k]) + e(kVoigtJ[k], kVoigtI[k]));
    v(k) = k < 3 ? sym : 2.0 * sym;
  }
  return v;
}

Mat3 rotation_about_z(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Mat6 rotate_stiffness(const Mat6& C, const Mat3& R) {
  Mat6 out;
  for (int j = 0; j < 6; ++j) {
    Vec6 unit = Vec6::Zero();
    unit(j) = 1.0;
    const Mat3 eps_new = from_voigt_strain(unit);
    const Mat3 eps_mat = R.transpose() * eps_new * R;
    const Mat3 sig_mat = from_voigt_stress(C * to_voigt_strain(eps_mat));
    out.col(j) = to_voigt_stress(R * sig_mat * R.transpose());
  }
  return 0.5 * (out + out.transpose());
}

Mat6 laminate_stiffness(const Mat6& ply, const std::vector<double>& ply_angles_rad) {
  if (ply_angles_rad.empty()) throw std::invalid_argument("laminate_stiffness: no plies");
  // In-plane components I = (11, 22, 12) are uniform through the plies as strains, the
  // out-of-plane ones O = (33, 13, 23) as stresses: average the mixed matrix H, [s_I; e_O] = H
  // [e_I; s_O].
  const std::array<int, 3> I{0, 1, 3}, O{2, 4, 5};
  using Mat3x3 = Eigen::Matrix3d;
  auto block = [](const Mat6& C, const std::array<int, 3>& r, const std::array<int, 3>& c) {
    Mat3x3 b;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        b(i, j) = C(r[static_cast<std::size_t>(i)], c[static_cast<std::size_t>(j)]);
    return b;
  };
  Mat3x3 hII = Mat3x3::Zero(), hIO = Mat3x3::Zero(), hOI = Mat3x3::Zero(), hOO = Mat3x3::Zero();
  for (double a : ply_angles_rad) {
    const Mat6 C = rotate_stiffness(ply, rotation_about_z(a));
    const Mat3x3 cII = block(C, I, I), cIO = block(C, I, O), cOI = block(C, O, I),
                 cOO = block(C, O, O);
    const Mat3x3 cOOinv = cOO.inverse();
    hII += cII - cIO * cOOinv * cOI;
    hIO += cIO * cOOinv;
    hOI += -cOOinv * cOI;
    hOO += cOOinv;
  }
  const double n = static_cast<double>(ply_angles_rad.size());
  hII /= n;
  hIO /= n;
  hOI /= n;
  hOO /= n;
  const Mat3x3 cOO = hOO.inverse();
  const Mat3x3 cOI = -cOO * hOI;
  const Mat3x3 cIO = hIO * cOO;
  const Mat3x3 cII = hII - hIO * cOO * hOI;
  Mat6 out = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const auto ii = static_cast<std::size_t>(i), jj = static_cast<std::size_t>(j);
      out(I[ii], I[jj]) = cII(i, j);
      out(I[ii], O[jj]) = cIO(i, j);
      out(O[ii], I[jj]) = cOI(i, j);
      out(O[ii], O[jj]) = cOO(i, j);
    }
  }
  return 0.5 * (out + out.transpose());
}

std::vector<double> ply_angles(Stacking s) {
  const double q = std::acos(-1.0) / 4.0;
  switch (s) {
    case Stacking::unidirectional:
      return {0.0};
    case Stacking::cross_ply:
      return {0.0, 2.0 * q};
    case Stacking::quasi_isotropic:
      return {0.0, q, -q, 2.0 * q};
  }
  return {0.0};
}

// ---------------------------------------------------------------------------------------------
// Damage kinetics and dissipation, eqs (12), (14), (15)

double damage_rate(const DamageKinetics& k, double s) {
  if (k.shear) return k.tensile_rate * std::max(std::abs(s) - k.tensile_threshold, 0.0);
  return k.tensile_rate * std::max(s - k.tensile_threshold, 0.0) +
         k.compressive_rate * std::max(-k.compressive_threshold - s, 0.0);
}

double damage_increment(const DamageKinetics& k, double s0, double s1, double dt) {
  if (!(dt > 0)) return 0.0;
  if (k.shear) {
    // (|s| - S)_+ = (s - S)_+ + (-s - S)_+ for S >= 0.
    return k.tensile_rate * dt *
           (positive_part_integral(s0, s1, k.tensile_threshold) +
            positive_part_integral(-s0, -s1, k.tensile_threshold));
  }
  return dt * (k.tensile_rate * positive_part_integral(s0, s1, k.tensile_threshold) +
               k.compressive_rate * positive_part_integral(-s0, -s1, k.compressive_threshold));
}

double damage_rate_sensitivity(const DamageKinetics& k, double s, double omega) {
  const double inv = 1.0 / std::max(1.0 - omega, 1.0 - kMaxDamage);
  if (k.shear) {
    if (std::abs(s) > k.tensile_threshold && k.tensile_rate > 0)
      return (s > 0 ? 1.0 : -1.0) * k.tensile_rate * inv;
    return 0.0;
  }
  if (s > k.tensile_threshold && k.tensile_rate > 0) return k.tensile_rate * inv;
  if (s < -k.compressive_threshold && k.compressive_rate > 0) return -k.compressive_rate * inv;
  return 0.0;
}

double fracture_dissipation(const Mat6& onsager, const Vec6& omega_dot) {
  return omega_dot.dot(onsager * omega_dot);
}

Mat6 onsager_matrix(double a1111, double a2222, double a3333, double a1122, double a1133,
                    double a2233, double a1212, double a1313, double a2323) {
  Mat6 A = Mat6::Zero();
  A(0, 0) = a1111;
  A(1, 1) = a2222;
  A(2, 2) = a3333;
  A(0, 1) = A(1, 0) = a1122;
  A(0, 2) = A(2, 0) = a1133;
  A(1, 2) = A(2, 1) = a2233;
  A(3, 3) = 2.0 * a1212;
  A(4, 4) = 2.0 * a1313;
  A(5, 5) = 2.0 * a2323;
  return A;
}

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

Vec6 CompositeDamageModel::damage_strain(const Vec6& effective, const Vec6& omega) const {
  const Vec6 a_omega = onsager_ * omega;
  Vec6 g;
  for (int k = 0; k < 6; ++k) {
    g(k) = damage_rate_sensitivity(kinetics_[static_cast<std::size_t>(k)], effective(k), omega(k)) *
           a_omega(k);
  }
  return g;
}

Vec6 CompositeDamageModel::nominal_stress(const Vec6& effective, const Vec6& omega,
                                          double pressure) const {
  const Vec6 total = effective + stiffness_ * damage_strain(effective, omega);
  Vec6 nominal = (Vec6::Ones() - omega).cwiseProduct(total);
  // Under compression the EOS pressure is not degraded: sigma_kk -> -p as omega_kk -> 1.
  const double pc = std::max(pressure, 0.0);
  for (int k = 0; k < 3; ++k) nominal(k) -= omega(k) * pc;
  return nominal;
}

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

    // Eq (9) in rate form plus the EOS excess.
    const Mat3 Rh = rotation_about_z(theta0 + 0.5 * dtheta);
    const Vec6 deps = dt * to_voigt_strain(Rh.transpose() * D * Rh);
    const double k0 = bulk_modulus_eos_, rho_ref = p.eos.reference_density;
    const double dq = (eos1.pressure - k0 * std::log(rho1 / rho_ref)) -
                      (p0_eos - k0 * std::log(rho0_step / rho_ref));
    Vec6 eff1 = eff_start + stiffness_ * deps;
    eff1.head<3>().array() -= dq;

    // Eq (15), exact for the linear effective-stress path over the step.
    Vec6 omega1 = omega0;
    for (int k = 0; k < 6; ++k) {
      const double dw =
          damage_increment(kinetics_[static_cast<std::size_t>(k)], eff_start(k), eff1(k), dt);
      omega1(k) = std::min(omega0(k) + dw, kMaxDamage);
    }
    // Eq (12), (16).
    if (dt > 0) {
      const Vec6 omega_dot = (omega1 - omega0) / dt;
      d_f = fracture_dissipation(onsager_, omega_dot);
      mp.specific_dissipation += d_f * dt / rho1;
    }
    set_damage_vector(mp, omega1);
    mp.material_axis_angle += dtheta;
    if (mp.specific_dissipation >= p.critical_dissipation) {
      mp.failed = true;
    } else {
      // Eq (11) and (14) back in the simulation frame.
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

// ---------------------------------------------------------------------------------------------
// Reading the material file

namespace {

using core::QuantityKind;
using core::TableReader;

const toml::table& required_section(const toml::table& root, const std::filesystem::path& file,
                                    const char* name, const char* keys) {
  const auto* t = root[name].as_table();
  if (!t)
    TableReader(root, file, "").fail(name, fmt::format("missing section [{}] ({})", name, keys));
  return *t;
}

void allow_text(TableReader& r) {
  r.allow("source");
  r.allow("notes");
}

double positive(TableReader& r, const std::string& key, QuantityKind kind) {
  const double v = r.quantity(key, kind);
  r.require_positive(key, v);
  return v;
}

double non_negative(TableReader& r, const std::string& key, QuantityKind kind,
                    std::optional<double> def = {}) {
  const double v = r.quantity(key, kind, def);
  r.require_non_negative(key, v);
  return v;
}

}  // namespace

CompositeDamageParams read_composite_damage_params(const toml::table& root,
                                                   const std::filesystem::path& file,
                                                   const MieGruneisen& eos,
                                                   double layup_angle_rad) {
  CompositeDamageParams p;
  p.eos = eos;
  p.layup_angle = layup_angle_rad;
  {
    TableReader r(
        required_section(root, file, "elastic", "ply moduli E1..E3, G12..G23, nu12..nu23"), file,
        "elastic");
    auto& e = p.ply;
    e.young_1 = positive(r, "young_modulus_1", QuantityKind::pressure);
    e.young_2 = positive(r, "young_modulus_2", QuantityKind::pressure);
    e.young_3 = positive(r, "young_modulus_3", QuantityKind::pressure);
    e.shear_12 = positive(r, "shear_modulus_12", QuantityKind::pressure);
    e.shear_13 = positive(r, "shear_modulus_13", QuantityKind::pressure);
    e.shear_23 = positive(r, "shear_modulus_23", QuantityKind::pressure);
    e.poisson_12 = r.number("poisson_ratio_12");
    r.require_range("poisson_ratio_12", e.poisson_12, -1.0, 1.0);
    e.poisson_13 = r.number("poisson_ratio_13");
    r.require_range("poisson_ratio_13", e.poisson_13, -1.0, 1.0);
    e.poisson_23 = r.number("poisson_ratio_23");
    r.require_range("poisson_ratio_23", e.poisson_23, -1.0, 1.0);
    allow_text(r);
    r.finish();
    if (!positive_definite(orthotropic_compliance(e))) {
      r.fail("poisson_ratio_23",
             "the ply constants are not positive definite (need nu_ij^2 < E_i/E_j and det > 0)");
    }
  }
  {
    TableReader r(required_section(root, file, "laminate", "stacking"), file, "laminate");
    const std::string s = r.choice("stacking", {"unidirectional", "cross_ply", "quasi_isotropic"});
    p.stacking = s == "unidirectional" ? Stacking::unidirectional
                 : s == "cross_ply"    ? Stacking::cross_ply
                                       : Stacking::quasi_isotropic;
    allow_text(r);
    r.finish();
  }
  p.stiffness = laminate_stiffness(orthotropic_stiffness(p.ply), ply_angles(p.stacking));
  {
    TableReader r(required_section(root, file, "strength",
                                   "ply strengths Xt, Xc, Yt, Yc, Zt, Zc, S12, S13, S23"),
                  file, "strength");
    auto& s = p.strengths;
    s.tensile_1 = positive(r, "tensile_strength_1", QuantityKind::pressure);
    s.compressive_1 = positive(r, "compressive_strength_1", QuantityKind::pressure);
    s.tensile_2 = positive(r, "tensile_strength_2", QuantityKind::pressure);
    s.compressive_2 = positive(r, "compressive_strength_2", QuantityKind::pressure);
    s.tensile_3 = positive(r, "tensile_strength_3", QuantityKind::pressure);
    s.compressive_3 = positive(r, "compressive_strength_3", QuantityKind::pressure);
    s.shear_12 = positive(r, "shear_strength_12", QuantityKind::pressure);
    s.shear_13 = positive(r, "shear_strength_13", QuantityKind::pressure);
    s.shear_23 = positive(r, "shear_strength_23", QuantityKind::pressure);
    allow_text(r);
    r.finish();
  }
  {
    TableReader r(
        required_section(root, file, "damage", "eq (15) thresholds and rates per laminate axis"),
        file, "damage");
    for (int a = 1; a <= 3; ++a) {
      auto& k = p.kinetics[static_cast<std::size_t>(a - 1)];
      k.tensile_threshold =
          non_negative(r, fmt::format("tensile_threshold_{}", a), QuantityKind::pressure);
      k.compressive_threshold =
          non_negative(r, fmt::format("compressive_threshold_{}", a), QuantityKind::pressure);
      k.tensile_rate =
          non_negative(r, fmt::format("tensile_rate_{}", a), QuantityKind::inverse_pressure_time);
      k.compressive_rate = non_negative(r, fmt::format("compressive_rate_{}", a),
                                        QuantityKind::inverse_pressure_time);
    }
    const char* planes[] = {"12", "13", "23"};
    for (int s = 0; s < 3; ++s) {
      auto& k = p.kinetics[static_cast<std::size_t>(3 + s)];
      k.shear = true;
      k.tensile_threshold =
          non_negative(r, fmt::format("shear_threshold_{}", planes[s]), QuantityKind::pressure);
      k.tensile_rate = non_negative(r, fmt::format("shear_rate_{}", planes[s]),
                                    QuantityKind::inverse_pressure_time);
      k.compressive_threshold = k.tensile_threshold;
      k.compressive_rate = k.tensile_rate;
    }
    allow_text(r);
    r.finish();
  }
  {
    TableReader r(
        required_section(root, file, "dissipation", "Onsager matrix onsager_1111 ... onsager_2323"),
        file, "dissipation");
    const auto v = QuantityKind::viscosity;
    const double a1111 = non_negative(r, "onsager_1111", v),
                 a2222 = non_negative(r, "onsager_2222", v),
                 a3333 = non_negative(r, "onsager_3333", v);
    const double a1122 = r.quantity("onsager_1122", v, 0.0),
                 a1133 = r.quantity("onsager_1133", v, 0.0),
                 a2233 = r.quantity("onsager_2233", v, 0.0);
    const double a1212 = non_negative(r, "onsager_1212", v),
                 a1313 = non_negative(r, "onsager_1313", v),
                 a2323 = non_negative(r, "onsager_2323", v);
    allow_text(r);
    r.finish();
    p.onsager = onsager_matrix(a1111, a2222, a3333, a1122, a1133, a2233, a1212, a1313, a2323);
    const double scale = std::max(p.onsager.cwiseAbs().maxCoeff(), 1e-300);
    if (min_eigenvalue(p.onsager) < -1e-12 * scale) {
      r.fail("onsager_1122",
             fmt::format("the Onsager matrix A is not positive semi-definite (smallest eigenvalue "
                         "{:.4g} Pa*s): d_F of eq (12) could be negative",
                         min_eigenvalue(p.onsager)));
    }
  }
  {
    TableReader r(required_section(root, file, "failure", "critical_dissipation"), file, "failure");
    p.critical_dissipation = positive(r, "critical_dissipation", QuantityKind::specific_energy);
    allow_text(r);
    r.finish();
  }
  {
    TableReader r(required_section(root, file, "thermal", "specific_heat, thermal_conductivity"),
                  file, "thermal");
    p.specific_heat = positive(r, "specific_heat", QuantityKind::specific_heat);
    p.thermal_conductivity = non_negative(r, "thermal_conductivity", QuantityKind::conductivity);
    p.reference_temperature = r.quantity("reference_temperature", QuantityKind::temperature, 293.0);
    r.require_positive("reference_temperature", p.reference_temperature);
    allow_text(r);
    r.finish();
  }
  return p;
}

}  // namespace sphield::solver
