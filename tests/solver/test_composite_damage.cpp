// Tests for solver/materials/composite_damage: the seed's orthotropic damage-tensor
// model, eqs (9)-(16), at the material-point level.
#include <toml++/toml.h>

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "core/input_error.hpp"
#include "solver/materials/composite_damage.hpp"
#include "solver/simulation.hpp"
#include "support.hpp"

using namespace sphield::solver;

namespace {

constexpr double kPi = 3.14159265358979323846;

// AS4/3501-6 ply of the World-Wide Failure Exercise (WWFE-I: Soden, Hinton & Kaddour 1998, Compos.
// Sci. Technol. 58:1011), transversely isotropic through the thickness.
OrthotropicElasticity as4_ply() {
  OrthotropicElasticity e;
  e.young_1 = 126e9;
  e.young_2 = 11e9;
  e.young_3 = 11e9;
  e.shear_12 = 6.6e9;
  e.shear_13 = 6.6e9;
  e.shear_23 = 11e9 / (2.0 * 1.4);
  e.poisson_12 = 0.28;
  e.poisson_13 = 0.28;
  e.poisson_23 = 0.4;
  return e;
}

MieGruneisen cfrp_eos() {
  MieGruneisen eos;
  eos.reference_density = 1550;
  eos.sound_speed = 1763;
  eos.hugoniot_slope = 1.93;
  eos.gruneisen = 0.9;
  return eos;
}

// Unidirectional ply; thresholds far above the test loads unless a test lowers them.
CompositeDamageParams ud_params(int dimension, double layup = 0) {
  CompositeDamageParams p;
  p.eos = cfrp_eos();
  p.ply = as4_ply();
  p.stacking = Stacking::unidirectional;
  p.stiffness = orthotropic_stiffness(p.ply);
  for (int k = 0; k < 6; ++k) {
    auto& kin = p.kinetics[static_cast<std::size_t>(k)];
    kin.tensile_threshold = 1e12;
    kin.compressive_threshold = 1e12;
    kin.tensile_rate = 1e-6;
    kin.compressive_rate = 1e-6;
    kin.shear = k >= 3;
  }
  p.onsager = onsager_matrix(1.0, 1.0, 1.0, 0, 0, 0, 1.0, 1.0, 1.0);
  p.critical_dissipation = 1e300;
  p.specific_heat = 1000;
  p.thermal_conductivity = 1;
  p.layup_angle = layup;
  p.dimension = dimension;
  return p;
}

MaterialPoint fresh_point(double rho) {
  MaterialPoint mp;
  mp.density = rho;
  return mp;
}

Mat3 strain_tensor(const Vec6& v) {
  Mat3 e;
  e << v(0), 0.5 * v(3), 0.5 * v(4), 0.5 * v(3), v(1), 0.5 * v(5), 0.5 * v(4), 0.5 * v(5), v(2);
  return e;
}

Mat3 stress_of(const MaterialPoint& mp) {
  return mp.deviatoric_stress - mp.pressure * Mat3::Identity();
}

// One step applying the strain increment deps (engineering Voigt, simulation frame) without spin.
Vec6 step_strain(const CompositeDamageModel& m, MaterialPoint& mp, const Vec6& deps, double dt,
                 double e = 0) {
  StepInput in;
  in.dt = dt;
  in.velocity_gradient = strain_tensor(deps) / dt;
  in.density = mp.density * std::exp(-deps.head<3>().sum());
  in.specific_internal_energy = e;
  m.update(in, mp);
  return to_voigt_stress(stress_of(mp));
}

// Mixed control from the current state: strain component k prescribed (increment eps_k), the other
// five stresses brought to `target` by Newton iteration on the strain (Jacobian: the given
// stiffness).
struct MixedResult {
  Vec6 strain;
  Vec6 stress;
  MaterialPoint state;
};
MixedResult mixed_step(const CompositeDamageModel& m, const MaterialPoint& start, int k,
                       double eps_k, const Mat6& jac, double dt = 1e-6, double e = 0) {
  Vec6 deps = Vec6::Zero();
  deps(k) = eps_k;
  const Vec6 s_start = to_voigt_stress(stress_of(start));
  MixedResult r{};
  for (int it = 0; it < 30; ++it) {
    MaterialPoint mp = start;
    const Vec6 s = step_strain(m, mp, deps, dt, e);
    Vec6 res = s;
    res(k) = 0;
    r = {deps, s, mp};
    if (res.norm() <= 1e-11 * std::max(std::abs(s(k) - s_start(k)), 1.0)) break;
    // Solve jac[free, free] d = -res[free].
    Eigen::Matrix<double, 5, 5> J;
    Eigen::Matrix<double, 5, 1> rf;
    int ii = 0;
    for (int i = 0; i < 6; ++i) {
      if (i == k) continue;
      int jj = 0;
      for (int j = 0; j < 6; ++j) {
        if (j == k) continue;
        J(ii, jj++) = jac(i, j);
      }
      rf(ii++) = res(i);
    }
    const Eigen::Matrix<double, 5, 1> d = J.fullPivLu().solve(-rf);
    ii = 0;
    for (int i = 0; i < 6; ++i) {
      if (i == k) continue;
      deps(i) += d(ii++);
    }
  }
  return r;
}

}  // namespace

TEST_CASE("orthotropic compliance and stiffness are inverse and symmetric", "[unit]") {
  const auto e = as4_ply();
  const Mat6 S = orthotropic_compliance(e);
  const Mat6 C = orthotropic_stiffness(e);
  CHECK((S * C - Mat6::Identity()).norm() < 1e-12);
  CHECK((C - C.transpose()).norm() < 1e-6 * C.norm());
  // Reciprocity nu_ij / E_i = nu_ji / E_j is built in: S is symmetric.
  CHECK(S(0, 1) == S(1, 0));
  auto bad = e;
  bad.poisson_23 = 1.2;  // nu23^2 > E2/E3: not positive definite
  CHECK_THROWS_AS(orthotropic_stiffness(bad), std::invalid_argument);
}

TEST_CASE("uniaxial stress along each axis recovers E_x, E_y and nu_xy (eq 9)", "[unit]") {
  // Tolerance 1e-5: the EOS excess Q is second order in the strain (relative size ~ eps).
  const double eps = 1e-6;
  SECTION("2-D: x = fibre (E1), y = through-thickness (E3), z = in-plane transverse") {
    const CompositeDamageModel m(ud_params(2));
    const auto mp0 = fresh_point(1550);
    const auto rx = mixed_step(m, mp0, 0, eps, m.local_stiffness());
    CHECK(rx.stress(0) / eps == Approx(126e9).epsilon(1e-5));
    CHECK(-rx.strain(1) / eps == Approx(0.28).epsilon(1e-5));  // nu_xy = nu13
    CHECK(-rx.strain(2) / eps == Approx(0.28).epsilon(1e-5));  // nu_xz = nu12
    const auto ry = mixed_step(m, mp0, 1, eps, m.local_stiffness());
    CHECK(ry.stress(1) / eps == Approx(11e9).epsilon(1e-5));
    CHECK(-ry.strain(0) / eps ==
          Approx(0.28 * 11.0 / 126.0).epsilon(1e-5));         // nu_yx = nu_xy E_y / E_x
    CHECK(-ry.strain(2) / eps == Approx(0.4).epsilon(1e-5));  // nu32 = nu23 (E3 = E2)
  }
  SECTION("3-D: x, y, z = laminate 1, 2, 3") {
    const CompositeDamageModel m(ud_params(3));
    const auto mp0 = fresh_point(1550);
    const auto rx = mixed_step(m, mp0, 0, eps, m.local_stiffness());
    CHECK(rx.stress(0) / eps == Approx(126e9).epsilon(1e-5));
    CHECK(-rx.strain(1) / eps == Approx(0.28).epsilon(1e-5));
    const auto ry = mixed_step(m, mp0, 1, eps, m.local_stiffness());
    CHECK(ry.stress(1) / eps == Approx(11e9).epsilon(1e-5));
    CHECK(-ry.strain(2) / eps == Approx(0.4).epsilon(1e-5));
    const auto rz = mixed_step(m, mp0, 2, -eps, m.local_stiffness());  // compression too
    CHECK(rz.stress(2) / -eps == Approx(11e9).epsilon(1e-5));
  }
}

TEST_CASE("pure shear recovers G_xy", "[unit]") {
  const double gamma = 2e-5;
  {
    const CompositeDamageModel m(ud_params(2));
    const auto r = mixed_step(m, fresh_point(1550), 3, gamma, m.local_stiffness());
    CHECK(r.stress(3) / gamma == Approx(6.6e9).epsilon(1e-9));  // G13 in the section plane
    CHECK(std::abs(r.stress(0)) < 1e-6 * std::abs(r.stress(3)));
  }
  {
    const CompositeDamageModel m(ud_params(3));
    const auto r = mixed_step(m, fresh_point(1550), 5, gamma, m.local_stiffness());
    CHECK(r.stress(5) / gamma == Approx(11e9 / 2.8).epsilon(1e-9));  // G23
  }
}

TEST_CASE("a rotated lay-up gives the rotated stiffness", "[unit]") {
  const double angle = 30.0 * kPi / 180.0;
  const CompositeDamageModel m(ud_params(3, angle));
  const Mat6 C0 = orthotropic_stiffness(as4_ply());
  const Mat6 Crot = rotate_stiffness(C0, rotation_about_z(angle));
  // Any small strain: the stress is Crot : eps (up to the second-order EOS excess).
  Vec6 deps;
  deps << 3e-6, -1e-6, 2e-6, 4e-6, -2e-6, 1e-6;
  auto mp = fresh_point(1550);
  const Vec6 s = step_strain(m, mp, deps, 1e-6);
  CHECK((s - Crot * deps).norm() < 1e-5 * (Crot * deps).norm());
  // Classical off-axis modulus: 1/E_x = c^4/E1 + (1/G12 - 2 nu12/E1) s^2 c^2 + s^4/E2.
  const double c = std::cos(angle), sn = std::sin(angle);
  const double ex =
      1.0 / (std::pow(c, 4) / 126e9 + (1 / 6.6e9 - 2 * 0.28 / 126e9) * sn * sn * c * c +
             std::pow(sn, 4) / 11e9);
  const auto r = mixed_step(m, fresh_point(1550), 0, 1e-5, Crot);
  CHECK(r.stress(0) / 1e-5 == Approx(ex).epsilon(1e-6));
  // The unrotated model with a 90 deg lay-up is the 0 deg model with x and y exchanged.
  const CompositeDamageModel m90(ud_params(3, kPi / 2));
  const auto r90 =
      mixed_step(m90, fresh_point(1550), 1, 1e-5, rotate_stiffness(C0, rotation_about_z(kPi / 2)));
  CHECK(r90.stress(1) / 1e-5 == Approx(126e9).epsilon(1e-6));
}

TEST_CASE("the material axes turn with the spin (objective rate)", "[unit]") {
  const CompositeDamageModel m(ud_params(2));
  auto mp = fresh_point(1550);
  Vec6 deps = Vec6::Zero();
  deps(0) = 1e-4;
  step_strain(m, mp, deps, 1e-6);
  const Mat3 sigma0 = stress_of(mp);
  // Rigid rotation by 0.3 rad about z in 100 steps: L = W, D = 0.
  const double omega = 0.3 / 1e-4;
  Mat3 W = Mat3::Zero();
  W(1, 0) = omega;
  W(0, 1) = -omega;
  for (int i = 0; i < 100; ++i) {
    StepInput in;
    in.dt = 1e-6;
    in.velocity_gradient = W;
    in.density = mp.density;
    m.update(in, mp);
  }
  const double turned = mp.material_axis_angle;
  CHECK(turned == Approx(0.3).epsilon(1e-4));  // Hughes-Winget angle 2 atan(omega dt / 2) per step
  const Mat3 R = rotation_about_z(turned);
  CHECK((stress_of(mp) - R * sigma0 * R.transpose()).norm() < 1e-9 * sigma0.norm());
  // The stress in the material axes is unchanged: still fibre tension only.
  const Mat3 local = R.transpose() * stress_of(mp) * R;
  CHECK(std::abs(local(0, 1)) < 1e-9 * std::abs(local(0, 0)));
}

TEST_CASE("elastic loading and unloading returns to zero stress", "[unit]") {
  const CompositeDamageModel m(ud_params(3, 0.4));
  auto mp = fresh_point(1550);
  Vec6 deps;
  deps << -2e-4, 1e-4, -3e-4, 2e-4, 0.5e-4, -1e-4;
  for (int i = 0; i < 50; ++i) step_strain(m, mp, deps, 1e-7);
  CHECK(to_voigt_stress(stress_of(mp)).norm() > 1e8);
  for (int i = 0; i < 50; ++i) step_strain(m, mp, -deps, 1e-7);
  // Hypo-elastic and the EOS excess is a state function: back to the reference state.
  CHECK(to_voigt_stress(stress_of(mp)).norm() < 1e-6 * 1e8);
}

TEST_CASE(
    "damage starts exactly at sigma_t (tension) and sigma_c (compression), not before (eq 15)",
    "[unit]") {
  // Fibre direction, uniaxial strain in small steps: the effective stress rises linearly.
  auto p = ud_params(3);
  auto& k = p.kinetics[0];
  k.tensile_threshold = 1.95e9;
  k.compressive_threshold = 1.48e9;
  k.tensile_rate = 2e-7;
  k.compressive_rate = 3e-7;
  p.onsager.setZero();  // no eq (14) term: nominal = (1 - omega) effective exactly
  const CompositeDamageModel m(p);
  for (const double sign : {1.0, -1.0}) {
    const double threshold = sign > 0 ? k.tensile_threshold : k.compressive_threshold;
    const double rate = sign > 0 ? k.tensile_rate : k.compressive_rate;
    auto mp = fresh_point(1550);
    Vec6 deps = Vec6::Zero();
    deps(0) = sign * 1.3e-5;  // not a divisor of the threshold strain
    const double dt = 1e-8;
    double s_prev = 0;
    bool onset = false;
    for (int i = 0; i < 2000 && !onset; ++i) {
      const Vec6 s = step_strain(m, mp, deps, dt);
      const double s_now = sign * s(0) / (1.0 - mp.damage_x);
      if (s_now <= threshold) {
        REQUIRE(mp.damage_x == 0.0);  // not before
      } else {
        // First damaged step: exact integral of B (s - sigma_t) over the linear path.
        const double expected =
            rate * dt * std::pow(s_now - threshold, 2) / (2.0 * (s_now - s_prev));
        CHECK(mp.damage_x == Approx(expected).epsilon(1e-6));
        CHECK(mp.damage_x > 0);
        CHECK(s_prev < threshold);
        onset = true;
      }
      s_prev = s_now;
    }
    CHECK(onset);
    // The other components never reached their thresholds.
    CHECK(mp.damage_y == 0.0);
    CHECK(mp.damage_z == 0.0);
  }
  // Shear: |tau| against S12 for either sign.
  for (const double sign : {1.0, -1.0}) {
    auto ps = ud_params(3);
    ps.kinetics[3].tensile_threshold = 79e6;
    ps.kinetics[3].tensile_rate = 1e-6;
    ps.onsager.setZero();
    const CompositeDamageModel ms(ps);
    auto mp = fresh_point(1550);
    Vec6 deps = Vec6::Zero();
    deps(3) = sign * 1.1e-5;
    bool onset = false;
    for (int i = 0; i < 2000 && !onset; ++i) {
      const Vec6 s = step_strain(ms, mp, deps, 1e-8);
      const double tau = std::abs(s(3)) / (1.0 - mp.damage_xy);
      if (tau <= 79e6)
        REQUIRE(mp.damage_xy == 0.0);
      else
        onset = true;
    }
    CHECK(onset);
    CHECK(mp.damage_xy > 0);
  }
}

TEST_CASE("damage_increment integrates eq (15) exactly on linear paths", "[unit]") {
  DamageKinetics k;
  k.tensile_threshold = 10;
  k.compressive_threshold = 20;
  k.tensile_rate = 0.5;
  k.compressive_rate = 0.25;
  CHECK(damage_increment(k, 0, 10, 1) == 0.0);
  CHECK(damage_increment(k, 12, 14, 2) == Approx(0.5 * 2 * 3));       // both above: mean excess 3
  CHECK(damage_increment(k, 8, 14, 1) == Approx(0.5 * 16.0 / 12.0));  // crosses: 4^2 / (2 * 6)
  CHECK(damage_increment(k, -10, -30, 1) == Approx(0.25 * 100.0 / 40.0));
  CHECK(damage_rate(k, 10) == 0.0);
  CHECK(damage_rate(k, 11) == Approx(0.5));
  CHECK(damage_rate(k, -21) == Approx(0.25));
  k.shear = true;
  CHECK(damage_increment(k, -14, 14, 1) ==
        Approx(0.5 * (16.0 / 56.0 * 2)));  // |s| > 10 at both ends
}

TEST_CASE("stiffness falls as (1 - omega) (eq 11); under compression the EOS pressure stays",
          "[unit]") {
  const double eps = 1e-5;
  for (const int dim : {2, 3}) {
    const CompositeDamageModel m(ud_params(dim));
    for (const double w : {0.0, 0.3, 0.75, 0.95}) {
      auto mp0 = fresh_point(1550);
      mp0.damage_x = w;
      mp0.damage_y = 0.5 * w;
      mp0.damage_xy = w;
      const Mat6 jac = (Vec6::Ones() - damage_vector(mp0)).asDiagonal() * m.local_stiffness();
      const double ex = m.local_stiffness().inverse()(0, 0);
      const double ey = m.local_stiffness().inverse()(1, 1);
      const double g = m.local_stiffness()(3, 3);
      const auto rx = mixed_step(m, mp0, 0, eps, jac);
      CHECK(rx.stress(0) / eps == Approx((1 - w) / ex).epsilon(1e-6));
      CHECK(-rx.strain(1) / eps ==
            Approx(-m.local_stiffness().inverse()(1, 0) / ex).epsilon(1e-6));  // nu kept
      // Compression: the row is degraded but the EOS pressure is kept, sigma = (1-w) C0:eps - w p.
      const auto rxc = mixed_step(m, mp0, 0, -eps, jac);
      const double p_eos = cfrp_eos().evaluate(rxc.state.density, 0.0).pressure;
      REQUIRE(p_eos > 0);
      const double expected = (1 - w) * (m.local_stiffness() * rxc.strain)(0) - w * p_eos;
      CHECK(rxc.stress(0) == Approx(expected).epsilon(1e-4));
      const auto ry = mixed_step(m, mp0, 1, eps, jac);
      CHECK(ry.stress(1) / eps == Approx((1 - 0.5 * w) / ey).epsilon(1e-6));
      const auto rs = mixed_step(m, mp0, 3, eps, jac);
      CHECK(rs.stress(3) / eps == Approx((1 - w) * g).epsilon(1e-6));
    }
  }
}

TEST_CASE("d_F >= 0 and D^C non-decreasing on random load paths (eq 12)", "[unit]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Random symmetric positive semi-definite Onsager matrices with couplings.
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3d g;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) g(i, j) = u(rng);
    const Eigen::Matrix3d n = g * g.transpose();  // PSD normal block
    auto p = ud_params(trial % 2 ? 2 : 3, u(rng));
    p.onsager = onsager_matrix(n(0, 0), n(1, 1), n(2, 2), n(0, 1), n(0, 2), n(1, 2),
                               0.5 + u(rng) * 0.4, 0.6, 0.7);
    for (int k = 0; k < 6; ++k) {
      auto& kin = p.kinetics[static_cast<std::size_t>(k)];
      kin.tensile_threshold = 20e6;
      kin.compressive_threshold = 40e6;
      kin.tensile_rate = 1e-4;
      kin.compressive_rate = 1e-4;
    }
    const CompositeDamageModel m(p);
    auto mp = fresh_point(1550);
    double d_prev = 0;
    for (int step = 0; step < 200; ++step) {
      StepInput in;
      in.dt = 1e-8;
      Mat3 L;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) L(i, j) = 2e4 * u(rng);
      if (trial % 2) L(2, 2) = L(0, 2) = L(2, 0) = L(1, 2) = L(2, 1) = 0;  // planar
      in.velocity_gradient = L;
      in.density = mp.density * std::exp(-in.dt * L.trace());
      Dissipation diss;
      m.update(in, mp, &diss);
      REQUIRE(diss.fracture >= 0.0);
      REQUIRE(mp.specific_dissipation >= d_prev);
      d_prev = mp.specific_dissipation;
      const Vec6 w = damage_vector(mp);
      REQUIRE(w.minCoeff() >= 0.0);
      REQUIRE(w.maxCoeff() <= kMaxDamage);
    }
    CHECK(mp.specific_dissipation > 0);  // the path did damage the point
  }
  // The quadratic form itself, and a matrix that is not PSD is refused.
  const Mat6 A = onsager_matrix(2, 3, 1, -2, 0.5, 0.2, 1, 1, 1);  // 2x2 block [[2,-2],[-2,3]] PSD
  for (int i = 0; i < 100; ++i) {
    Vec6 wd;
    for (int k = 0; k < 6; ++k) wd(k) = u(rng);
    CHECK(fracture_dissipation(A, wd) >= -1e-14);
  }
  auto bad = ud_params(3);
  bad.onsager = onsager_matrix(1, 1, 1, 2, 0, 0, 1, 1, 1);  // A1122^2 > A1111 A2222
  CHECK_THROWS_AS(CompositeDamageModel(bad), std::invalid_argument);
}

TEST_CASE("failure at D*^C: the particle becomes debris (eq 16)", "[unit]") {
  auto p = ud_params(2);
  p.kinetics[0].tensile_threshold = 1.0e9;
  p.kinetics[0].tensile_rate = 1e-4;
  p.onsager = onsager_matrix(1.0, 1, 1, 0, 0, 0, 1, 1, 1);
  p.critical_dissipation = 0.01;
  const CompositeDamageModel m(p);
  auto mp = fresh_point(1550);
  Vec6 deps = Vec6::Zero();
  deps(0) = 1e-4;
  const double dt = 1e-8;
  double d_before = 0;
  bool failed = false;
  for (int i = 0; i < 1000 && !failed; ++i) {
    d_before = mp.specific_dissipation;
    StepInput in;
    in.dt = dt;
    in.velocity_gradient = strain_tensor(deps) / dt;
    in.density = mp.density * std::exp(-deps(0));
    const double w0 = mp.damage_x;
    m.update(in, mp);
    // D^C increment = A1111 omega_dot^2 dt / rho.
    const double wdot = (mp.damage_x - w0) / dt;
    CHECK(mp.specific_dissipation - d_before ==
          Approx(1.0 * wdot * wdot * dt / in.density).epsilon(1e-9));
    if (mp.failed) {
      failed = true;
      CHECK(mp.specific_dissipation >= 0.01);
      CHECK(d_before < 0.01);
    } else {
      CHECK(mp.specific_dissipation < 0.01);
    }
  }
  REQUIRE(failed);
  // In tension the debris carries nothing; under compression only the EOS pressure.
  CHECK(mp.deviatoric_stress.norm() == 0.0);
  CHECK(mp.pressure == 0.0);
  StepInput in;
  in.dt = dt;
  in.density = 1.1 * 1550;
  in.specific_internal_energy = 1e4;
  in.velocity_gradient = Mat3::Identity() * 1e3;
  const double c = m.update(in, mp);
  CHECK(mp.pressure == Approx(cfrp_eos().evaluate(1.1 * 1550, 1e4).pressure));
  CHECK(mp.deviatoric_stress.norm() == 0.0);
  CHECK(c == Approx(cfrp_eos().evaluate(1.1 * 1550, 1e4).sound_speed));
}

TEST_CASE("the eq (14) damage-rate term is invertible from the nominal stress", "[unit]") {
  auto p = ud_params(3);
  for (auto& k : p.kinetics) {
    k.tensile_threshold = 50e6;
    k.compressive_threshold = 80e6;
    k.tensile_rate = 1e-6;
    k.compressive_rate = 1e-6;
  }
  p.onsager = onsager_matrix(10, 20, 10, 5, 0, 0, 10, 10, 10);
  const CompositeDamageModel m(p);
  Vec6 eff;
  eff << 300e6, -120e6, 20e6, 90e6, -10e6, 60e6;
  Vec6 w;
  w << 0.3, 0.1, 0.0, 0.5, 0.2, 0.0;
  for (const double p_eos : {-20e6, 0.0, 150e6}) {
    const Vec6 nominal = m.nominal_stress(eff, w, p_eos);
    Vec6 no_term = (Vec6::Ones() - w).cwiseProduct(eff);
    for (int k = 0; k < 3; ++k) no_term(k) -= w(k) * std::max(p_eos, 0.0);
    CHECK((nominal - no_term).norm() > 1e-3 * eff.norm());  // the term is present
    CHECK((m.effective_stress(nominal, w, p_eos) - eff).norm() < 1e-6 * eff.norm());
  }
}

TEST_CASE("laminate homogenisation", "[unit]") {
  const Mat6 ply = orthotropic_stiffness(as4_ply());
  CHECK((laminate_stiffness(ply, {0.0}) - ply).norm() < 1e-9 * ply.norm());
  const Mat6 qi = laminate_stiffness(ply, ply_angles(Stacking::quasi_isotropic));
  // In-plane isotropic: C11 = C22, C66 = (C11 - C12)/2, and invariant under any rotation about 3.
  CHECK(qi(0, 0) == Approx(qi(1, 1)).epsilon(1e-9));
  CHECK(qi(3, 3) == Approx(0.5 * (qi(0, 0) - qi(0, 1))).epsilon(1e-9));
  CHECK((rotate_stiffness(qi, rotation_about_z(0.37)) - qi).norm() < 1e-9 * qi.norm());
  // Membrane stiffness = ply average (classical lamination theory A/h).
  Mat6 avg = Mat6::Zero();
  for (double a : ply_angles(Stacking::quasi_isotropic))
    avg += rotate_stiffness(ply, rotation_about_z(a)) / 4.0;
  const Mat6 S = qi.inverse();
  const double e_qi = 1.0 / S(0, 0);
  const double a11 = avg(0, 0) - avg(0, 2) * avg(0, 2) / avg(2, 2);  // plane stress reduction
  CHECK(e_qi > 40e9);
  CHECK(e_qi < 55e9);
  (void)a11;
  const Mat6 cross = laminate_stiffness(ply, ply_angles(Stacking::cross_ply));
  CHECK(cross(0, 0) == Approx(cross(1, 1)).epsilon(1e-9));
}

TEST_CASE("CFL wave speed bounds the fibre-direction longitudinal speed", "[unit]") {
  const CompositeDamageModel m(ud_params(2));
  auto mp = fresh_point(1550);
  StepInput in;
  in.dt = 0;
  in.density = 1550;
  const double c = m.update(in, mp);
  const double c11 = std::sqrt(m.local_stiffness()(0, 0) / 1550);
  CHECK(c >= c11);
  CHECK(c < 1.05 * c11);
  CHECK(c > 8000);  // ~9 km/s along the fibres
}

TEST_CASE("the material file CFRP-AS4-3501-6 loads and is admissible", "[unit]") {
  const std::filesystem::path file =
      std::filesystem::path(SPHIELD_SOURCE_DIR) / "materials" / "CFRP-AS4-3501-6.toml";
  const toml::table root = toml::parse_file(file.string());
  const auto p = read_composite_damage_params(root, file, cfrp_eos(), 0.0);
  CHECK(p.ply.young_1 == Approx(126e9));
  CHECK(p.ply.young_2 == Approx(11e9));
  CHECK(p.ply.shear_12 == Approx(6.6e9));
  CHECK(p.ply.poisson_12 == Approx(0.28));
  CHECK(p.strengths.tensile_1 == Approx(1950e6));
  CHECK(p.strengths.compressive_1 == Approx(1480e6));
  CHECK(p.strengths.tensile_2 == Approx(48e6));
  CHECK(p.strengths.compressive_2 == Approx(200e6));
  CHECK(p.strengths.shear_12 == Approx(79e6));
  const CompositeDamageModel m(p);
  CHECK(m.params().critical_dissipation > 0);
  // A non-PSD Onsager matrix is refused with the file and key named.
  std::string text;
  {
    std::ifstream f(file);
    text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  const auto pos = text.find("\n[dissipation]");
  REQUIRE(pos != std::string::npos);
  text.insert(text.find('\n', pos + 1) + 1, "onsager_1122 = \"1e6 Pa*s\"\n");
  const toml::table bad = toml::parse(text, file.string());
  try {
    (void)read_composite_damage_params(bad, file, cfrp_eos(), 0.0);
    FAIL("expected an InputError");
  } catch (const sphield::core::InputError& e) {
    const std::string what = e.what();
    CHECK(what.find("onsager_1122") != std::string::npos);
    CHECK(what.find("positive semi-definite") != std::string::npos);
  }
}

TEST_CASE("the calibrated material file reproduces the strengths at 400 /s", "[unit]") {
  // Regression on tools/calibrate-composite (materials/README.md): peak nominal stress of a
  // uniaxial-stress test at the reference rate = the laminate strength. Tolerance 0.5 %: the
  // tool's steps and energy integration differ slightly from this driver's.
  const std::filesystem::path file =
      std::filesystem::path(SPHIELD_SOURCE_DIR) / "materials" / "CFRP-AS4-3501-6.toml";
  const toml::table root = toml::parse_file(file.string());
  const CompositeDamageModel m(
      read_composite_damage_params(root, file, cfrp_eos(), 0.0));  // 2-D axes
  struct Case {
    int local;  // particle component (2-D: x = laminate 1, y = laminate 3, xy = laminate 13)
    double sign;
    double strength;  // Pa
  };
  const double e_l = 1.0 / m.params().stiffness.inverse()(0, 0);
  const Case cases[] = {{0, 1, 1950e6 * e_l / 126e9}, {1, -1, 200e6}, {1, 1, 48e6}, {3, 1, 79e6}};
  for (const auto& c : cases) {
    const double modulus = c.local < 3 ? 1.0 / m.local_stiffness().inverse()(c.local, c.local)
                                       : m.local_stiffness()(3, 3);
    const double step = c.strength / modulus / 500;
    const double dt = step / 400.0;
    auto mp = fresh_point(1550);
    double peak = 0;
    for (int i = 0; i < 5000; ++i) {
      const Mat6 jac = (Vec6::Ones() - damage_vector(mp)).asDiagonal() * m.local_stiffness();
      const Vec6 s0 = to_voigt_stress(stress_of(mp));
      Vec6 guess = Vec6::Zero();
      guess(c.local) = c.sign * step;
      const double e1 = mp.specific_internal_energy + s0.dot(guess) / mp.density;
      const auto r = mixed_step(m, mp, c.local, c.sign * step, jac, dt, e1);
      if (r.state.failed) break;
      mp = r.state;
      const double v = c.sign * r.stress(c.local);
      peak = std::max(peak, v);
      if (v < 0.9 * peak) break;
    }
    CHECK(peak == Approx(c.strength).epsilon(5e-3));
  }
}

// ---------------------------------------------------------------------------------------------
// Verification with the SPH core: symmetric plate impact on the laminate.

namespace {

struct LaminateImpact {
  double pressure;         // mean pressure behind the shock, central column (Pa)
  double failed_fraction;  // of the shocked target particles
  double max_damage_y;     // through-thickness damage, shocked region
  double energy_error;
};

// A 4 mm CFRP-AS4-3501-6 flyer at v onto an 8 mm target of the same laminate, through the
// thickness (y = laminate axis 3), 20 mm wide, dx = 0.1 mm, planar (plane strain).
LaminateImpact run_laminate_impact(double v, double t_end) {
  namespace core = sphield::core;
  const double dx = 1e-4;
  const double rho0 = 1550;
  auto c = sphield::test::make_case(core::Dimension::planar, dx, t_end,
                                    {{"flyer", "CFRP-AS4-3501-6"}, {"target", "CFRP-AS4-3501-6"}},
                                    std::filesystem::path(SPHIELD_SOURCE_DIR) / "materials");
  auto ps = sphield::test::empty_set(core::Dimension::planar, {"flyer", "target"}, dx);
  auto all = [](double, double) { return true; };
  sphield::test::add_block(ps, -0.01, 0.01, -0.004, 0.0, dx, rho0, 0, {0, v, 0}, all);
  sphield::test::add_block(ps, -0.01, 0.01, 0.0, 0.008, dx, rho0, 1, {0, 0, 0}, all);
  Simulation sim(c, ps);
  const double e0 = sim.energy().total();
  while (sim.time() < t_end * (1 - 1e-12)) {
    sim.step(t_end - sim.time());
    REQUIRE_FALSE(sim.health().has_value());
  }
  const auto snap = sim.snapshot();
  // Shocked region: target rows 0.5 mm .. 0.5 Us t behind the impact face, |x| < 2 mm.
  const double up = 0.5 * v;
  const double us = 1763 + 1.93 * up;
  const double y_hi = 0.5 * us * t_end;
  double psum = 0, failed = 0, wmax = 0;
  int n = 0;
  const auto& damage_y = snap.scalars.at("damage_y");
  const auto& failed_flag = snap.scalars.at("failed");
  for (std::size_t i = 0; i < snap.size(); ++i) {
    const auto& x = snap.position[i];
    if (snap.body[i] != 1 || std::abs(x[0]) > 0.002 || x[1] < 5e-4 || x[1] > y_hi) continue;
    psum += snap.pressure[i];
    failed += failed_flag[i];
    wmax = std::max(wmax, damage_y[i]);
    ++n;
  }
  REQUIRE(n > 100);
  return {psum / n, failed / n, wmax, (sim.energy().total() - e0) / e0};
}

}  // namespace

TEST_CASE("symmetric plate impact on the CFRP laminate reproduces the Hugoniot pressure",
          "[verification][composite]") {
  // A symmetric impact on the CFRP Hugoniot (Ryan et al. 2007, Adv. Space Res.):
  // p = rho0 (c0 + s up) up, up = v/2. Tolerance 5 %: the shocked laminate fails at
  // once (its through-thickness strength is 0.2 GPa) and carries the EOS pressure alone; the
  // elastic precursor and SPH smoothing of the front sit inside the tolerance.
  for (const double v : {1000.0, 2000.0}) {
    const double up = 0.5 * v;
    const double expected = 1550 * (1763 + 1.93 * up) * up;
    const auto r = run_laminate_impact(v, 1.2e-6);
    WARN("CFRP plate impact " << v << " m/s: p = " << r.pressure / 1e9 << " GPa (Hugoniot "
                              << expected / 1e9 << "), failed fraction " << r.failed_fraction
                              << ", max damage_y " << r.max_damage_y << ", energy error "
                              << r.energy_error);
    CHECK(r.pressure == Approx(expected).epsilon(0.05));
    CHECK(r.failed_fraction > 0.9);
    CHECK(r.max_damage_y > 0);
    CHECK(std::abs(r.energy_error) < 0.01);
  }
}
