#pragma once
// Quantities with units. Every user-facing quantity is a string "<number> <unit>" ("2.5 mm",
// "1.5 km/s", "30 deg"); parse_quantity() is the one place that turns them into SI.
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sphield::core {

/// The physical kind a key expects; a unit of another kind is an error.
enum class QuantityKind {
  length,                 // m   (m, cm, mm, um, in)
  time,                   // s   (s, ms, us, ns)
  velocity,               // m/s (m/s, km/s, mm/us, cm/s, ft/s)
  angle,                  // rad (rad, deg)
  density,                // kg/m^3 (kg/m^3, g/cm^3)
  pressure,               // Pa  (Pa, kPa, MPa, GPa, ksi, psi, bar, Mbar)
  temperature,            // K   (K, C)
  specific_energy,        // J/kg (J/kg, kJ/kg, MJ/kg)
  specific_heat,          // J/kg/K
  conductivity,           // W/m/K
  viscosity,              // Pa*s (Pa*s, Pa.s, mPa*s)
  inverse_time,           // 1/s (1/s, 1/us)
  inverse_pressure_time,  // 1/(Pa*s) (1/(Pa*s), 1/(GPa*s), 1/(MPa*s))
  inverse_temperature,    // 1/K
  dimensionless,          // plain number or "-"
};

/// Every kind with a unit, in declaration order (dimensionless excluded).
[[nodiscard]] std::span<const QuantityKind> dimensional_kinds();
[[nodiscard]] std::string_view to_string(QuantityKind kind);  // "length", "specific heat", ...
/// The SI unit values are converted to ("m", "J/kg/K"; "" for dimensionless).
[[nodiscard]] std::string_view si_unit(QuantityKind kind);
/// The unit spellings parse_quantity() accepts for a kind, for messages and the user guide.
[[nodiscard]] std::vector<std::string_view> allowed_units(QuantityKind kind);

/// Parses "<number> <unit>" into SI for the given kind. Throws std::invalid_argument with a
/// short reason ("unknown unit 'mmm' for a length; use m, cm, mm, um or in").
/// The space is optional ("2.5mm"), the number may use scientific notation ("1e-3 m");
/// temperatures in C are offset (20 C = 293.15 K). Dimensionless: a plain number, "-" or "%".
[[nodiscard]] double parse_quantity(std::string_view text, QuantityKind kind);

}  // namespace sphield::core
