// The per-pair kernels of the pair passes (solver/pair/*.hpp) on a handful of particles: what
// each promises (equal and opposite forces, energy partners, no force in a uniform state, no
// viscosity for receding pairs, conduction that conserves energy, compressive-only contact),
// and the axisymmetric axis floor of the contact terms in a run.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "solver/pair/artificial_stress.hpp"
#include "solver/pair/artificial_viscosity.hpp"
#include "solver/pair/contact.hpp"
#include "solver/pair/heat_conduction.hpp"
#include "solver/pair/kernel_factors.hpp"
#include "solver/pair/momentum_energy.hpp"
#include "solver/pair/velocity_gradient.hpp"
#include "solver/simulation.hpp"
#include "support.hpp"

using sphield::core::KernelKind;
using sphield::solver::Kernel;
using sphield::solver::Mat3;
namespace pair = sphield::solver::pair;

namespace {

template <int D>
pair::KinematicRecord<D> kinematic(std::initializer_list<double> x, std::initializer_list<double> v,
                                   double h, double volume) {
  pair::KinematicRecord<D> r{};
  std::copy(x.begin(), x.end(), r.x);
  std::copy(v.begin(), v.end(), r.v);
  r.h = h;
  r.volume = volume;
  return r;
}

// A force record with random stress P and artificial stress R (symmetric), random velocity.
template <int D>
pair::ForceRecord<D> random_force_record(std::mt19937& rng, const double (&x)[D], int body) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  pair::ForceRecord<D> r{};
  for (int d = 0; d < D; ++d) {
    r.x[d] = x[d];
    r.v[d] = 100 * u(rng);
  }
  r.mass = 1.0 + 0.5 * u(rng);
  r.density = 2700 * (1.0 + 0.1 * u(rng));
  r.sound_speed = 5000 * (1.0 + 0.1 * u(rng));
  for (int c = 0; c < pair::sym_components<D>; ++c) {
    r.P[c] = 1e3 * u(rng);
    r.R[c] = 1e2 * u(rng);
  }
  r.has_artificial_stress = 1;
  r.contact_pressure = -10.0 * (1.5 + u(rng));
  r.body = body;
  return r;
}

template <int D>
double dot(const double* a, const double* b) {
  double s = 0;
  for (int d = 0; d < D; ++d) s += a[d] * b[d];
  return s;
}

// The pair (a, b) through the force pass's terms, as force_pass.hpp combines them.
template <int D, bool Correct>
void force_pair(const pair::ForceRecord<D>& a, const pair::ForceRecord<D>& b, double f, double hij,
                double fn, const Mat3& Ca, const Mat3& Cb, double vol_a, double vol_b,
                pair::ForceSums<D>& sa, pair::ForceSums<D>& sb) {
  const auto k = pair::pair_kinematics(a, b, f);
  const double visc =
      pair::artificial_viscosity<D, false>(1.0, 2.0, a, b, hij, k.r2, k.vdotx, sa.vsig, sb.vsig);
  const double visc_work = 0.5 * visc * k.vdotx * f;
  if (a.body != b.body)
    pair::contact_pair(a, b, k, visc, visc_work, sa, sb);
  else if constexpr (Correct)
    pair::corrected_momentum_energy_pair(a, b, k, fn, visc, visc_work, Ca, Cb, vol_a, vol_b, sa,
                                         sb);
  else
    pair::momentum_energy_pair(a, b, k, fn, visc, visc_work, sa, sb);
}

// Kinetic + internal energy rate of the pair: sum m (a . v + de/dt).
template <int D>
double power(const pair::ForceRecord<D>& a, const pair::ForceRecord<D>& b,
             const pair::ForceSums<D>& sa, const pair::ForceSums<D>& sb) {
  return a.mass * (dot<D>(sa.acc, a.v) + sa.de) + b.mass * (dot<D>(sb.acc, b.v) + sb.de);
}

template <int D, bool Correct>
void check_pair_conservation(int body_b) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    double xa[D], xb[D];
    for (int d = 0; d < D; ++d) {
      xa[d] = 1e-4 * u(rng);
      xb[d] = xa[d] + 1e-4 * u(rng);
    }
    const auto a = random_force_record<D>(rng, xa, 0);
    const auto b = random_force_record<D>(rng, xb, body_b);
    Mat3 Ca = Mat3::Identity(), Cb = Mat3::Identity();
    for (int i = 0; i < D; ++i)
      for (int k = 0; k < D; ++k) {
        Ca(i, k) += 0.2 * u(rng);
        Cb(i, k) += 0.2 * u(rng);
      }
    const double f = -1e9 * (1.0 + 0.5 * u(rng)), hij = 1.3e-4, fn = 0.3;
    pair::ForceSums<D> sa{}, sb{};
    force_pair<D, Correct>(a, b, f, hij, fn, Ca, Cb, a.mass / a.density, b.mass / b.density, sa,
                           sb);
    double scale = 0;
    for (int d = 0; d < D; ++d) {
      scale = std::max({scale, std::abs(a.mass * sa.acc[d]), std::abs(b.mass * sb.acc[d])});
      CHECK(std::abs(a.mass * sa.acc[d] + b.mass * sb.acc[d]) <= 1e-13 * scale);
    }
    REQUIRE(scale > 0);
    const double work = std::abs(a.mass * sa.de) + std::abs(b.mass * sb.de);
    CHECK(std::abs(power(a, b, sa, sb)) <= 1e-12 * (work + scale * 200));
  }
}

}  // namespace

TEST_CASE("pair kernel factors: grad W = W'(r) / r x_ij inside the support, none outside",
          "[unit][pair]") {
  for (const auto kind : {KernelKind::wendland_c2, KernelKind::cubic_spline}) {
    const Kernel kernel(kind, 2);
    const double h = 1.3e-4, dp = h / 1.3;
    const double inv_q0 = 1.0 / kernel.shape(1.0 / 1.3);
    // Candidates around `me` at several distances, one outside the support, one coincident.
    const auto me = kinematic<2>({0, 0}, {0, 0}, h, 1);
    std::vector<pair::KinematicRecord<2>> rec;
    for (const double q : {0.3, 1.0 / 1.3, 0.95, 1.4, 1.99, 2.01, 0.0})
      rec.push_back(kinematic<2>({q * h * 0.8, q * h * 0.6}, {0, 0}, h, 1));
    std::vector<std::uint32_t> cand(rec.size());
    for (std::uint32_t t = 0; t < cand.size(); ++t) cand[t] = t;
    std::vector<double> bf(rec.size()), bh(rec.size()), bfn(rec.size());
    if (kind == KernelKind::wendland_c2)
      pair::kernel_factor_batch<2, true>(kernel.sigma(), inv_q0, me, rec.data(), cand.data(),
                                         static_cast<std::uint32_t>(cand.size()), bf.data(),
                                         bh.data(), bfn.data());
    else
      pair::kernel_factor_batch<2, false>(kernel.sigma(), inv_q0, me, rec.data(), cand.data(),
                                          static_cast<std::uint32_t>(cand.size()), bf.data(),
                                          bh.data(), bfn.data());
    for (std::size_t t = 0; t < rec.size(); ++t) {
      pair::PairGeometry<2> g{};
      const bool inside = pair::kernel_factors<2>(kernel, inv_q0, true, me, rec[t], g);
      const double r = std::sqrt(g.r2);
      INFO("candidate at r / h = " << r / h);
      CHECK(inside == (r > 0 && r < 2 * h));
      if (!inside) {
        CHECK(bf[t] == 0.0);  // the batch marks it
        continue;
      }
      CHECK(g.f == Approx(kernel.derivative(r, h) / r).epsilon(1e-12));
      CHECK(g.f < 0);  // the kernel falls off with r
      // The batch gives the same factors to the bit (the passes mix the two paths).
      CHECK(bf[t] == g.f);
      CHECK(bh[t] == g.hij);
      CHECK(bfn[t] == g.fn);
      // (W / W(dp))^4: 1 at the initial spacing, falling off with r.
      const double expected = std::pow(kernel.value(r, h) / kernel.value(dp, h), 4);
      CHECK(g.fn == Approx(expected).epsilon(1e-12));
    }
  }
}

TEST_CASE(
    "pair velocity gradient: zero for a uniform velocity, exact for a linear one with the "
    "correction",
    "[unit][pair]") {
  // An irregular handful of particles around particle 0; v = v0 + G x.
  const Kernel kernel(KernelKind::wendland_c2, 2);
  const double h = 1.3;
  const double G[2][2] = {{0.3, -1.2}, {0.7, 0.1}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const bool linear : {false, true}) {
    std::vector<pair::KinematicRecord<2>> rec;
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j) {
        const double x = i == 0 && j == 0 ? 0.0 : i + u(rng),
                     y = i == 0 && j == 0 ? 0.0 : j + u(rng);
        const double vx = 5 + (linear ? G[0][0] * x + G[0][1] * y : 0.0);
        const double vy = -2 + (linear ? G[1][0] * x + G[1][1] * y : 0.0);
        rec.push_back(kinematic<2>({x, y}, {vx, vy}, h, 1.0 + u(rng)));
      }
    std::swap(rec[0], rec[12]);  // the centre first
    pair::GradientSums<2> s0{}, other{};
    for (std::size_t j = 1; j < rec.size(); ++j) {
      pair::PairGeometry<2> g{};
      if (!pair::kernel_factors<2>(kernel, 1.0, false, rec[0], rec[j], g)) continue;
      pair::velocity_gradient_pair<2, true>(rec[0], rec[j], g, s0, other);
    }
    Mat3 C;
    const Mat3 L = pair::velocity_gradient<2, true>(s0, &C);
    const Mat3 L_raw = pair::velocity_gradient<2, false>(s0, nullptr);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        if (!linear) {
          CHECK(L_raw(a, b) == 0.0);  // v_j - v_i = 0 exactly
          CHECK(L(a, b) == 0.0);
        } else {
          CHECK(L(a, b) == Approx(G[a][b]).margin(1e-12));
        }
      }
    CHECK(C.determinant() > 0);
  }
}

TEST_CASE("pair momentum and energy: equal and opposite forces, energy kept, in 2-D and 3-D",
          "[unit][pair]") {
  check_pair_conservation<2, false>(0);
  check_pair_conservation<3, false>(0);
  check_pair_conservation<2, true>(0);  // force_correction form
  check_pair_conservation<3, true>(0);
  check_pair_conservation<2, false>(1);  // contact between bodies
  check_pair_conservation<3, false>(1);
}

TEST_CASE("pair momentum: no force in a uniform state", "[unit][pair]") {
  // The centre of a symmetric 5 x 5 lattice, every particle with the same mass, density and
  // stress, at rest: the pair forces on it cancel (sum_j grad W_ij = 0 by symmetry).
  const Kernel kernel(KernelKind::wendland_c2, 2);
  const double dx = 1e-4, h = 1.3 * dx;
  auto record = [&](double x, double y) {
    pair::ForceRecord<2> r{};
    r.x[0] = x;
    r.x[1] = y;
    r.mass = 0.027;
    r.density = 2700;
    r.sound_speed = 5000;
    r.P[0] = 3e2;
    r.P[1] = -1e2;
    r.P[2] = 5e1;
    r.R[0] = 2e1;
    r.has_artificial_stress = 1;
    return r;
  };
  const auto centre = record(0, 0);
  pair::ForceSums<2> s{}, sink{};
  double scale = 0;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) {
      if (i == 0 && j == 0) continue;
      const auto b = record(i * dx, j * dx);
      pair::KinematicRecord<2> ka{{0, 0}, {0, 0}, h, 1}, kb{{i * dx, j * dx}, {0, 0}, h, 1};
      pair::PairGeometry<2> g{};
      if (!pair::kernel_factors<2>(kernel, 1.0 / kernel.shape(1 / 1.3), true, ka, kb, g)) continue;
      const auto k = pair::pair_kinematics(centre, b, g.f);
      pair::momentum_energy_pair(centre, b, k, g.fn, 0.0, 0.0, s, sink);
      scale += std::abs(b.mass * 3e2 * g.f * std::sqrt(g.r2));
    }
  REQUIRE(scale > 0);
  CHECK(std::abs(s.acc[0]) <= 1e-12 * scale);
  CHECK(std::abs(s.acc[1]) <= 1e-12 * scale);
  CHECK(s.de == 0.0);  // at rest
}

TEST_CASE("artificial viscosity: none for receding pairs, dissipative for approaching ones",
          "[unit][pair]") {
  pair::ForceRecord<2> a{}, b{};
  a.x[0] = 0;
  b.x[0] = 1e-4;
  a.mass = b.mass = 0.027;
  a.density = b.density = 2700;
  a.sound_speed = b.sound_speed = 5000;
  const double f = -1e9, hij = 1.3e-4;
  for (const double speed : {-300.0, 300.0}) {  // b moving away (receding), towards (approaching)
    b.v[0] = -speed;
    const auto k = pair::pair_kinematics(a, b, f);
    double vsig_a = 0, vsig_b = 0;
    const double visc =
        pair::artificial_viscosity<2, false>(1.0, 2.0, a, b, hij, k.r2, k.vdotx, vsig_a, vsig_b);
    if (speed < 0) {
      CHECK(k.vdotx > 0);
      CHECK(visc == 0.0);
      CHECK(vsig_a == 0.0);  // no signal speed from a receding pair
      CHECK(vsig_b == 0.0);
      continue;
    }
    CHECK(k.vdotx < 0);
    CHECK(visc > 0);
    CHECK(vsig_a == Approx(2 * 5000 + 3 * 300));
    CHECK(vsig_b == vsig_a);
    // Through the momentum pair with no stress: kinetic energy becomes internal energy.
    pair::ForceSums<2> sa{}, sb{};
    const double visc_work = 0.5 * visc * k.vdotx * f;
    pair::momentum_energy_pair(a, b, k, 0.0, visc, visc_work, sa, sb);
    const double kinetic_rate = a.mass * dot<2>(sa.acc, a.v) + b.mass * dot<2>(sb.acc, b.v);
    const double internal_rate = a.mass * sa.de + b.mass * sb.de;
    CHECK(kinetic_rate < 0);
    CHECK(internal_rate > 0);
    CHECK(sa.de == Approx(sb.de));  // half the work on each side
    CHECK(kinetic_rate + internal_rate == Approx(0).margin(1e-12 * internal_rate));
    CHECK(sa.acc[0] * (a.x[0] - b.x[0]) > 0);  // pushes the pair apart
  }
}

TEST_CASE("artificial stress: zero without R, the factor scales R_i + R_j", "[unit][pair]") {
  CHECK(pair::artificial_stress(0.5, 0.0, 0.0) == 0.0);
  CHECK(pair::artificial_stress(0.5, 2.0, 4.0) == 3.0);
  CHECK(pair::artificial_stress(0.0, 2.0, 4.0) == 0.0);
}

TEST_CASE("heat conduction: conserves energy, flows from hot to cold", "[unit][pair]") {
  const Kernel kernel(KernelKind::wendland_c2, 2);
  const double h = 1.3e-4;
  for (const bool axi : {false, true}) {
    const auto a = kinematic<2>({2e-4, 0}, {0, 0}, h, 1e-8);
    const auto b = kinematic<2>({2.9e-4, 0.3e-4}, {0, 0}, h, 1.2e-8);
    pair::PairGeometry<2> g{};
    REQUIRE(pair::kernel_factors<2>(kernel, 1.0, false, a, b, g));
    const pair::ThermalPoint hot{900.0, 150.0, 2700.0, 0.027};
    const pair::ThermalPoint cold{300.0, 50.0, 2650.0, 0.031};
    pair::GradientSums<2> sa{}, sb{};
    if (axi)
      pair::heat_conduction_pair<2, true>(a, b, g, hot, cold, sa, sb);
    else
      pair::heat_conduction_pair<2, false>(a, b, g, hot, cold, sa, sb);
    INFO("axisymmetric " << axi);
    CHECK(sa.conduction < 0);  // the hot one cools
    CHECK(sb.conduction > 0);
    CHECK(hot.mass * sa.conduction + cold.mass * sb.conduction ==
          Approx(0).margin(1e-14 * hot.mass * std::abs(sa.conduction)));
    // The temperature gradient points from cold to hot: from b to a.
    CHECK(dot<2>(sa.temperature_gradient, g.dx) > 0);
    CHECK(dot<2>(sb.temperature_gradient, g.dx) > 0);
    // No conduction through an insulator, no gradient in a uniform temperature.
    pair::ThermalPoint insulator = cold;
    insulator.conductivity = 0;
    insulator.temperature = hot.temperature;
    pair::GradientSums<2> sc{}, sd{};
    pair::heat_conduction_pair<2, false>(a, b, g, hot, insulator, sc, sd);
    CHECK(sc.conduction == 0.0);
    CHECK(sd.conduction == 0.0);
    CHECK(sc.temperature_gradient[0] == 0.0);
    CHECK(sc.temperature_gradient[1] == 0.0);
  }
}

TEST_CASE("contact: compressive pressure only, pushing the bodies apart", "[unit][pair]") {
  CHECK(pair::contact_pressure(-1e8, 2700, 1.0) == 0.0);  // tension: nothing
  CHECK(pair::contact_pressure(1e8, 2700, 1.0) == Approx(-1e8 / (2700.0 * 2700.0)));
  pair::ForceRecord<2> a{}, b{};
  a.x[1] = 0;
  b.x[1] = -1e-4;  // b below a, at rest: no viscosity
  a.mass = b.mass = 0.027;
  a.density = b.density = 2700;
  a.body = 0;
  b.body = 1;
  const double f = -1e9;
  for (const double p : {-1e8, 1e8}) {
    a.contact_pressure = pair::contact_pressure(p, a.density, 1.0);
    b.contact_pressure = pair::contact_pressure(p, b.density, 1.0);
    const auto k = pair::pair_kinematics(a, b, f);
    pair::ForceSums<2> sa{}, sb{};
    pair::contact_pair(a, b, k, 0.0, 0.0, sa, sb);
    if (p < 0) {
      CHECK(sa.acc[1] == 0.0);  // bodies in tension do not stick
      CHECK(sb.acc[1] == 0.0);
    } else {
      CHECK(sa.acc[1] > 0);  // a pushed up, b down
      CHECK(sb.acc[1] < 0);
      CHECK(a.mass * sa.acc[1] + b.mass * sb.acc[1] == Approx(0).margin(1e-14 * sa.acc[1]));
    }
    CHECK(sa.acc[0] == 0.0);  // no shear
  }
}

TEST_CASE("axisymmetric contact at the axis keeps axial momentum for any smoothing-length factor",
          "[unit][pair][axisymmetric]") {
  // A projectile column whose first ring sits at r = 0.2 dx, below the ring-radius floor
  // h0 / 4, strikes a plate at 1 km/s. Each particle's contact term must use the same floor as
  // a partner and as itself (and its mirror ghost the same as it), or the pair's axial forces
  // do not cancel. Smoothing-length factors 1.3 and 2.0 (h = factor x spacing).
  using sphield::core::Dimension;
  const auto mats = sphield::test::write_test_materials(sphield::test::temp_dir("axisfloor"));
  for (const double factor : {1.3, 2.0}) {
    const double dx = 1e-4;
    auto c = sphield::test::make_case(Dimension::axisymmetric, dx, 1.0,
                                      {{"projectile", "Al6061-T6"}, {"plate", "Al6061-T6"}}, mats);
    c.smoothing_length_factor = factor;
    auto ps = sphield::test::empty_set(Dimension::axisymmetric, {"projectile", "plate"}, dx);
    auto all = [](double, double) { return true; };
    sphield::test::add_block(ps, -0.3 * dx, 3 * dx, 0.0, 3 * dx, dx, 2700, 0, {0, -1000, 0}, all,
                             true);
    sphield::test::add_block(ps, 0.0, 8 * dx, -4 * dx, 0.0, dx, 2700, 1, {0, 0, 0}, all, true);
    for (auto& h : ps.smoothing_length) h = factor * dx;
    sphield::solver::Simulation sim(c, ps);
    const double p0 = sim.momentum()(1);
    const double e0 = sim.energy().total();
    for (int s = 0; s < 30; ++s) sim.step();
    REQUIRE_FALSE(sim.health().has_value());
    INFO("smoothing_length_factor " << factor);
    CHECK(std::abs(sim.momentum()(1) - p0) < 1e-12 * std::abs(p0));
    // Energy: the pair terms with the images across the axis keep kinetic + internal energy to
    // the time integration's error (the signed radial term's work is taken back by e): 7.8e-4
    // and 1.4e-3 here, as with the unsigned images; an energy term signed like the force gave
    // 1.2e-2 and 2.8e-2. Bound 3e-3.
    const double drift = std::abs(sim.energy().total() - e0) / e0;
    INFO("relative energy change " << drift);
    CHECK(drift < 3e-3);
  }
}

TEST_CASE("axisymmetric: a uniformly compressed block exerts no radial force on the axis rows",
          "[unit][pair][axisymmetric]") {
  // A block of the elastic "rubber" at rest, compressed 5 % everywhere (uniform pressure p):
  // away from its free surfaces nothing may move. The ring-mass pair sum's geometry is
  // cancelled by the hoop term only if the images across the axis count with their signed
  // ring mass in the radial equation (momentum_energy.hpp). With the unsigned mass the first
  // three rows moved at 18, 33 and 9 m/s after 10 steps (9-17 % of p / (rho c), the speed a
  // release of p gives), and in an impact the axis row flew as a rod along the axis; with the
  // signed mass 1.5, 0.5 and 2.7 m/s, the level of the ring form's own error further out
  // (1.5 m/s at 5.5 dx, decaying as 1/r). Bound: 3 % of p / (rho c) within 3 dx of the axis.
  // The release from the block's surfaces (12 dx away) has not reached the rows checked.
  using sphield::core::Dimension;
  const auto mats = sphield::test::write_test_materials(sphield::test::temp_dir("axisrow"));
  const double dx = 1e-3;
  auto c = sphield::test::make_case(Dimension::axisymmetric, dx, 1.0, {{"block", "rubber"}}, mats);
  auto ps = sphield::test::empty_set(Dimension::axisymmetric, {"block"}, dx);
  auto all = [](double, double) { return true; };
  const double rho = 1.05;  // the rubber's reference density is 1 kg/m^3
  sphield::test::add_block(ps, 0.0, 24 * dx, -12 * dx, 12 * dx, dx, rho, 0, {0, 0, 0}, all, true);
  const std::size_t n = ps.mass.size();
  sphield::solver::Simulation sim(c, ps);
  for (int s = 0; s < 10; ++s) sim.step();
  REQUIRE_FALSE(sim.health().has_value());
  const double K = 1e7 / (3 * (1 - 2 * 0.3975));
  const double p = K * 0.05;  // Mie-Grueneisen with s = 0, Gamma = 0: p = K mu / (1 + mu) ~ K mu
  const double scale = p / (rho * std::sqrt(K / rho));
  double near_axis = 0;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < n; ++i) {  // the real particles (ghosts follow them)
    const double r = sim.coordinate(0)[i];
    if (std::abs(sim.coordinate(1)[i]) > 3 * dx || r > 3 * dx) continue;
    near_axis = std::max(near_axis, std::abs(sim.velocity(0)[i]));
    ++checked;
  }
  REQUIRE(checked == 18);  // rows 1-3, six layers
  INFO("largest radial speed within 3 dx of the axis " << near_axis << " m/s, p / (rho c) " << scale
                                                       << " m/s");
  CHECK(near_axis < 0.03 * scale);
}
