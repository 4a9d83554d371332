// Ballistic limit equations against worked numbers computed from the published equations
// (Christiansen 1993 eqs 9-12 and NASA/TM-2009-214785 eqs 4-23 to 4-26, 4-48 to 4-51; the
// stuffed-Whipple values match pyBLOSSUM's reference sheet, S. Ryan, MIT licence).
// Tolerance 1e-3 relative: the reference values are printed with four to six digits,
// so their own rounding is <= 2e-4 relative.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <variant>

#include "studies/ble.hpp"

namespace st = sphield::studies;

namespace {
constexpr double deg = std::numbers::pi / 180.0;
constexpr double km_s = 1000.0;
constexpr double cm = 0.01;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Christiansen 1993 fig. 2 shield: 0.127 cm 6061-T6 bumper (ρ 2.713), S 10.2 cm, 0.32 cm
/// 2219-T87 rear wall (σ 57 ksi); aluminium projectile ρ 2.8.
st::WhippleShield c93() {
  st::WhippleShield s;
  s.bumper_thickness_m = 0.127 * cm;
  s.bumper_density_kg_m3 = 2713.0;
  s.standoff_m = 10.2 * cm;
  s.rear_wall_thickness_m = 0.32 * cm;
  s.rear_wall_yield_pa = 57.0 * st::pa_per_ksi;
  return s;
}
constexpr double rho_al = 2800.0;

/// The worked stuffed Whipple shield: 0.2 cm 2219-T87 bumper (ρ 2.851), Nextel 0.4039 + Kevlar
/// 0.4039 g/cm^2, S 11.43 cm, rear wall 0.48 cm 2219-T87 (360 MPa), K_H 0.6.
st::StuffedWhippleShield stuffed() {
  st::StuffedWhippleShield s;
  // m_b = 0.2 * 2.851 + 0.4039 + 0.4039 g/cm^2 = 1.3780 g/cm^2 = 13.780 kg/m^2
  s.areal_density_kg_m2 = (0.2 * 2.851 + 0.4039 + 0.4039) * 10.0;
  s.standoff_m = 11.43 * cm;
  s.rear_wall_thickness_m = 0.48 * cm;
  s.rear_wall_density_kg_m3 = 2851.0;
  s.rear_wall_yield_pa = 360e6;
  s.k_h = 0.6;
  return s;
}

/// A triple wall: two 0.127 cm bumpers (ρ 2.713, tb = 0.254 cm), S 10.2 cm, rear wall 0.32 cm
/// (ρ 2.85, σ 57 ksi).
st::TripleWallShield triple() {
  st::TripleWallShield s;
  s.bumper_thickness_m = 0.254 * cm;
  s.bumper_density_kg_m3 = 2713.0;
  s.standoff_m = 10.2 * cm;
  s.rear_wall_thickness_m = 0.32 * cm;
  s.rear_wall_density_kg_m3 = 2850.0;
  s.rear_wall_yield_pa = 57.0 * st::pa_per_ksi;
  return s;
}
}  // namespace

TEST_CASE(
    "Whipple BLE reproduces the worked table at 0 and 45 deg (Christiansen 1993 fig. 2 shield)",
    "[unit][ble]") {
  const std::array<double, 6> v = {2, 3, 5, 7, 10, 15};
  const std::array<double, 6> dc0 = {0.3391, 0.2625, 0.4535, 0.6442, 0.5079, 0.3876};
  const std::array<double, 6> dc45 = {0.5862, 0.4538, 0.4020, 0.5010, 0.6399, 0.4883};
  for (std::size_t i = 0; i < v.size(); ++i) {
    INFO("V = " << v[i] << " km/s");
    const double d0 = st::whipple_critical_diameter(c93(), rho_al, v[i] * km_s, 0.0);
    const double d45 = st::whipple_critical_diameter(c93(), rho_al, v[i] * km_s, 45.0 * deg);
    CHECK(rel(d0, dc0[i] * cm) < 1e-3);
    CHECK(rel(d45, dc45[i] * cm) < 1e-3);
  }
}

TEST_CASE("Whipple BLE rejects the wrong (cos)^(5/6), rho_p^(-1/9) transcription", "[unit][ble]") {
  // At 45 deg, 2 km/s the ballistic branch has (cos 45)^(5/3) = 0.561 in the denominator; the
  // wrong (cos)^(5/6) = 0.749 would give 0.5862 * (0.561/0.749)^(18/19) = 0.447 cm.
  const double d = st::whipple_critical_diameter(c93(), rho_al, 2.0 * km_s, 45.0 * deg);
  const double wrong =
      0.5862 * cm *
      std::pow(std::pow(std::cos(45 * deg), 5.0 / 3.0) / std::pow(std::cos(45 * deg), 5.0 / 6.0),
               18.0 / 19.0);
  CHECK(rel(d, wrong) > 0.2);
}

TEST_CASE("Whipple sizing equations: the worked inverse check", "[unit][ble]") {
  // d = 1 cm, ρp = ρb = 2.7, S = 10 cm, V_n = 7 km/s, σ = 70 ksi -> tb 0.2500, tw 0.5535 cm.
  const double sigma = 70.0 * st::pa_per_ksi;
  const st::WhippleSizing sz =
      st::whipple_sizing(1.0 * cm, 2700.0, 2700.0, 10.0 * cm, 7.0 * km_s, sigma);
  CHECK(rel(sz.bumper_thickness_m, 0.2500 * cm) < 1e-3);
  CHECK(rel(sz.rear_wall_thickness_m, 0.5535 * cm) < 1e-3);
  st::WhippleShield s;
  s.bumper_thickness_m = sz.bumper_thickness_m;
  s.bumper_density_kg_m3 = 2700.0;
  s.standoff_m = 10.0 * cm;
  s.rear_wall_thickness_m = sz.rear_wall_thickness_m;
  s.rear_wall_yield_pa = sigma;
  CHECK(rel(st::whipple_critical_diameter(s, 2700.0, 7.0 * km_s, 0.0), 1.0001 * cm) < 1e-3);
  // S/d >= 30 switches c_b to 0.20.
  const st::WhippleSizing far =
      st::whipple_sizing(1.0 * cm, 2700.0, 2700.0, 30.0 * cm, 7.0 * km_s, sigma);
  CHECK(rel(far.bumper_thickness_m, 0.20 * cm) < 1e-12);
}

TEST_CASE("Whipple BLE is continuous at V_n = 3 and 7 km/s", "[unit][ble]") {
  // The published intermediate constants are rounded: 0.6 * 3^(2/3) = 1.24805 printed 1.248,
  // 3.918 * 7^(-2/3) = 1.07069 printed 1.071. The jump at the boundaries is
  // (1.24805/1.248)^(18/19) - 1 = 3.6e-5 at V_n = 3 and 1.071/1.07069 - 1 = 2.9e-4 at V_n = 7;
  // 5e-4 allows that and nothing more (a wrong exponent or constant jumps by percent).
  for (double angle : {0.0, 30.0 * deg, 60.0 * deg}) {
    for (double vn : {3.0, 7.0}) {
      INFO("angle " << angle / deg << " deg, V_n " << vn);
      const double v = vn / std::cos(angle) * km_s;
      const double below = st::whipple_critical_diameter(c93(), rho_al, v * (1 - 1e-9), angle);
      const double above = st::whipple_critical_diameter(c93(), rho_al, v * (1 + 1e-9), angle);
      CHECK(rel(below, above) < (vn == 3.0 ? 5e-5 : 5e-4));
    }
  }
  CHECK(st::whipple_regime(2.9 * km_s, 0) == st::BleRegime::ballistic);
  CHECK(st::whipple_regime(5.0 * km_s, 0) == st::BleRegime::intermediate);
  CHECK(st::whipple_regime(5.0 * km_s, 60 * deg) == st::BleRegime::ballistic);  // V_n = 2.5
  CHECK(st::whipple_regime(7.1 * km_s, 0) == st::BleRegime::hypervelocity);
}

TEST_CASE("Whipple BLE uses d_c(65 deg) above 65 deg", "[unit][ble]") {
  for (double v : {2.0, 5.0, 10.0, 20.0}) {
    const double d65 = st::whipple_critical_diameter(c93(), rho_al, v * km_s, 65.0 * deg);
    CHECK(st::whipple_critical_diameter(c93(), rho_al, v * km_s, 80.0 * deg) == d65);
    CHECK(st::whipple_critical_diameter(c93(), rho_al, v * km_s, 70.0 * deg) == d65);
    // Below the cutoff the angle still matters.
    CHECK(st::whipple_critical_diameter(c93(), rho_al, v * km_s, 60.0 * deg) != d65);
  }
  CHECK_THROWS_AS(st::whipple_critical_diameter(c93(), rho_al, 5 * km_s, 90.0 * deg),
                  std::invalid_argument);
  st::WhippleShield bad = c93();
  bad.rear_wall_thickness_m = -1e-3;
  CHECK_THROWS_AS(st::whipple_critical_diameter(bad, rho_al, 5 * km_s, 0.0), std::invalid_argument);
}

TEST_CASE("Stuffed Whipple BLE reproduces the worked numbers (pyBLOSSUM reference sheet)",
          "[unit][ble]") {
  const std::array<double, 5> v = {1, 3, 5, 7, 10};
  const std::array<double, 5> dc = {1.48622, 0.84319, 1.12900, 1.31058, 1.16367};
  for (std::size_t i = 0; i < v.size(); ++i) {
    INFO("V = " << v[i] << " km/s");
    CHECK(rel(st::stuffed_whipple_critical_diameter(stuffed(), rho_al, v[i] * km_s, 0.0),
              dc[i] * cm) < 1e-3);
  }
  CHECK(rel(st::stuffed_whipple_critical_diameter(stuffed(), rho_al, 7 * km_s, 45 * deg),
            1.37031 * cm) < 1e-3);
  // K_H = 0.45 scales the hypervelocity branch by 0.75.
  st::StuffedWhippleShield light = stuffed();
  light.k_h = 0.45;
  CHECK(rel(st::stuffed_whipple_critical_diameter(light, rho_al, 10 * km_s, 0.0),
            0.75 * 1.16367 * cm) < 1e-3);
}

TEST_CASE("Stuffed Whipple BLE is continuous at its regime boundaries, no 65 deg cutoff",
          "[unit][ble]") {
  for (double angle : {0.0, 45.0 * deg, 70.0 * deg}) {
    const double c = std::cos(angle);
    for (double v_km_s : {2.6 / std::sqrt(c), 6.5 * std::pow(c, -0.75)}) {
      INFO("angle " << angle / deg << " deg, V " << v_km_s);
      const double below = st::stuffed_whipple_critical_diameter(
          stuffed(), rho_al, v_km_s * km_s * (1 - 1e-10), angle);
      const double above = st::stuffed_whipple_critical_diameter(
          stuffed(), rho_al, v_km_s * km_s * (1 + 1e-10), angle);
      CHECK(rel(below, above) < 1e-8);
    }
  }
  const double d65 = st::stuffed_whipple_critical_diameter(stuffed(), rho_al, 10 * km_s, 65 * deg);
  CHECK(st::stuffed_whipple_critical_diameter(stuffed(), rho_al, 10 * km_s, 80 * deg) != d65);
}

TEST_CASE("ESA triple-wall BLE: hand values and continuity at 3 and 7 km/s", "[unit][ble]") {
  // Hand computation for triple() (cm, g/cm^3, km/s, ksi), ρp 2.8, θ 0:
  //  V = 2 (V_n < 3): K1 = 0.312 (40/57)^0.5 = 0.261365, K2 = 1.667 K1 = 0.435695;
  //    numerator tw + K2 tb = 0.32 + 0.435695 * 0.254 = 0.430667;
  //    denominator K1 ρp^0.5 V^(2/3) = 0.261365 * 1.673320 * 1.587401 = 0.694245;
  //    d_c = (0.430667 / 0.694245)^(1/1.056) = 0.620339^0.946970 = 0.63625 cm.
  //  V = 10 (V_n > 7): K1 = 0.107 (70/57)^0.5 = 0.118576;
  //    denominator K1 ρp^0.5 V S^-0.5 ρb^0.167 = 0.118576 * 1.673320 * 10 * 0.313112 * 1.181325
  //      = 0.733940;  d_c = (0.32 / 0.733940)^(1/1.5) = 0.435997^(2/3) = 0.57499 cm.
  //  V = 5: (0.5 * d_c(3) + 0.5 * d_c(7)) with d_c(3) = 0.49256, d_c(7) = 0.72934 -> 0.61095 cm.
  CHECK(rel(st::triple_wall_critical_diameter(triple(), rho_al, 2 * km_s, 0.0), 0.63625 * cm) <
        1e-3);
  CHECK(rel(st::triple_wall_critical_diameter(triple(), rho_al, 10 * km_s, 0.0), 0.57499 * cm) <
        1e-3);
  CHECK(rel(st::triple_wall_critical_diameter(triple(), rho_al, 5 * km_s, 0.0), 0.61095 * cm) <
        1e-3);
  for (double angle : {0.0, 30.0 * deg, 60.0 * deg}) {
    for (double vn : {3.0, 7.0}) {
      INFO("angle " << angle / deg << " deg, V_n " << vn);
      const double v = vn / std::cos(angle) * km_s;
      const double below =
          st::triple_wall_critical_diameter(triple(), rho_al, v * (1 - 1e-10), angle);
      const double above =
          st::triple_wall_critical_diameter(triple(), rho_al, v * (1 + 1e-10), angle);
      CHECK(rel(below, above) < 1e-8);
    }
  }
  CHECK(st::triple_wall_regime(7.5 * km_s, 0) == st::BleRegime::hypervelocity);
}

TEST_CASE("BleModel dispatches to the chosen equation", "[unit][ble]") {
  const st::BleModel w = c93();
  const st::BleModel s = stuffed();
  const st::BleModel t = triple();
  CHECK(st::ble_name(w) == "whipple");
  CHECK(st::ble_name(s) == "stuffed_whipple");
  CHECK(st::ble_name(t) == "triple_wall");
  CHECK(st::critical_diameter(w, rho_al, 7 * km_s, 0) ==
        st::whipple_critical_diameter(c93(), rho_al, 7 * km_s, 0));
  CHECK(st::critical_diameter(s, rho_al, 7 * km_s, 0) ==
        st::stuffed_whipple_critical_diameter(stuffed(), rho_al, 7 * km_s, 0));
  CHECK(st::critical_diameter(t, rho_al, 7 * km_s, 0) ==
        st::triple_wall_critical_diameter(triple(), rho_al, 7 * km_s, 0));
  CHECK(st::regime(w, 2 * km_s, 0) == st::BleRegime::ballistic);
  CHECK_FALSE(st::ble_source(t).empty());
}

TEST_CASE("BLE parameters, validity and regime boundaries agree with the equations",
          "[unit][ble]") {
  const st::WhippleShield whipple{0.127 * cm, 2713.0, 10.2 * cm, 0.32 * cm, 57 * st::pa_per_ksi};
  const st::StuffedWhippleShield stuffed{8.0, 11.43 * cm, 0.48 * cm, 2851.0, 360e6, 0.6};
  const st::TripleWallShield triple{0.3 * cm,  2713.0, 10.0 * cm,
                                    0.32 * cm, 2851.0, 57 * st::pa_per_ksi};
  for (const st::BleModel& model :
       {st::BleModel(whipple), st::BleModel(stuffed), st::BleModel(triple)}) {
    INFO(st::ble_name(model));
    const auto parameters = st::ble_parameters(model);
    CHECK(parameters.size() == (std::holds_alternative<st::WhippleShield>(model) ? 5u : 6u));
    for (const auto& p : parameters) {
      INFO(p.name);
      CHECK(p.value > 0);
      CHECK_FALSE(p.unit.empty());
      CHECK_FALSE(p.description.empty());
    }
    const st::BleValidity validity = st::ble_validity(model);
    CHECK(validity.max_angle_deg == 90.0);
    CHECK(validity.ballistic_max_m_s < validity.hypervelocity_min_m_s);
    for (double angle_deg : {0.0, 45.0, 70.0}) {
      INFO(angle_deg << " deg");
      const double a = angle_deg * deg;
      const auto [ballistic, hyper] = st::regime_boundaries(model, a);
      if (angle_deg == 0.0) {
        CHECK(ballistic == Approx(validity.ballistic_max_m_s));
        CHECK(hyper == Approx(validity.hypervelocity_min_m_s));
      }
      CHECK(st::regime(model, ballistic * 0.999, a) == st::BleRegime::ballistic);
      CHECK(st::regime(model, ballistic * 1.001, a) == st::BleRegime::intermediate);
      CHECK(st::regime(model, hyper * 0.999, a) == st::BleRegime::intermediate);
      CHECK(st::regime(model, hyper * 1.001, a) == st::BleRegime::hypervelocity);
    }
    CHECK_THROWS_AS(st::regime_boundaries(model, 90.0 * deg), std::invalid_argument);
  }
  // Whipple: above 65 deg the boundaries are those of 65 deg (the cutoff).
  REQUIRE(st::ble_validity(whipple).angle_cutoff_deg);
  CHECK(*st::ble_validity(whipple).angle_cutoff_deg == Approx(65.0));
  CHECK(st::regime_boundaries(whipple, 80.0 * deg).second == Approx(7000.0 / std::cos(65.0 * deg)));
  CHECK_FALSE(st::ble_validity(stuffed).angle_cutoff_deg);
  // The parameters are the struct's fields, in SI.
  const auto wp = st::ble_parameters(whipple);
  CHECK(wp[0].name == "bumper_thickness");
  CHECK(wp[0].value == 0.127 * cm);
  CHECK(wp[0].unit == "m");
  CHECK(wp[4].name == "rear_wall_yield");
  CHECK(wp[4].unit == "Pa");
  CHECK(st::ble_parameters(stuffed).back().name == "k_h");
}
