// Mie-Grueneisen EOS against the linear Us-up Hugoniot and thermodynamic consistency.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "solver/materials/material_library.hpp"
#include "solver/materials/mie_gruneisen.hpp"

using sphield::solver::MieGruneisen;

namespace {
// Al 6061-T6, Steinberg, UCRL-MA-106439 Change 1 (1996).
MieGruneisen al6061() { return {2703.0, 5240.0, 1.40, 1.97}; }
}  // namespace

TEST_CASE("Mie-Grueneisen reproduces the Hugoniot it was built on", "[unit][eos]") {
  const auto eos = al6061();
  for (double up : {100.0, 500.0, 1000.0, 2500.0}) {
    // Hugoniot state: Us = c0 + s up, rho = rho0 Us / (Us - up), e = up^2 / 2, p = rho0 Us up.
    const double us = eos.hugoniot_shock_speed(up);
    const double rho = eos.reference_density * us / (us - up);
    const double p = eos.evaluate(rho, 0.5 * up * up).pressure;
    // On the Hugoniot the MG form is exact up to the Gamma rho = Gamma0 rho0 assumption, which
    // it satisfies identically: agreement to round-off (1e-9 relative).
    CHECK(p == Approx(eos.hugoniot_pressure(up)).epsilon(1e-9));
  }
  // A symmetric impact on a linear Us-up Hugoniot at v gives up = v/2, p = rho0 (c0 + s up)
  // up: 8.03 GPa at 1 km/s (up = 0.5 km/s) and 59.06 GPa at 5 km/s (up = 2.5 km/s); given to 3-4
  // digits, hence 2e-3.
  CHECK(eos.hugoniot_pressure(500.0) == Approx(8.03e9).epsilon(2e-3));
  CHECK(eos.hugoniot_pressure(2500.0) == Approx(59.06e9).epsilon(2e-3));
}

TEST_CASE("Mie-Grueneisen sound speed is the isentropic derivative", "[unit][eos]") {
  const auto eos = al6061();
  CHECK(eos.evaluate(2703.0, 0.0).sound_speed == Approx(5240.0).epsilon(1e-12));
  // Not at rho0 itself: the thermal term changes from Gamma0 rho0 e (compression) to
  // Gamma0 rho e (expansion) there, so dp/drho has a kink of Gamma0 e at rho0 (p is continuous).
  for (double rho : {2000.0, 2500.0, 2690.0, 2720.0, 3000.0, 3600.0}) {
    const double e = 2e5;
    const auto s = eos.evaluate(rho, e);
    // Along an isentrope de = p / rho^2 drho: c^2 = dp/drho|_s by central difference.
    const double d = 1e-3;
    const double pp = eos.evaluate(rho + d, e + s.pressure / (rho * rho) * d).pressure;
    const double pm = eos.evaluate(rho - d, e - s.pressure / (rho * rho) * d).pressure;
    const double c2 = (pp - pm) / (2 * d);
    // Finite-difference error ~ 1e-8 relative; the expansion branch is quadratic in rho at
    // fixed e (exact under a central difference).
    CHECK(s.sound_speed * s.sound_speed == Approx(c2).epsilon(1e-5));
  }
}

TEST_CASE("Mie-Grueneisen is continuous at the reference density and bounded in compression",
          "[unit][eos]") {
  const auto eos = al6061();
  const double pl = eos.evaluate(2703.0 * (1 - 1e-9), 1e4).pressure;
  const double pr = eos.evaluate(2703.0 * (1 + 1e-9), 1e4).pressure;
  CHECK(pl == Approx(pr).epsilon(1e-5));
  CHECK(std::isfinite(eos.evaluate(2703.0 * 10, 0).pressure));  // capped before the pole at 1/(s-1)
}

TEST_CASE("Mie-Grueneisen: re-compressing hot expanded debris stays bounded", "[unit][eos]") {
  // Isentropic compression de = p / rho^2 drho of debris expanded to rho0 / 27 with e = 5 MJ/kg
  // (a hypervelocity debris cloud) back to rho0. With Gamma rho = Gamma0 rho0 held in expansion
  // the thermal pressure Gamma0 rho0 e grows e by ~exp(Gamma0 rho0 / rho) (a runaway: e ~ 1e39
  // J/kg was seen); with Gamma = Gamma0 it follows e ~ (rho / rho_start)^Gamma0 at most while the
  // cold term -rho0 c0^2 |mu| only takes energy out. Bound: the ideal-gas isentrope's value.
  const auto eos = al6061();
  const double rho_start = 100.0, e_start = 5e6;
  double rho = rho_start, e = e_start;
  const int n = 200000;
  const double drho = (2703.0 - rho_start) / n;
  for (int k = 0; k < n; ++k) {
    const double p = eos.evaluate(rho + 0.5 * drho, e).pressure;
    e += std::max(p, 0.0) / ((rho + 0.5 * drho) * (rho + 0.5 * drho)) *
         drho;  // failed debris: no tension
    rho += drho;
  }
  const double ideal_gas_bound = e_start * std::pow(2703.0 / rho_start, 1.97);
  CHECK(std::isfinite(e));
  CHECK(e <= ideal_gas_bound * 1.001);
}

TEST_CASE("read_mie_gruneisen refuses an [eos] of another type", "[unit][eos]") {
  const auto mie = toml::parse(R"(
[eos]
type = "mie_gruneisen"
sound_speed = "5240 m/s"
hugoniot_slope = 1.4
gruneisen = 1.97
)");
  const auto eos = sphield::solver::read_mie_gruneisen(mie, "mie.toml", 2703);
  CHECK(eos.sound_speed == Approx(5240));
  const auto gas = toml::parse(R"(
[eos]
type = "ideal_gas"
gamma = 1.4
)");
  CHECK_THROWS_WITH(sphield::solver::read_mie_gruneisen(gas, "gas.toml", 1.0),
                    Catch::Contains("gas.toml") && Catch::Contains("type") &&
                        Catch::Contains("must be mie_gruneisen"));
}
