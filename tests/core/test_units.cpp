// Unit parsing: every kind converts to SI exactly (to round-off), and bad input says why.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/units.hpp"

namespace {

using sphield::core::parse_quantity;
using sphield::core::QuantityKind;

// Conversion factors are exact decimal scalings, so only round-off separates the results.
constexpr double round_off = 1e-12;

void check_si(const std::string& text, QuantityKind kind, double expected_si) {
  INFO("'" << text << "' as " << sphield::core::to_string(kind));
  const double value = parse_quantity(text, kind);
  CHECK(std::abs(value - expected_si) <= round_off * std::abs(expected_si));
}

const std::vector<QuantityKind> all_kinds{
    QuantityKind::length,
    QuantityKind::time,
    QuantityKind::velocity,
    QuantityKind::angle,
    QuantityKind::density,
    QuantityKind::pressure,
    QuantityKind::temperature,
    QuantityKind::specific_energy,
    QuantityKind::specific_heat,
    QuantityKind::conductivity,
    QuantityKind::viscosity,
    QuantityKind::inverse_time,
    QuantityKind::inverse_pressure_time,
    QuantityKind::inverse_temperature,
    QuantityKind::dimensionless,
};

}  // namespace

TEST_CASE("lengths convert to metres", "[unit]") {
  check_si("2.5 mm", QuantityKind::length, 2.5e-3);
  check_si("2.5mm", QuantityKind::length, 2.5e-3);
  check_si("1e-3 m", QuantityKind::length, 1e-3);
  check_si("1.5E2 um", QuantityKind::length, 1.5e-4);
  check_si("  102 mm ", QuantityKind::length, 0.102);
  check_si("+4 cm", QuantityKind::length, 0.04);
  check_si("-1 mm", QuantityKind::length, -1e-3);
  check_si("0.05 in", QuantityKind::length, 0.00127);
  check_si("1 ft", QuantityKind::length, 0.3048);
  check_si("3 µm", QuantityKind::length, 3e-6);
}

TEST_CASE("times convert to seconds", "[unit]") {
  check_si("30 us", QuantityKind::time, 30e-6);
  check_si("30 µs", QuantityKind::time, 30e-6);
  check_si("30 μs", QuantityKind::time, 30e-6);  // Greek mu, as some keyboards type it
  check_si("2 ms", QuantityKind::time, 2e-3);
  check_si("5 ns", QuantityKind::time, 5e-9);
  check_si("1.5 s", QuantityKind::time, 1.5);
}

TEST_CASE("velocities convert to metres per second", "[unit]") {
  check_si("1.5 km/s", QuantityKind::velocity, 1500.0);
  check_si("6.5 mm/us", QuantityKind::velocity, 6500.0);
  check_si("6.5 mm/µs", QuantityKind::velocity, 6500.0);
  check_si("300 m/s", QuantityKind::velocity, 300.0);
  check_si("250 cm/s", QuantityKind::velocity, 2.5);
  check_si("1000 ft/s", QuantityKind::velocity, 304.8);
}

TEST_CASE("angles convert to radians", "[unit]") {
  check_si("30 deg", QuantityKind::angle, std::numbers::pi / 6.0);
  check_si("90°", QuantityKind::angle, std::numbers::pi / 2.0);
  check_si("0.5 rad", QuantityKind::angle, 0.5);
}

TEST_CASE("densities convert to kg/m^3", "[unit]") {
  check_si("2810 kg/m^3", QuantityKind::density, 2810.0);
  check_si("2.7 g/cm^3", QuantityKind::density, 2700.0);
  check_si("2.7 g/cc", QuantityKind::density, 2700.0);
  check_si("1.58 g/cm3", QuantityKind::density, 1580.0);
}

TEST_CASE("pressures convert to pascals", "[unit]") {
  check_si("0.29 GPa", QuantityKind::pressure, 0.29e9);
  check_si("276 MPa", QuantityKind::pressure, 276e6);
  check_si("101.325 kPa", QuantityKind::pressure, 101325.0);
  check_si("1 bar", QuantityKind::pressure, 1e5);
  check_si("0.5 Mbar", QuantityKind::pressure, 0.5e11);
  // 1 psi = 0.45359237 kg * 9.80665 m/s^2 / (0.0254 m)^2 = 6894.757293168361 Pa.
  check_si("1 psi", QuantityKind::pressure, 6894.757293168361);
  check_si("57 ksi", QuantityKind::pressure, 57e3 * 6894.757293168361);
}

TEST_CASE("temperatures convert to kelvin, Celsius with its offset", "[unit]") {
  check_si("293 K", QuantityKind::temperature, 293.0);
  check_si("20 C", QuantityKind::temperature, 293.15);
  CHECK(parse_quantity("-273.15 degC", QuantityKind::temperature) == 0.0);
  check_si("100 °C", QuantityKind::temperature, 373.15);
}

TEST_CASE("thermal and rate quantities convert to SI", "[unit]") {
  check_si("1.2 MJ/kg", QuantityKind::specific_energy, 1.2e6);
  check_si("300 kJ/kg", QuantityKind::specific_energy, 3e5);
  check_si("0.9 kJ/kg/K", QuantityKind::specific_heat, 900.0);
  check_si("896 J/(kg*K)", QuantityKind::specific_heat, 896.0);
  check_si("167 W/m/K", QuantityKind::conductivity, 167.0);
  check_si("2 mPa*s", QuantityKind::viscosity, 2e-3);
  check_si("1e4 Pa.s", QuantityKind::viscosity, 1e4);
  check_si("2 1/us", QuantityKind::inverse_time, 2e6);
  check_si("1e3 1/s", QuantityKind::inverse_time, 1e3);
  check_si("1 1/(GPa*s)", QuantityKind::inverse_pressure_time, 1e-9);
  check_si("5 1/(MPa*s)", QuantityKind::inverse_pressure_time, 5e-6);
  check_si("2.3e-5 1/K", QuantityKind::inverse_temperature, 2.3e-5);
}

TEST_CASE("dimensionless numbers: plain, '-' or percent", "[unit]") {
  check_si("0.3", QuantityKind::dimensionless, 0.3);
  check_si("1.4 -", QuantityKind::dimensionless, 1.4);
  check_si("30 %", QuantityKind::dimensionless, 0.3);
}

TEST_CASE("unknown units are rejected with the allowed ones", "[unit]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_AS(parse_quantity("2.5 mmm", QuantityKind::length), std::invalid_argument);
  CHECK_THROWS_WITH(
      parse_quantity("2.5 mmm", QuantityKind::length),
      Contains("unknown unit 'mmm'") && Contains("length") && Contains("mm") && Contains("in"));
  CHECK_THROWS_WITH(parse_quantity("1 furlong", QuantityKind::length), Contains("'furlong'"));
  CHECK_THROWS_WITH(parse_quantity("2 MM", QuantityKind::length), Contains("unknown unit 'MM'"));
  CHECK_THROWS_WITH(parse_quantity("2.5 mm extra", QuantityKind::length),
                    Contains("unknown unit 'mm extra'"));
}

TEST_CASE("a unit of the wrong kind names both kinds", "[unit]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(parse_quantity("1.5 km/s", QuantityKind::length),
                    Contains("'km/s' is a unit of velocity, not length") && Contains("use m"));
  CHECK_THROWS_WITH(parse_quantity("30 deg", QuantityKind::time), Contains("unit of angle"));
  CHECK_THROWS_WITH(parse_quantity("3 mm", QuantityKind::dimensionless),
                    Contains("unit of length, not dimensionless number"));
  CHECK_THROWS_WITH(parse_quantity("20 C", QuantityKind::pressure),
                    Contains("unit of temperature"));
}

TEST_CASE("a missing number or unit is an error", "[unit]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(parse_quantity("mm", QuantityKind::length), Contains("missing number"));
  CHECK_THROWS_WITH(parse_quantity("", QuantityKind::length), Contains("empty quantity"));
  CHECK_THROWS_WITH(parse_quantity("   ", QuantityKind::length), Contains("empty quantity"));
  CHECK_THROWS_WITH(parse_quantity("two mm", QuantityKind::length), Contains("missing number"));
  CHECK_THROWS_WITH(parse_quantity("2.5", QuantityKind::length),
                    Contains("missing unit for length") && Contains("mm"));
  CHECK_THROWS_WITH(parse_quantity("inf mm", QuantityKind::length),
                    Contains("not a finite number"));
  CHECK_THROWS_WITH(parse_quantity("nan", QuantityKind::dimensionless),
                    Contains("not a finite number"));
}

TEST_CASE("every kind has a name and its SI unit converts with factor 1", "[unit]") {
  std::map<std::string, int> names;
  for (const auto kind : all_kinds) {
    const std::string name(sphield::core::to_string(kind));
    CHECK_FALSE(name.empty());
    ++names[name];
    const std::string si = std::string(sphield::core::si_unit(kind));
    check_si("1 " + si, kind, 1.0);
  }
  CHECK(names.size() == all_kinds.size());
}

TEST_CASE("every unit spelling belongs to one kind and parses for it", "[unit]") {
  std::map<std::string, int> kinds_per_unit;
  for (const auto kind : all_kinds) {
    for (const auto unit : sphield::core::allowed_units(kind)) {
      ++kinds_per_unit[std::string(unit)];
      INFO("unit '" << unit << "'");
      CHECK_NOTHROW(parse_quantity("2 " + std::string(unit), kind));
    }
  }
  for (const auto& [unit, count] : kinds_per_unit) {
    INFO("unit '" << unit << "'");
    CHECK(count == 1);
  }
}
